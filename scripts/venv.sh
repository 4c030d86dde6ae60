#!/usr/bin/env bash
# Creates the project's Python environment for the FMU tests: .venv at the
# repository root with tests/python/requirements.txt installed (FMPy,
# libcosimpy, ecospy, pythonfmu, pythonfmu3, pytest, numpy). Idempotent: when the
# environment exists and already satisfies the requirements nothing is
# installed. Prints the environment's python at the end.
#
#   scripts/venv.sh            create/update, print the path
#   VENV=/some/dir scripts/venv.sh
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="${VENV:-$ROOT/.venv}"
REQ="$ROOT/tests/python/requirements.txt"
PY="$VENV/bin/python"
STAMP="$VENV/.requirements.sha256"

want="$(sha256sum "$REQ" | cut -d' ' -f1)"

if [[ ! -x "$PY" ]]; then
    echo "venv.sh: creating $VENV" >&2
    if ! python3 -m venv "$VENV"; then
        # Debian's own python3 ships venv/ensurepip separately.
        rm -rf "$VENV"
        if command -v apt-get >/dev/null 2>&1 && [[ "$(id -u)" == 0 ]]; then
            echo "venv.sh: installing python3-venv (Debian)" >&2
            apt-get update -qq && apt-get install -y -qq python3-venv >&2
            python3 -m venv "$VENV"
        else
            echo "venv.sh: python3 cannot create a virtual environment; install python3-venv" >&2
            exit 1
        fi
    fi
fi

# ecospy's native engine links Intel TBB, which Debian ships as libtbb12.
if ! ldconfig -p 2>/dev/null | grep -q 'libtbb\.so\.12'; then
    if command -v apt-get >/dev/null 2>&1 && [[ "$(id -u)" == 0 ]]; then
        echo "venv.sh: installing libtbb12 (Debian) for ecospy" >&2
        apt-get update -qq && apt-get install -y -qq libtbb12 >&2
    else
        echo "venv.sh: ecospy needs libtbb.so.12 (Debian: apt-get install libtbb12)" >&2
    fi
fi

satisfied() {
    [[ -f "$STAMP" && "$(cat "$STAMP")" == "$want" ]] || return 1
    # The stamp can outlive a broken environment: check the imports too.
    "$PY" -c "import fmpy, libcosimpy, ecospy, pythonfmu, pythonfmu3, pytest, numpy" >/dev/null 2>&1
}

if satisfied; then
    echo "venv.sh: $VENV already satisfies $(basename "$REQ")" >&2
else
    echo "venv.sh: installing $(basename "$REQ") into $VENV" >&2
    "$PY" -m pip install --disable-pip-version-check --quiet --upgrade pip >&2
    "$PY" -m pip install --disable-pip-version-check --quiet -r "$REQ" >&2
    echo "$want" > "$STAMP"
fi

echo "$PY"
