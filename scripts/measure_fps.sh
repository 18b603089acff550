#!/usr/bin/env bash
# Measures how smoothly the desktop app redraws: `sinar gui --measure-fps` runs the diverse
# environment at full speed in a 1400x900 window under Xvfb (Mesa's llvmpipe, software OpenGL),
# counts redraws for SECONDS after a 2 s warm-up, and prints redraws per second, the app's own
# work per frame (stepping the world + building the UI), the time outside the app
# (tessellation, rasterisation, present) and the load average.
#
#   scripts/measure_fps.sh [SECONDS] [ENV.toml] [WIDTHxHEIGHT]
#
# Installs xvfb and Mesa's OpenGL drivers with apt-get if they are missing (needs root). Set
# SINAR_BIN to measure an already built binary instead of building the release one.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-20}"
env_file="${2:-environments/diverse.toml}"
size="${3:-1400x900}"

if ! command -v xvfb-run >/dev/null; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq xvfb xauth libgl1-mesa-dri libegl-mesa0 libxkbcommon-x11-0
fi

if [ -z "${SINAR_BIN:-}" ]; then
    export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-target}"
    cargo build --release -p sinar --quiet
    SINAR_BIN="$CARGO_TARGET_DIR/release/sinar"
fi

echo "cpus: $(nproc), load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
# Software rendering through Mesa (llvmpipe); no GPU needed.
LIBGL_ALWAYS_SOFTWARE=1 WINIT_UNIX_BACKEND=x11 \
    xvfb-run -a -s "-screen 0 1600x1000x24 -nolisten tcp" \
    "$SINAR_BIN" gui "$env_file" --measure-fps "$seconds" --window-size "$size"
