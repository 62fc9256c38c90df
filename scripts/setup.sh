#!/usr/bin/env bash
# Install what gearsweep needs on a fresh Debian/Ubuntu machine, or say exactly what to run.
#   scripts/setup.sh          build dependencies (Rust toolchain check, HDF5, pkg-config)
#   scripts/setup.sh --test   also the Python packages the tests read results with
set -euo pipefail

want_test=0
[ "${1:-}" = "--test" ] && want_test=1

say() { printf 'setup: %s\n' "$*" >&2; }

if ! command -v cargo >/dev/null 2>&1; then
  say "cargo (Rust) is not installed. Install it with:"
  say "  curl --proto '=https' --tlsv1.2 -sSf https://sh.rustup.rs | sh -s -- -y && . \"\$HOME/.cargo/env\""
  exit 1
fi

# Debian packages: HDF5 C library and headers (hdf5-metno links it through pkg-config).
pkgs=(libhdf5-dev pkg-config)
missing=()
for p in "${pkgs[@]}"; do
  if command -v dpkg-query >/dev/null 2>&1; then
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  fi
done
if ! command -v dpkg-query >/dev/null 2>&1 && ! pkg-config --exists hdf5 2>/dev/null; then
  say "HDF5 development files not found and this is not a Debian system."
  say "Install HDF5 (1.10 or newer) with headers and pkg-config, or build the bundled copy:"
  say "  cargo build --release --features static-hdf5   (needs cmake >= 3.26)"
  exit 1
fi
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" = "0" ] && command -v apt-get >/dev/null 2>&1; then
    say "installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    if ! apt-get install -y --no-install-recommends "${missing[@]}" >/tmp/gearsweep-apt.log 2>&1; then
      apt-get update >>/tmp/gearsweep-apt.log 2>&1
      apt-get install -y --no-install-recommends "${missing[@]}" >>/tmp/gearsweep-apt.log 2>&1 || {
        say "apt-get failed; see /tmp/gearsweep-apt.log"; exit 1; }
    fi
  else
    say "missing system packages: ${missing[*]}. Run:"
    say "  sudo apt-get update && sudo apt-get install -y --no-install-recommends ${missing[*]}"
    exit 1
  fi
fi

if [ "$want_test" = 1 ]; then
  # numpy + h5py (tests/cli/results_h5py.rs), xarray + h5netcdf (tests/cli/results_xarray.rs, the
  # netCDF-4 dimension scales): the packages a user reads results with
  if ! python3 -c 'import h5py, numpy, xarray, h5netcdf' >/dev/null 2>&1; then
    if ! command -v python3 >/dev/null 2>&1; then
      say "python3 is not installed; the h5py and xarray read-back tests need it (or set GEARSWEEP_SKIP_PYTHON=1)."
      exit 1
    fi
    say "installing Python packages numpy h5py xarray h5netcdf (for tests that read results as a user would)"
    if ! python3 -m pip install --quiet numpy h5py xarray h5netcdf >/tmp/gearsweep-pip.log 2>&1; then
      # Debian's system Python refuses pip installs (PEP 668) or has no pip: use its packages
      if [ "$(id -u)" = "0" ] && command -v apt-get >/dev/null 2>&1; then
        export DEBIAN_FRONTEND=noninteractive
        apt-get install -y --no-install-recommends python3-h5py python3-numpy python3-xarray python3-h5netcdf >>/tmp/gearsweep-pip.log 2>&1 || {
          apt-get update >>/tmp/gearsweep-pip.log 2>&1
          apt-get install -y --no-install-recommends python3-h5py python3-numpy python3-xarray python3-h5netcdf >>/tmp/gearsweep-pip.log 2>&1; } || {
          say "could not install the Python packages (see /tmp/gearsweep-pip.log). Run: sudo apt-get install python3-h5py python3-numpy python3-xarray python3-h5netcdf"; exit 1; }
      else
        say "could not install the Python packages (see /tmp/gearsweep-pip.log). Run: python3 -m pip install numpy h5py xarray h5netcdf"
        say "  (or on Debian: sudo apt-get install python3-h5py python3-numpy python3-xarray python3-h5netcdf)"
        exit 1
      fi
    fi
  fi
fi
