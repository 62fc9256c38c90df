"""Read HDF5 files whole with h5py, as a user's script would: every attribute of every
object and every dataset element. Prints one line per file, "ok <path> <datasets>" or
"damaged <path>: <error>"; exits 1 if any file could not be read whole."""
import sys

import h5py


def read_whole(path):
    count = [0]

    def visit(_name, obj):
        for key in obj.attrs.keys():
            obj.attrs[key]
        if isinstance(obj, h5py.Dataset):
            obj[()]
            count[0] += 1

    with h5py.File(path, "r") as f:
        for key in f.attrs.keys():
            f.attrs[key]
        f.visititems(visit)
    return count[0]


bad = 0
for p in sys.argv[1:]:
    try:
        print(f"ok {p} {read_whole(p)}")
    except Exception as e:  # any failure to read is damage
        print(f"damaged {p}: {e}")
        bad += 1
sys.exit(1 if bad else 0)
