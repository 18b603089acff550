#!/usr/bin/env python3
"""How fast the page runs: the web build (scripts/web.sh build) in headless Chromium, the
diverse environment at full speed (the full controller), measured like `sinar gui
--measure-fps`: after a 2 s warm-up, the iterations and the frames drawn over SECONDS.

    python3 scripts/measure_web.py [SECONDS] [WIDTHxHEIGHT]
    python3 scripts/measure_web.py --stepping [ITERATIONS]
    python3 scripts/measure_web.py --floor [WIDTHxHEIGHT]
    python3 scripts/measure_web.py --trace [SECONDS]

`--floor` measures what the browser itself allows, without the app: a WebGL page of the same
size that each frame only clears its canvas, then one that also draws one textured, blended
quad of the world view's trail layer (788 x 562 texels, over the whole canvas), 10 s each.

`--trace` records a Chrome trace of the page running diverse at full speed (1400 x 900) and
prints where the browser's processes spent the time (the top events by total duration), to tell
the app's work (the renderer's animation-frame callback) from the drawing and presenting of
the frame (the GPU process).

`--stepping` times the world and its controllers alone, without drawing: three runs of
ITERATIONS (20,000) iterations of diverse in the page (`sinar_fingerprint`, one after the other,
so the later ones run in the browser's optimised code) and three of the same run natively, by
the `fingerprint` example (the release build when there is one: `cargo build --release -p
sinar-gui --example fingerprint --features portable-math`).

SINAR_WEB_GL=mesa draws through Mesa instead of SwiftShader (in a window: run it under
xvfb-run). SINAR_WEB_SCREENSHOT=PATH saves the page at the end (docs/web.png). Needs Debian's chromium and Python's playwright (pip install playwright).
"""

import functools
import http.server
import os
import shutil
import sys
import threading
import time
from pathlib import Path

from playwright.sync_api import sync_playwright

class Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


ROOT = Path(__file__).resolve().parents[1]
SITE = ROOT / "target" / "page"


# How Chromium draws WebGL: SwiftShader, headless (the default), or, with SINAR_WEB_GL=mesa, a
# window on the X display (run under xvfb-run) drawn through ANGLE's OpenGL back end, on Mesa's
# llvmpipe as the desktop app is under Xvfb.
GL = os.environ.get("SINAR_WEB_GL", "swiftshader")


def launch_options():
    if GL == "mesa":
        return dict(headless=False, args=["--use-angle=gl", "--ignore-gpu-blocklist", "--enable-gpu"])
    return dict(headless=True, args=["--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist"])


def browser_page(p, width, height, url):
    browser = p.chromium.launch(executable_path=shutil.which("chromium"), **launch_options())
    page = browser.new_page(viewport={"width": width, "height": height})
    page.goto(url)
    page.wait_for_function("() => window.sinar && window.sinar.sinar_frames() > 0", timeout=60_000)
    return browser, page


def serve():
    handler = functools.partial(Quiet, directory=str(SITE))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return f"http://127.0.0.1:{server.server_address[1]}/"


def load():
    return " ".join(Path("/proc/loadavg").read_text().split()[:3])


def stepping(iterations):
    import subprocess

    env = "environments/diverse.toml"
    print(f"cpus: {os.cpu_count()}, load average before: {load()}")
    with sync_playwright() as p:
        browser, page = browser_page(p, 800, 600, serve() + "#env=diverse")
        timed = f"""() => {{
            const t0 = performance.now();
            const fingerprint = window.sinar.sinar_fingerprint('{env}', {iterations});
            return [fingerprint, performance.now() - t0];
        }}"""
        for run in range(3):
            fingerprint, ms = page.evaluate(timed)
            print(f"page, run {run + 1}: {iterations / (ms / 1000):,.0f} it/s ({ms:.0f} ms, fingerprint {fingerprint})")
        browser.close()
    for profile in ("release", "debug"):
        exe = ROOT / "target" / profile / "examples" / "fingerprint"
        if exe.is_file():
            break
    else:
        sys.exit("no native fingerprint example: cargo build --release -p sinar-gui --example fingerprint --features portable-math")
    for run in range(3):
        t0 = time.perf_counter()
        out = subprocess.run([str(exe), env, str(iterations)], cwd=ROOT, capture_output=True, text=True, check=True)
        s = time.perf_counter() - t0
        print(f"native ({profile}), run {run + 1}: {iterations / s:,.0f} it/s ({s * 1000:.0f} ms with the process's start, {out.stdout.strip()})")
    print(f"load average after: {load()}")


