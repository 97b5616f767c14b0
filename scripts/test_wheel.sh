#!/usr/bin/env bash
# The published form of crashrecon: build the abi3 wheel (one wheel for every CPython >= 3.10),
# install it into a clean virtual environment (no system site packages, no checkout on the
# path, no Rust toolchain used after the build) and run every bundled example from it.
# Called by scripts/test.sh; runs alone too: bash scripts/test_wheel.sh [WHEEL_DIR]
set -uo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
wheels=${1:-$work/wheels}

say() { printf '%s\n' "$*"; }
elapsed() { printf '%ds' $(( $(date +%s) - $1 )); }

t0=$(date +%s)
python3 -m maturin --version > /dev/null 2>&1 || { say "maturin is missing: pip install -e '.[test]'"; exit 1; }
python3 -m maturin build --release --quiet -o "$wheels" > "$work/build.log" 2>&1 \
  || { cat "$work/build.log"; say "wheel build failed"; exit 1; }
wheel=$(ls -t "$wheels"/crashrecon-*.whl | head -n 1)
case "$(basename "$wheel")" in
  *-cp310-abi3-*) ;;
  *) say "not an abi3 wheel for CPython >= 3.10: $(basename "$wheel")"; exit 1 ;;
esac
say "built $(basename "$wheel") ($(du -h "$wheel" | cut -f1)) in $(elapsed "$t0")"

t1=$(date +%s)
# --no-compile: a throwaway venv needs no bytecode of numpy, scipy, matplotlib, dask …
# (measured: the dependencies install in 342 s instead of about 985 s at load 16-20)
python3 -m venv "$work/venv" || exit 1
py="$work/venv/bin/python"
"$py" -m pip install --quiet --disable-pip-version-check --no-compile "$wheel" || { say "pip install of the wheel failed"; exit 1; }
say "installed it with its dependencies into a clean venv in $(elapsed "$t1")"

# from outside the checkout: the venv's crashrecon, not python/ of the checkout
cd "$work"
"$py" - "$work/venv" << 'EOF' || exit 1
import sys
from pathlib import Path

import crashrecon
from crashrecon import _core, engine

venv = Path(sys.argv[1]).resolve()
for module in (crashrecon, _core):
    where = Path(module.__file__).resolve()
    if venv not in where.parents:
        sys.exit(f"{module.__name__} was imported from {where}, not from the venv {venv}")
print(f"engine {engine.version()} from {Path(_core.__file__).name}")
EOF
t2=$(date +%s)
for case in "$root"/examples/*.yaml "$root"/examples/3d/*.yaml; do
  name=$(basename "$case" .yaml)
  "$work/venv/bin/crashrecon" simulate "$case" -o "$work/out/$name" > /dev/null \
    || { say "example failed from the wheel: $case"; exit 1; }
  for file in result.json timeseries.csv scene.png animation.html; do
    [ -s "$work/out/$name/$file" ] || { say "$case: $file not written"; exit 1; }
  done
  say "ok from the wheel: ${case#"$root"/}"
done
say "examples from the wheel in $(elapsed "$t2"); wheel step $(elapsed "$t0") in all"
