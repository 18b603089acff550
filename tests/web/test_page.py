"""The app in a real browser: the web build (`scripts/web.sh build`, into target/page/) served
locally and driven in headless Chromium through Playwright.

Skipped, with the reason, when the build, Chromium or Playwright is missing; with CI set, the
same is a failure (.ci/run builds and installs all three).

SINAR_WEB_SCREENSHOT=PATH saves the page as it runs (docs/web.png).
"""

import functools
import http.server
import io
import os
import shutil
import threading
from pathlib import Path

import pytest

class Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


ROOT = Path(__file__).resolve().parents[2]
SITE = ROOT / "target" / "page"
ENVIRONMENTS = ROOT / "environments"


def missing(reason):
    if os.environ.get("CI"):
        pytest.fail(f"CI: {reason}")
    pytest.skip(reason)


def chromium_path():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


@pytest.fixture(scope="module")
def site():
    if not (SITE / "index.html").is_file() or not (SITE / "sinar_gui_bg.wasm").is_file():
        missing(f"no web build in {SITE.relative_to(ROOT)}: run scripts/web.sh build")
    handler = functools.partial(Quiet, directory=str(SITE))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}/"
    server.shutdown()


@pytest.fixture(scope="module")
def browser():
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        missing("playwright is not installed (pip install playwright)")
    executable = chromium_path()
    if executable is None:
        missing("no chromium on the PATH (apt-get install chromium)")
    with sync_playwright() as p:
        browser = p.chromium.launch(
            executable_path=executable,
            headless=True,
            # WebGL without a GPU: Chromium's software GL.
            args=["--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist"],
        )
        yield browser
        browser.close()


class Page:
    """A page of the app with the console's errors collected."""

    def __init__(self, browser, url):
        self.errors = []
        self.page = browser.new_page(viewport={"width": 1400, "height": 900})
        self.page.on("pageerror", lambda e: self.errors.append(f"page error: {e}"))
        self.page.on(
            "console",
            lambda m: self.errors.append(f"console: {m.text}") if m.type == "error" else None,
        )
        self.page.goto(url)
        # The app has drawn (it draws again only on input or while running).
        self.page.wait_for_function("() => window.sinar && window.sinar.sinar_frames() > 0", timeout=60_000)

    def call(self, name):
        return self.page.evaluate(f"() => window.sinar.{name}()")

    def wait(self, condition, timeout=60_000):
        self.page.wait_for_function(f"() => {condition}", timeout=timeout)


def distinct_colours(png):
    from PIL import Image

    image = Image.open(io.BytesIO(png)).convert("RGB")
    return len(image.getcolors(maxcolors=1 << 24))


def test_the_page_draws_runs_and_opens_files(site, browser, tmp_path):
    pytest.importorskip("PIL", reason="Pillow is not installed (pip install pillow)")
    page = Page(browser, site)
    assert page.errors == []
    assert page.call("sinar_document") == "diverse"
    # A drawn app has panels, text and the room: many colours; a blank canvas has one.
    shot = page.page.screenshot()
    assert distinct_colours(shot) > 50, "the canvas looks blank"

    # A malformed file shows the app's usual error and changes nothing.
    page.page.set_input_files(
        "#sinar-open",
        files=[{"name": "broken.toml", "mimeType": "text/plain", "buffer": b"size = [1, \x00"}],
    )
    page.wait("window.sinar.sinar_status().startsWith('not opened')")
    assert page.call("sinar_document") == "diverse"

    # A good file opens through the file input.
    page.page.set_input_files("#sinar-open", str(ENVIRONMENTS / "simple.toml"))
    page.wait("window.sinar.sinar_document() === 'simple'")
    assert page.call("sinar_iteration") == 0

    # Space starts the run (the canvas has the keyboard once clicked on an empty spot).
    page.page.mouse.click(700, 450)
    page.page.keyboard.press("Space")
    page.wait("window.sinar.sinar_iteration() > 0")
    first = page.call("sinar_iteration")
    page.wait(f"window.sinar.sinar_iteration() > {first} + 100")

    shot_path = os.environ.get("SINAR_WEB_SCREENSHOT")
    if shot_path:
        Path(shot_path).write_bytes(page.page.screenshot())
    assert page.errors == []


def test_save_hands_the_file_to_the_browser_as_a_download(site, browser):
    page = Page(browser, site)
    page.page.set_input_files("#sinar-open", str(ENVIRONMENTS / "simple.toml"))
    page.wait("window.sinar.sinar_document() === 'simple'")
    page.page.mouse.click(700, 450)
    with page.page.expect_download(timeout=60_000) as saved:
        page.page.keyboard.press("Control+S")
    download = saved.value
    assert download.suggested_filename == "simple.toml"
    text = Path(download.path()).read_text()
    # The environment as opened: the same room and objects, read back by the same reader.
    assert text == (ENVIRONMENTS / "simple.toml").read_text()
    assert page.errors == []


def test_a_link_opens_its_room(site, browser):
    page = Page(browser, site + "#env=maze")
    assert page.call("sinar_document") == "maze"
    # The page keeps the room in its address: that address opens it again.
    page.wait("location.hash.startsWith('#room=')")
    link = page.page.evaluate("() => location.href")
    again = Page(browser, site + "#env=simple")
    again.page.goto(link)
    again.page.reload()
    again.wait("window.sinar && window.sinar.sinar_frames() > 0")
    assert again.call("sinar_document") == "maze"
    broken = Page(browser, site + "#room=not-a-room")
    assert broken.call("sinar_document") == "diverse"
    assert broken.call("sinar_status").startswith("the link's room")
    assert page.errors == [] and again.errors == [] and broken.errors == []


# Long enough that the page and a desktop build with other elementary functions would part: the
# desktop's default build (the C library's sin and cos) parts from the page at iteration 3,637.
FINGERPRINT_ITERATIONS = 20_000
BUILD_PORTABLE = "cargo build --profile test -p sinar-gui --example fingerprint --features portable-math"


def native_fingerprint(environment, iterations):
    """The fingerprint of the same run natively, by the `fingerprint` example built with the
    page's elementary functions (`BUILD_PORTABLE`, which `.ci/run` runs)."""
    import subprocess

    for profile in ("debug", "release"):
        exe = ROOT / "target" / profile / "examples" / "fingerprint"
        if exe.is_file():
            out = subprocess.run(
                [str(exe), str(environment), str(iterations)],
                cwd=ROOT, capture_output=True, text=True, check=True,
            )
            fingerprint, math = out.stdout.split()
            if math != "portable":
                missing(f"{exe} computes with the platform's sin and cos, the page with libm's: {BUILD_PORTABLE}")
            return fingerprint
    missing(f"no native fingerprint example: {BUILD_PORTABLE}")


def test_the_page_runs_bit_for_bit_as_the_desktop_app_with_the_same_math(site, browser):
    native = native_fingerprint("environments/diverse.toml", FINGERPRINT_ITERATIONS)
    page = Page(browser, site)
    in_page = page.page.evaluate(
        f"() => window.sinar.sinar_fingerprint('environments/diverse.toml', {FINGERPRINT_ITERATIONS})"
    )
    assert len(native) == 16
    assert in_page == native
    assert page.errors == []