# A page that draws what the floor measures: a clear, and with `#quad` one textured quad (the
# shape of an egui frame holding nothing but the trail layer's texture), counting its frames.
FLOOR_PAGE = """<!doctype html><html><body style="margin:0;overflow:hidden"><canvas id="c"></canvas><script>
const c = document.getElementById('c'); c.width = innerWidth; c.height = innerHeight;
const gl = c.getContext('webgl2', {antialias: false, premultipliedAlpha: true});
const quad = location.hash === '#quad';
function shader(type, src) { const s = gl.createShader(type); gl.shaderSource(s, src); gl.compileShader(s); return s; }
const prog = gl.createProgram();
gl.attachShader(prog, shader(gl.VERTEX_SHADER, `#version 300 es
in vec2 p; out vec2 uv; void main() { uv = p * 0.5 + 0.5; gl_Position = vec4(p, 0, 1); }`));
gl.attachShader(prog, shader(gl.FRAGMENT_SHADER, `#version 300 es
precision mediump float; in vec2 uv; uniform sampler2D t; out vec4 o; void main() { o = texture(t, uv); }`));
gl.linkProgram(prog); gl.useProgram(prog);
gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer());
gl.bufferData(gl.ARRAY_BUFFER, new Float32Array([-1, -1, 1, -1, -1, 1, 1, 1]), gl.STATIC_DRAW);
const at = gl.getAttribLocation(prog, 'p'); gl.enableVertexAttribArray(at);
gl.vertexAttribPointer(at, 2, gl.FLOAT, false, 0, 0);
gl.bindTexture(gl.TEXTURE_2D, gl.createTexture());
gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA, 788, 562, 0, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(788 * 562 * 4).fill(200));
gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
gl.enable(gl.BLEND); gl.blendFunc(gl.ONE, gl.ONE_MINUS_SRC_ALPHA);
window.frames_drawn = 0;
function frame() {
  gl.clearColor(0.9, 0.9, 0.9, 1); gl.clear(gl.COLOR_BUFFER_BIT);
  if (quad) gl.drawArrays(gl.TRIANGLE_STRIP, 0, 4);
  window.frames_drawn++;
  requestAnimationFrame(frame);
}
requestAnimationFrame(frame);
</script></body></html>"""


def floor(width, height):
    import tempfile

    print(f"cpus: {os.cpu_count()}, load average before: {load()}")
    with tempfile.TemporaryDirectory() as tmp, sync_playwright() as p:
        page_file = Path(tmp) / "floor.html"
        page_file.write_text(FLOOR_PAGE)
        for what in ("clear", "quad"):
            browser = p.chromium.launch(executable_path=shutil.which("chromium"), **launch_options())
            page = browser.new_page(viewport={"width": width, "height": height})
            page.goto(page_file.as_uri() + ("#quad" if what == "quad" else ""))
            page.wait_for_function("() => window.frames_drawn > 0", timeout=60_000)
            time.sleep(2.0)
            f0, t0 = page.evaluate("() => [window.frames_drawn, performance.now()]")
            time.sleep(10.0)
            f1, t1 = page.evaluate("() => [window.frames_drawn, performance.now()]")
            browser.close()
            label = "a clear" if what == "clear" else "a clear and one 788 x 562 textured quad"
            print(f"floor, {width}x{height}, {label}: {(f1 - f0) / ((t1 - t0) / 1000):.1f} frames/s")
    print(f"load average after: {load()}")


