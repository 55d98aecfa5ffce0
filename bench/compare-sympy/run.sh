#!/usr/bin/env bash
# SymPy mechanics against kane on the Tu (2020) wheelset and the n-link pendulum on a cart.
# Creates .venv here, installs the pinned requirements from PyPI, runs compare.py
# (arguments are passed on, e.g. ./run.sh --models wheelset). See README.md.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
venv="$here/.venv"
python="${PYTHON:-python3}"

die() {
    echo "run.sh: $*" >&2
    exit 1
}

command -v "$python" >/dev/null 2>&1 ||
    die "no Python interpreter '$python' on PATH (set PYTHON=/path/to/python3.11+)"
"$python" -c 'import sys; sys.exit(sys.version_info < (3, 11))' ||
    die "$("$python" --version 2>&1) is too old: NumPy $(grep -i '^numpy==' "$here/requirements.txt" | cut -d= -f3) needs Python 3.11 or newer"
command -v cargo >/dev/null 2>&1 || die "cargo not found: the kane side runs through cargo"

if [[ ! -x "$venv/bin/python" ]]; then
    "$python" -m venv "$venv" ||
        die "could not create the virtual environment $venv (on Debian: apt-get install python3-venv)"
fi

# Requirements already installed at the pinned versions need no network; anything
# missing comes from the package index.
if ! "$venv/bin/python" -m pip install --quiet --disable-pip-version-check \
    --timeout 30 --retries 2 -r "$here/requirements.txt"; then
    die "could not install $(grep -v '^#' "$here/requirements.txt" | tr '\n' ' ')from the package index: is PyPI reachable (proxy, network)?"
fi

exec "$venv/bin/python" "$here/compare.py" "$@"
