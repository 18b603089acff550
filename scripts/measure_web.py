#!/usr/bin/env python3
"""How fast the page runs: the web build (scripts/web.sh build) in headless Chromium, the
diverse environment at full speed (the full controller), measured like `sinar gui
--measure-fps`: after a 2 s warm-up, the iterations and the frames drawn over SECONDS.

    python3 scripts/measure_web.py [SECONDS] [WIDTHxHEIGHT]

SINAR_WEB_SCREENSHOT=PATH saves the page at the end (docs/web.png). Needs Debian's chromium and Python's playwright (pip install playwright).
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


def main():
    seconds = float(sys.argv[1]) if len(sys.argv) > 1 else 20.0
    width, height = (int(v) for v in (sys.argv[2] if len(sys.argv) > 2 else "1400x900").split("x"))
    handler = functools.partial(Quiet, directory=str(SITE))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    url = f"http://127.0.0.1:{server.server_address[1]}/#env=diverse"
    print(f"cpus: {os.cpu_count()}, load average before: {' '.join(Path('/proc/loadavg').read_text().split()[:3])}")
    with sync_playwright() as p:
        browser = p.chromium.launch(
            executable_path=shutil.which("chromium"),
            headless=True,
            args=["--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist"],
        )
        page = browser.new_page(viewport={"width": width, "height": height})
        page.goto(url)
        page.wait_for_function("() => window.sinar && window.sinar.sinar_frames() > 0", timeout=60_000)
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
    print(f"measure-web: diverse, {width}x{height} page, headless Chromium (SwiftShader WebGL), full speed, {dt:.1f} s after a 2 s warm-up")
    print(f"redraws: {(f1 - f0) / dt:.1f}/s ({int(f1 - f0)} frames)")
    print(f"world: {int(i1)} iterations, {(i1 - i0) / dt:.0f}/s")
    print(f"load average: {' '.join(Path('/proc/loadavg').read_text().split()[:3])}")


if __name__ == "__main__":
    main()
