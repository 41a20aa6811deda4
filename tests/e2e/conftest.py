"""Fixtures for the browser tests: the viewer served by uvicorn on a free loopback port, and
Debian's Chromium driven by Playwright. A missing browser fails these tests; set
PATHLAB_NO_BROWSER=1 to skip them on purpose."""
from __future__ import annotations

import os
import shutil
import socket
import threading
import time

import pytest

CHROMIUM = os.environ.get("PATHLAB_CHROMIUM", "/usr/bin/chromium")
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="session")
def browser():
    if os.environ.get("PATHLAB_NO_BROWSER") == "1":
        pytest.skip("PATHLAB_NO_BROWSER=1: browser tests skipped on request")
    if not (os.path.isfile(CHROMIUM) or shutil.which(CHROMIUM)):
        pytest.fail(f"no Chromium at {CHROMIUM}: apt-get install -y chromium (or set PATHLAB_NO_BROWSER=1)")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        pytest.fail("the playwright package is missing: pip install playwright")
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        yield b
        b.close()


class LiveServer:
    def __init__(self, app, port):
        import uvicorn
        self.app = app
        self.port = port
        self.url = f"http://127.0.0.1:{port}/"
        self.server = uvicorn.Server(uvicorn.Config(app, host="127.0.0.1", port=port, log_level="warning",
                                                    ws_per_message_deflate=False))
        self.thread = threading.Thread(target=self.server.run, name="uvicorn-test", daemon=True)

    def start(self):
        self.thread.start()
        deadline = time.monotonic() + 20
        while not self.server.started:
            if time.monotonic() > deadline or not self.thread.is_alive():
                raise RuntimeError("the test server did not start")
            time.sleep(0.05)
        return self

    def stop(self):
        self.server.should_exit = True
        self.thread.join(15)

    @property
    def hub(self):
        return self.app.state.hub


def serve(**options):
    """A test server of create_app(max_resolution=512, **options) on a free port, for a
    fixture to `yield from`: stopped when the fixture ends."""
    from server.app import create_app
    srv = LiveServer(create_app(max_resolution=512, **options), free_port()).start()
    try:
        yield srv
    finally:
        srv.stop()


@pytest.fixture(scope="module")
def live_server():
    yield from serve(max_renders=4)


def watched_page(context):
    """A new page of the context that records its script errors in `errors`."""
    pg = context.new_page()
    pg.errors = []
    pg.on("pageerror", lambda e: pg.errors.append(str(e)))
    pg.on("console", lambda m: m.type == "error" and pg.errors.append(m.text))
    pg.set_default_timeout(30_000)
    return pg


@pytest.fixture
def page(browser, live_server):
    context = browser.new_context(viewport={"width": 1500, "height": 900})
    pg = watched_page(context)
    yield pg
    context.close()
    # every render of this page ends once it is gone
    deadline = time.monotonic() + 15
    while live_server.hub.active() and time.monotonic() < deadline:
        time.sleep(0.05)
