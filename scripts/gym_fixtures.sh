#!/usr/bin/env bash
# Regenerate the Gymnasium fixtures in tests/fixtures/gym/ in a virtual environment of its own.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
venv="${GYM_VENV:-$here/../target/gym-venv}"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet gymnasium==1.4.0
fi
"$venv/bin/python" "$here/gym_fixtures.py"
