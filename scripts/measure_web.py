#!/usr/bin/env python3
"""How fast the page runs: the web build (scripts/web.sh build) in headless Chromium, the
diverse environment at full speed (the full controller), measured like `sinar gui
--measure-fps`: after a 2 s warm-up, the iterations and the frames drawn over SECONDS.

    python3 scripts/measure_web.py [SECONDS] [WIDTHxHEIGHT]
    python3 scripts/measure_web.py --stepping [ITERATIONS]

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


def browser_page(p, width, height, url):
    if GL == "mesa":
        options = dict(headless=False, args=["--use-angle=gl", "--ignore-gpu-blocklist", "--enable-gpu"])
    else:
        options = dict(headless=True, args=["--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist"])
    browser = p.chromium.launch(executable_path=shutil.which("chromium"), **options)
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


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--stepping":
        return stepping(int(sys.argv[2]) if len(sys.argv) > 2 else 20_000)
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
