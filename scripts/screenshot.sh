#!/usr/bin/env bash
# Takes docs/gui.png: runs `sinar gui` on the rich room of the experiments (diverse-inner) at full speed under Xvfb
# (Mesa's software OpenGL), lets it run a few seconds, and has the app save a screenshot of its
# own window before it closes. Also prints the frame-time statistics of the run.
#
#   scripts/screenshot.sh [SECONDS] [OUTPUT.png]
#
# Installs xvfb and Mesa's OpenGL drivers with apt-get if they are missing (needs root).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-6}"
out="${2:-docs/gui.png}"

if ! command -v Xvfb >/dev/null || ! command -v optipng >/dev/null; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq xvfb libgl1-mesa-dri libegl-mesa0 libxkbcommon-x11-0 optipng
fi

export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-target}"
cargo build --release -p sinar --quiet
bin="$CARGO_TARGET_DIR/release/sinar"

display=":${DISPLAY_NUMBER:-97}"
Xvfb "$display" -screen 0 1600x1000x24 -nolisten tcp >/dev/null 2>&1 &
xvfb_pid=$!
trap 'kill "$xvfb_pid" 2>/dev/null || true' EXIT
sleep 1

# Software rendering through Mesa (llvmpipe); no GPU needed.
DISPLAY="$display" LIBGL_ALWAYS_SOFTWARE=1 WINIT_UNIX_BACKEND=x11 \
    "$bin" gui environments/diverse-inner.toml --run --frame-stats \
    --exit-after "$seconds" --screenshot "$out"
# Lossless recompression: the same pixels in well under half the bytes.
optipng -quiet -o2 -strip all "$out"
echo "wrote $out"
