#!/usr/bin/env bash
# The test command: every suite, Rust and Python. Fails on the first failure.
#   scripts/test.sh
# The Python suite runs in .venv-test/, made here with what it needs from PyPI (maturin,
# numpy, gymnasium, pytest, ray); the package is built from python/ by `pip install`.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"

echo "== cargo test (Rust: the library, the CLI, the reference runs)"
cargo test --locked

echo "== Python: the hfriq package (python/)"
venv="$root/.venv-test"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv" 2>/dev/null || {
        # Debian's python3 without its venv module: virtualenv from PyPI instead.
        python3 -m pip install --quiet --user virtualenv
        python3 -m virtualenv --quiet "$venv"
    }
fi
"$venv/bin/python" -m pip install --quiet --upgrade pip
"$venv/bin/python" -m pip install --quiet maturin numpy gymnasium pytest ray
"$venv/bin/python" -m pip install --quiet "$root/python"
# The Python tests compare against the CLI that `cargo test` has just built, in cargo's
# target folder (CARGO_TARGET_DIR when set, relative to the project as cargo reads it).
target_dir="${CARGO_TARGET_DIR:-target}"
case "$target_dir" in /*) ;; *) target_dir="$root/$target_dir" ;; esac
HFRIQ_BIN="$target_dir/debug/hfriq" RAY_DISABLE_USAGE_STATS=1 "$venv/bin/python" -m pytest -q "$root/python/tests"
