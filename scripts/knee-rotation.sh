#!/usr/bin/env bash
# The main job on a fresh machine: build the harness and the FMUs, package
# dist/ (FMUs and dist/systems/knee_rotation.ssp), run the paper's
# knee-rotation experiment (conventional vs complemented controller on the
# same simulated patient) and print where the report is.
#
#   bash scripts/knee-rotation.sh [--stop-time T] [--set comp.var=value]...
#
# Output directory: $OUT (default results/knee-rotation/). Extra arguments
# go to `harness experiment knee-rotation` (see `--help`).
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v cargo >/dev/null 2>&1; then
    echo "knee-rotation.sh: needs a Rust toolchain (cargo); install it with rustup (https://rustup.rs)" >&2
    exit 1
fi

echo "== building the harness (release)"
cargo build --release -p harness

echo "== building and packaging the FMUs and the SSP system into dist/"
if ! cargo xtask dist; then
    echo "knee-rotation.sh: WARNING: 'cargo xtask dist' failed; the experiment falls back to the same system with the FMUs' models in process (it says so in its output and report)" >&2
fi

echo "== running the knee-rotation experiment"
OUT="${OUT:-results/knee-rotation}"
target/release/harness experiment knee-rotation --out "$OUT" --no-build "$@"
echo
echo "The report is in $OUT/report.md (numbers in $OUT/report.json, figures $OUT/fig*.png, runs $OUT/*.csv)."
