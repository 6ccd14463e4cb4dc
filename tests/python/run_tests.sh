#!/usr/bin/env bash
# The Python module's tests and its notebook-style example, against a build tree:
#   tests/python/run_tests.sh BUILD_DIR
# runs tests/python/test_inkmat.py (with pytest where Debian's interpreter has it, else as a
# plain script) with PYTHONPATH=BUILD_DIR/python and INKMAT_CLI=BUILD_DIR/inkmat, then
# examples/python/material_sweep.py at 96 px into a temporary folder, and checks its figure and
# that its measured sharpness rises with the exponent. Exit 0 when all of it holds.
set -euo pipefail

die() { echo "run_tests.sh: $*" >&2; exit 1; }

[[ $# -eq 1 ]] || die "usage: tests/python/run_tests.sh BUILD_DIR"
build=$(cd "$1" && pwd) || die "no build folder '$1'"
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
py=/usr/bin/python3  # Debian's: pybind11, NumPy, pytest, Matplotlib and OIIO are installed for it

export PYTHONPATH=$build/python
export INKMAT_CLI=$build/inkmat
export PYTHONDONTWRITEBYTECODE=1  # nothing written into the source tree
[[ -x $INKMAT_CLI ]] || die "no CLI at $INKMAT_CLI (build it first)"
"$py" -c "import inkmat" || die "cannot import inkmat from $PYTHONPATH (cmake --build $build --target inkmat_python)"

cd "$root"
start=$SECONDS
if "$py" -c "import pytest" 2>/dev/null; then
  "$py" -m pytest -q -p no:cacheprovider tests/python/test_inkmat.py
else
  "$py" tests/python/test_inkmat.py
fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$py" examples/python/material_sweep.py --resolution 96 --out "$tmp/sweep" | tee "$tmp/sweep.txt"
figure=$tmp/sweep/material_sweep.png
[[ -s $figure ]] || die "the example wrote no $figure"
[[ $(head -c 8 "$figure" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] || die "$figure is not a PNG"
# the table: n and the sharpness, which must rise with n
awk '$1 ~ /^[0-9]+$/ { rows++; if (rows > 1 && $2 <= last) bad = 1; last = $2 }
     END { exit (rows == 5 && !bad) ? 0 : 1 }' "$tmp/sweep.txt" ||
  die "the example's sharpness does not rise with n over its 5 exponents"
echo "python tests and example: ok ($((SECONDS - start)) s)"
