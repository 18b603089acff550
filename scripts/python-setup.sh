#!/usr/bin/env bash
# One command from a fresh clone to `import sinar`: creates .venv (or the folder given as
# $1), installs maturin and the test dependencies from the package index, and builds and
# installs the package from this source tree (`maturin develop --release`, editable: the
# Python files are used in place). Needs python3 with venv and a Rust toolchain.
#   scripts/python-setup.sh            # then: .venv/bin/python -m pytest
#   SINAR_PY_EXTRAS="" scripts/python-setup.sh   # without pettingzoo, supersuit and ray
set -euo pipefail
cd "$(dirname "$0")/.."
venv="${1:-.venv}"
extras="${SINAR_PY_EXTRAS-pettingzoo supersuit ray}"

if ! python3 -c "import venv, ensurepip" >/dev/null 2>&1; then
  echo "python3 lacks venv/ensurepip; on Debian: apt-get install python3-venv" >&2
  exit 1
fi
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/python" -m pip install -q --upgrade pip
# shellcheck disable=SC2086  # the extras are separate package names
# pygame: render_mode="human"'s window (tested with SDL's dummy driver); mypy: the stubs' test.
"$venv/bin/python" -m pip install -q "maturin>=1.9,<2" numpy pandas gymnasium pytest pygame mypy $extras
# An extension built before the wheel was abi3 (_sinar.cpython-3XX-*.so) would shadow the new
# _sinar.abi3.so in the source tree; remove it.
rm -f python/sinar/_sinar.cpython-*.so
VIRTUAL_ENV="$(cd "$venv" && pwd)" PATH="$(cd "$venv" && pwd)/bin:$PATH" \
  "$venv/bin/maturin" develop --release --quiet
"$venv/bin/python" -c "import sinar, sinar.gym; print('sinar', sinar.World(sinar.environment_path('simple')))"
