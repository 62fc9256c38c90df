#!/usr/bin/env bash
# The generated sections of README.md and docs/*.md: every block between
#   <!-- BEGIN generated[ (ci)]: COMMAND -->  and  <!-- END generated -->
# is the output of COMMAND (run from the repository root); a command may also write a figure
# under docs/figures/ (the block then holds its image line).
#   scripts/readme-results.sh           rewrite every block whose command runs
#   scripts/readme-results.sh --check   rerun the (ci) blocks and fail when a page differs, or
#                                       when a committed figure differs from the one the
#                                       command writes (figures are deterministic)
# CI runs --check after the main job: the (ci) blocks read results/seed-quick/results.h5.
# The other blocks (the study's sweeps, about half an hour) are rewritten by scripts/study.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-update}"
python3 - "$mode" <<'PY'
import difflib, glob, hashlib, re, subprocess, sys
mode = sys.argv[1]
pages = ["README.md"] + sorted(glob.glob("docs/*.md"))
pat = re.compile(r"(<!-- BEGIN generated( \(ci\))?: (.+?) -->\n)(.*?)(<!-- END generated -->)", re.S)

def figures():
    return {p: hashlib.sha256(open(p, "rb").read()).hexdigest() for p in glob.glob("docs/figures/*.png")}

before = figures()
bad, changed = [], 0
for page in pages:
    text = open(page).read()
    out, pos = [], 0
    for m in pat.finditer(text):
        head, ci, cmd, body, tail = m.group(1), m.group(2), m.group(3), m.group(4), m.group(5)
        out.append(text[pos:m.start()])
        pos = m.end()
        if mode == "--check" and not ci:
            out.append(m.group(0)); continue
        print(f"readme: {page}: {cmd}", file=sys.stderr)
        r = subprocess.run(cmd, shell=True, capture_output=True, text=True)
        if r.returncode != 0:
            if mode == "--check":
                sys.exit(f"readme: {page}: `{cmd}` failed:\n{r.stderr}")
            print(f"readme: skipped (failed: {r.stderr.strip()[-300:]})", file=sys.stderr)
            out.append(m.group(0)); continue
        new = r.stdout if r.stdout.endswith("\n") else r.stdout + "\n"
        if new != body:
            bad.append((page, cmd, body, new))
        out.append(head + new + tail)
    out.append(text[pos:])
    if mode != "--check":
        new_text = "".join(out)
        if new_text != text:
            open(page, "w").write(new_text)
            changed += 1
after = figures()
moved = sorted(p for p in after if before.get(p) != after[p])
if mode == "--check":
    for page, cmd, old, new in bad:
        sys.stderr.writelines(difflib.unified_diff(old.splitlines(True), new.splitlines(True), page, cmd))
    if bad:
        sys.exit(f"readme: {len(bad)} generated section(s) differ from what the command prints; run scripts/readme-results.sh and commit")
    if moved:
        sys.exit("readme: committed figures differ from what the commands write: " + ", ".join(moved) + "; run scripts/readme-results.sh and commit them")
    print("readme: generated sections and figures match", file=sys.stderr)
else:
    print(f"readme: {len(bad)} section(s) changed in {changed} page(s); figures rewritten with other bytes: {', '.join(moved) or 'none'}", file=sys.stderr)
PY
