#!/usr/bin/env bash
# Measures what a zoom costs once a run is long: `sinar gui ENV --frame-stats` in a 1400x900
# window under Xvfb (Mesa's llvmpipe, software OpenGL), trails kept for the whole run (View →
# "whole run, however long", clicked with xdotool), the run started with Space at full speed;
# once it has run ITERATIONS iterations, NOTCHES wheel notches over the world view, 0.4 s apart.
# With PERF=FILE, `perf record` samples the app from the first notch for 5 s into FILE.
# Prints the load, and `--frame-stats`'s lines: the run's progress and trails, each gesture's frames (the zoom frame and
# those that redraw the trail layer at the new scale), each one's time from its start to the
# next frame's start, and the trails it drew.
#
#   scripts/measure_zoom.sh [ITERATIONS] [ENV.toml] [NOTCHES]
#
# Installs xvfb, xdotool and Mesa's OpenGL drivers with apt-get if they are missing (needs
# root). Set SINAR_BIN to measure an already built binary instead of building the release one.
# The clicks are at the View menu's place in a 1400x900 window (the app's layout as of this
# script); the script fails if the trails did not end up kept for the whole run.
set -euo pipefail
cd "$(dirname "$0")/.."
iterations="${1:-2000000}"
env_file="${2:-environments/diverse-inner.toml}"
notches="${3:-6}"

if ! command -v Xvfb >/dev/null || ! command -v xdotool >/dev/null; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq xvfb xdotool libgl1-mesa-dri libegl-mesa0 libxkbcommon-x11-0
fi

if [ -z "${SINAR_BIN:-}" ]; then
    export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-target}"
    cargo build --release -p sinar --quiet
    SINAR_BIN="$CARGO_TARGET_DIR/release/sinar"
fi

work="$(mktemp -d)"
xvfb_pid=""
app_pid=""
cleanup() {
    [ -n "$app_pid" ] && kill "$app_pid" 2>/dev/null || true
    [ -n "$xvfb_pid" ] && kill "$xvfb_pid" 2>/dev/null || true
    rm -rf "$work"
}
trap cleanup EXIT

# A display of its own: Xvfb picks a free number and writes it to the fd given.
Xvfb -displayfd 3 -screen 0 1600x1000x24 -nolisten tcp 3>"$work/display" 2>/dev/null &
xvfb_pid=$!
for _ in $(seq 50); do [ -s "$work/display" ] && break; sleep 0.1; done
export DISPLAY=":$(cat "$work/display")"

echo "cpus: $(nproc), load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
LIBGL_ALWAYS_SOFTWARE=1 WINIT_UNIX_BACKEND=x11 \
    "$SINAR_BIN" gui "$env_file" --frame-stats --window-size 1400x900 2>"$work/log" &
app_pid=$!
window="$(xdotool search --sync --name '^SINAR')"
sleep 3
# View menu, then "whole run, however long"; a click on the status line closes the menu, one
# on Start starts the run (keys would need the window focused, which Xvfb alone does not do).
xdotool mousemove --window "$window" 1091 20 click 1
sleep 1
xdotool mousemove --window "$window" 1200 143 click 1
sleep 0.5
xdotool mousemove --window "$window" 700 60 click 1
sleep 0.5
xdotool mousemove --window "$window" 30 37 click 1
sleep 0.5
# The wheel zooms about the cursor: the middle of the world view.
xdotool mousemove --window "$window" 660 392

# `--frame-stats` says each time the run passes another 250,000 iterations, with the trails.
reached() {
    grep -o 'frame stats: [0-9]* iterations run' "$work/log" | awk '{print $3}' | tail -n 1
}
while :; do
    n="$(reached || true)"
    [ -n "$n" ] && [ "$n" -ge "$iterations" ] && break
    kill -0 "$app_pid" 2>/dev/null || { cat "$work/log" >&2; echo "the app quit" >&2; exit 1; }
    sleep 2
done
if ! grep 'iterations run' "$work/log" | tail -n 1 | grep -q 'trails: whole run, however long'; then
    grep 'iterations run' "$work/log" | tail -n 1 >&2
    echo "the trails are not kept for the whole run: the View menu was not where it was clicked" >&2
    exit 1
fi
grep 'iterations run' "$work/log" | tail -n 1
echo "load average at the zoom: $(cut -d' ' -f1-3 /proc/loadavg)"
moved_before="$(grep -c 'the view moved' "$work/log" || true)"
perf_pid=""
if [ -n "${PERF:-}" ]; then
    perf record -F 499 -g -p "$app_pid" -o "$PERF" -- sleep 5 2>/dev/null &
    perf_pid=$!
fi
for _ in $(seq "$notches"); do
    xdotool click 4
    sleep 0.4
done
sleep 3
[ -n "$perf_pid" ] && wait "$perf_pid"
kill -TERM "$app_pid"
wait "$app_pid" 2>/dev/null || true
app_pid=""
# The lines of the gestures before the zoom (a fit at the start) are not the zoom's.
if ! grep 'the view moved' "$work/log" | tail -n +"$((moved_before + 1))" | grep .; then
    echo "the app told no frames of the zoom" >&2
    exit 1
fi
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
