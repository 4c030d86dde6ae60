#!/usr/bin/env bash
# The project's one test command (also what CI runs): sets up what the tests
# need on a fresh machine, checks formatting, lints and docs, builds the FMUs
# into dist/, then runs the Rust and the Python (FMPy, libcosim) test suites.
# Tests that need dist/ fail (never skip) when it is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

# gcc builds the C test FMUs, the stand-in vendor library and the importer's
# logging shim; a Debian machine without it gets it here.
if ! command -v cc >/dev/null 2>&1; then
    echo "== installing gcc (Debian)"
    apt-get update -qq && apt-get install -y -qq gcc libc6-dev
fi

echo "== setting up the Python test environment (.venv)"
bash scripts/venv.sh
export PYTHON="$PWD/.venv/bin/python"

# The quality gates come first: formatting, every lint of the workspace
# (`[workspace.lints]` in Cargo.toml) on every target, and the API docs.
for component in rustfmt clippy; do
    if ! cargo "${component/rustfmt/fmt}" --version >/dev/null 2>&1; then
        echo "== installing the $component component"
        rustup component add "$component"
    fi
done
echo "== quality gates: cargo fmt, cargo clippy, cargo doc"
cargo fmt --all --check
cargo clippy --workspace --all-targets -- -D warnings
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps

echo "== building and packaging every FMU into dist/"
cargo xtask dist

echo "== starting the local one-node Slurm cluster (the sweep's Slurm tests submit to it)"
bash scripts/slurm-up.sh
trap 'bash scripts/slurm-down.sh' EXIT

echo "== Rust tests (with the ones that need dist/, built above)"
cargo test --workspace --release --no-fail-fast -- --include-ignored

echo "== Python end-to-end tests (FMPy, libcosim)"
"$PYTHON" -m pytest tests/python -q