def trace(seconds):
    import collections
    import json
    import tempfile

    width, height = 1400, 900
    print(f"cpus: {os.cpu_count()}, load average before: {load()}")
    with tempfile.TemporaryDirectory() as tmp, sync_playwright() as p:
        path = Path(tmp) / "trace.json"
        browser, page = browser_page(p, width, height, serve() + "#env=diverse")
        page.mouse.click(width // 2, height // 2)
        page.keyboard.press("Space")
        page.wait_for_function("() => window.sinar.sinar_iteration() > 0", timeout=60_000)
        time.sleep(2.0)
        browser.start_tracing(page=page, path=str(path), categories=["gpu", "viz", "cc", "blink", "v8", "toplevel"])
        f0 = page.evaluate("window.sinar.sinar_frames()")
        time.sleep(seconds)
        f1 = page.evaluate("window.sinar.sinar_frames()")
        browser.stop_tracing()
        browser.close()
        events = json.loads(path.read_text())
    events = events["traceEvents"] if isinstance(events, dict) else events
    meta = lambda kind: {e["pid"] if kind == "process_name" else (e["pid"], e["tid"]): e["args"]["name"] for e in events if e.get("ph") == "M" and e.get("name") == kind}
    processes, threads = meta("process_name"), meta("thread_name")
    total, count = collections.Counter(), collections.Counter()
    for e in events:
        if e.get("ph") == "X" and "dur" in e:
            key = (processes.get(e["pid"], str(e["pid"])), threads.get((e["pid"], e["tid"]), str(e["tid"])), e["name"])
            total[key] += e["dur"]
            count[key] += 1
    frames = int(f1 - f0)
    print(f"trace: {seconds:.0f} s, {frames} frames drawn; the top events by total time (ms in all, ms a frame, calls):")
    for (process, thread, name), us in total.most_common(25):
        print(f"  {us / 1000:8.1f} {us / 1000 / max(frames, 1):7.1f} {count[(process, thread, name)]:6d}  {process} / {thread} / {name}")
    print(f"load average after: {load()}")


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--stepping":
        return stepping(int(sys.argv[2]) if len(sys.argv) > 2 else 20_000)
    if len(sys.argv) > 1 and sys.argv[1] == "--floor":
        size = sys.argv[2] if len(sys.argv) > 2 else "1400x900"
        return floor(*(int(v) for v in size.split("x")))
    if len(sys.argv) > 1 and sys.argv[1] == "--trace":
        return trace(float(sys.argv[2]) if len(sys.argv) > 2 else 6.0)
    seconds = float(sys.argv[1]) if len(sys.argv) > 1 else 20.0
    width, height = (int(v) for v in (sys.argv[2] if len(sys.argv) > 2 else "1400x900").split("x"))
    url = serve() + "#env=diverse"
    print(f"cpus: {os.cpu_count()}, load average before: {load()}")
    with sync_playwright() as p:
        browser, page = browser_page(p, width, height, url)
        page.mouse.click(width // 2, height // 2)
        page.keyboard.press("Space")
        page.wait_for_function("() => window.sinar.sinar_iteration() > 0", timeout=60_000)
        time.sleep(2.0)
        sample = "() => [window.sinar.sinar_iteration(), window.sinar.sinar_frames(), performance.now()]"
        i0, f0, t0 = page.evaluate(sample)
        time.sleep(seconds)
        i1, f1, t1 = page.evaluate(sample)
        shot = os.environ.get("SINAR_WEB_SCREENSHOT")
        if shot:
            page.screenshot(path=shot)
        browser.close()
    dt = (t1 - t0) / 1000.0
    print(f"measure-web: diverse, {width}x{height} page, Chromium ({'Mesa through ANGLE GL, on the X display' if GL == 'mesa' else 'headless, SwiftShader WebGL'}), full speed, {dt:.1f} s after a 2 s warm-up")
    print(f"redraws: {(f1 - f0) / dt:.1f}/s ({int(f1 - f0)} frames)")
    print(f"world: {int(i1)} iterations, {(i1 - i0) / dt:.0f}/s")
    print(f"load average: {load()}")


if __name__ == "__main__":
    main()
