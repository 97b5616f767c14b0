#!/usr/bin/env bash
# Run every test of crashrecon: install (builds the Rust extension), Rust tests, Python
# tests, and every bundled example through the CLI. Works on a fresh machine.
set -uo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n== %s\n' "$*"; }

step "install (pip, builds crashrecon._core with maturin)"
python3 -m pip install --quiet -e ".[test,parquet]" || exit 1

step "import layers (lint-imports: the contracts in pyproject.toml)"
# a back-arrow (a lower layer importing a higher one) fails the build before any test runs
lint-imports || exit 1

# the browser tests drive Debian's chromium (no browser download); install it if we can
if [ ! -x /usr/bin/chromium ] && [ "$(id -u)" = 0 ] && command -v apt-get > /dev/null; then
  step "install chromium for the browser tests"
  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium > /dev/null) \
    || echo "chromium could not be installed: browser tests will be skipped"
fi

step "Rust core tests"
cargo test -p crashrecon-core --release || exit 1

step "fuzz and non-finite batch, short budgets (docs/fuzzing.md)"
# the stable fuzz driver for 5 s (the libFuzzer target needs cargo-fuzz: see the doc), and
# 20,000 random batch rows with NaN/inf values, every one of which must be flagged
(cd fuzz && cargo run --quiet --release --no-default-features --bin drive -- --seed 0 --seconds 5) || exit 1
cargo run --quiet --release -p crashrecon-core --example nonfinite_batch -- --samples 20000 --seed 0 || exit 1

step "Python tests (unit, API, every README command, browser end-to-end, full RICSAC validation tracking)"
# the optimizer tables of the RICSAC report (3a fitted, 3b blind, 3c, 3e, 3f; about 12 minutes on 2 cores) are
# tracked too: CI fails if a blind speed error regresses (issue 7)
# CRASHRECON_FRESH_BUILD: the core was just built, so its provenance commit must be HEAD
CRASHRECON_FRESH_BUILD=1 CRASHRECON_VALIDATION_FULL=1 python3 -m pytest -q -rs --durations=30 tests/python tests/e2e
rc=$?
# pytest exit code 5 means "no tests collected"; it must not fail CI on its own
if [ "$rc" -ne 0 ] && [ "$rc" -ne 5 ]; then exit "$rc"; fi

step "examples"
out=$(mktemp -d)
for case in examples/*.yaml examples/3d/*.yaml; do
  name=$(basename "$case" .yaml)
  crashrecon simulate "$case" -o "$out/$name" > /dev/null || { echo "example failed: $case"; exit 1; }
  echo "ok: $case"
done
rm -rf "$out"

step "abi3 wheel: built, installed into a clean venv, every example run from it (scripts/test_wheel.sh)"
bash scripts/test_wheel.sh || exit 1
echo "all tests passed"
