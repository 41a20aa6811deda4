"""A class on one server, in a real Chromium: pages that wait for a worker or for room show
their place, refusals and freed renders show as messages on the page, and the instructor's panel
(?instructor=1) lists the connected viewers and the renders."""
from __future__ import annotations

import threading
import time

import pytest

from renderer import Render
from server.hub import worker_render
from server.scheduler import cpu_cores

from .conftest import LiveServer, free_port
from .test_page import SMALL, open_viewer, wait_pane


class GatedRender(Render):
    """Passes wait for `gate`: renders stay queued as long as a test needs."""
    gate = threading.Event()

    def step(self, spp=1):
        assert GatedRender.gate.wait(60), "the gate was never opened"
        return super().step(spp)


@pytest.fixture(scope="module")
def class_server():
    from server.app import create_app
    srv = LiveServer(create_app(max_resolution=512, max_connections_per_client=2), free_port()).start()
    yield srv
    GatedRender.gate.set()
    srv.stop()


@pytest.fixture
def context(browser, class_server):
    ctx = browser.new_context(viewport={"width": 1500, "height": 900})
    ctx.set_default_timeout(30_000)
    yield ctx
    ctx.close()
    hub = class_server.hub
    hub.render_factory, hub.max_renders, hub.scheduler.workers = worker_render, 64, cpu_cores()
    deadline = time.monotonic() + 15
    while hub.active() and time.monotonic() < deadline:
        time.sleep(0.05)


def badge(page, i):
    return page.locator(".pane .pane-badge").nth(i).text_content()


def test_waiting_panes_show_their_place_then_render(context, class_server):
    page = context.new_page()
    open_viewer(page, class_server)
    hub = class_server.hub
    hub.scheduler.workers = 1               # one worker: the preset's three renders take turns
    GatedRender.gate.clear()
    hub.render_factory = GatedRender
    page.select_option("#preset", "fig16.3")
    # the last pane's render has at least one other queued before it
    page.wait_for_function("""() => {
        const b = document.querySelectorAll('.pane .pane-badge');
        return b.length === 3 && /^waiting: [1-9]\\d* renders? ahead$/.test(b[2].textContent)
            && b[1].textContent.startsWith('waiting');
    }""")
    # the statistics table follows the badges with the next status message
    page.wait_for_function("""() => {
        const s = [...document.querySelectorAll('#stats tbody td.state')].map(td => td.textContent);
        return s.length === 3 && s[1] === 'waiting' && s[2] === 'waiting';
    }""")
    GatedRender.gate.set()
    for i in range(3):
        wait_pane(page, i, "r.spp >= 2", timeout=60_000)
        assert not badge(page, i).startswith("waiting")


def test_a_freed_render_and_a_full_server_show_on_the_page(context, class_server):
    hub = class_server.hub
    a = context.new_page()
    open_viewer(a, class_server)
    wait_pane(a, 0, "r.state === 'done'", timeout=60_000)
    hub.max_renders = 1
    b = context.new_page()
    b.goto(class_server.url + SMALL)
    b.wait_for_function("() => window.pathlab && window.pathlab.state.welcome")
    b.fill("#seed", "5")                    # settings of its own: a second render
    b.locator("#seed").dispatch_event("change")
    b.fill("#target-spp", "65536")
    b.locator("#target-spp").dispatch_event("change")
    wait_pane(b, 0, "r.spp >= 2", timeout=60_000)
    # a's render was done and idle: freed for b's, and a is told so on its pane
    a.wait_for_function("() => document.querySelector('.pane .pane-error').textContent.includes('freed')")
    assert "reset" in a.locator(".pane .pane-error").text_content()
    # b's render is rendering: a new one for a waits in line for room, and a's pane says so
    a.fill("#seed", "9")
    a.locator("#seed").dispatch_event("change")
    a.wait_for_function("() => document.querySelector('.pane .pane-badge').textContent"
                        " === 'waiting for room on the server: next in line'")
    assert a.locator(".pane .pane-error").text_content() == ""
    assert a.evaluate("() => document.querySelector('#stats td.state').textContent") == "waiting"
    # b goes: its render ends, and a's comes in
    b.close()
    wait_pane(a, 0, "r.spp >= 1 && !r.error", timeout=60_000)
    assert a.locator(".pane .pane-badge").text_content() == ""


def test_a_connection_over_the_cap_is_refused_with_a_message(context, class_server):
    pages = [context.new_page() for _ in range(3)]
    for p in pages[:2]:
        open_viewer(p, class_server)
    pages[2].goto(class_server.url + SMALL)
    pages[2].wait_for_function(
        "() => document.getElementById('connection').textContent.startsWith('refused: this server allows 2 connections')")
    assert pages[2].evaluate("() => window.pathlab.state.welcome") is None


def test_the_instructor_panel_lists_viewers_and_renders(context, class_server):
    student = context.new_page()
    open_viewer(student, class_server)
    teacher = context.new_page()
    teacher.goto(class_server.url + "?instructor=1&scale=4")
    assert teacher.locator("#instructor").is_visible()
    teacher.wait_for_function("() => document.querySelectorAll('#instructor-viewers tbody tr').length === 2")
    teacher.wait_for_function("() => document.querySelectorAll('#instructor-renders tbody tr').length === 1")
    row = teacher.locator("#instructor-renders tbody tr").first.text_content()
    assert "cbox/mis" in row and "64×64" in row
    assert "127.0.0.1" in teacher.locator("#instructor-viewers tbody").text_content()
    assert "2 viewers, 1 of 64 renders" in teacher.locator("#instructor-summary").text_content()
    assert not student.locator("#instructor").is_visible()
