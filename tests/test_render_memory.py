"""What a server's render holds (server/job.py, hub.py over renderer/film.py's late buffers):
the film's sums of the image and its statistics from the first pass, a view's buffers only
once a pane shows it, filled with the passes before by tracing them again; the memory bound
charged with what the renders hold, so that renders of distinct settings fit where they did
not when every render kept every buffer."""
from __future__ import annotations

from pathlib import Path

import numpy as np
from starlette.testclient import TestClient

from renderer import Render, Settings, load_scene
from server import protocol as P
from server.app import create_app
from test_server import Page, render_threads, wait_until

ROOT = Path(__file__).resolve().parents[1]
#: what a render of the page held when every render kept every buffer a view can show:
#: 2 + 25 sums of 24 bytes a pixel and a snapshot layer of 6 bytes for each
EVERY_BUFFER_PIXEL_BYTES = 27 * (24 + 6)


def direct_render(spp, **settings):
    scene = load_scene(ROOT / "scenes" / "cbox.xml")
    r = Render(scene, Settings(width=32, height=32, buffers=P.ALL_BUFFERS, threads=1, **settings),
               parallel="threads")
    r.step(spp)
    return r


def test_a_view_shown_after_the_render_is_done_holds_every_pass_of_it():
    app = create_app(max_resolution=64, render_threads=1)
    with TestClient(app) as c, c.websocket_connect("/ws") as ws:
        page = Page(ws)
        page.set_pane(target_spp=12, estimator="mis", width=32, height=32)
        gen = page.wait_json("pane")["gen"]
        page.wait_done(0)
        job = app.state.hub.jobs[0]
        assert not any(job.render.holds(n) for n in P.BUFFER_CODES)     # the image's sums alone
        plain = job.memory
        page.set_pane(target_spp=12, estimator="mis", width=32, height=32, view={"component": "indirect"})
        n = len(page.messages)
        # while it traces the passes before, its stats say how many the view holds
        done = page.wait(lambda m: m[0] == "json" and m[1]["type"] == "stats" and m[1]["state"] == "done"
                         and m[1]["gen"] == gen and not m[1]["layer_spp"]
                         and any(f[0] == "frame" and f[1]["buffer"] == "indirect" and f[1]["seq"] == m[1]["seq"]
                                 for f in page.messages[n:]), 120, "the view complete")[1]
        _, h, px = next(f for f in page.messages[n:] if f[0] == "frame" and f[1]["buffer"] == "indirect"
                        and f[1]["seq"] == done["seq"])
        partial = [m[1]["layer_spp"]["indirect"] for m in page.messages[n:]
                   if m[0] == "json" and m[1]["type"] == "stats" and m[1]["layer_spp"]]
        assert all(0 <= k < 12 for k in partial), partial
        assert done["spp"] == 12 and h["spp"] == 12
        assert job.render.holds("indirect") and not job.render.holds("bounce3")
        assert job.render.buffer_spp("indirect") == 12 and job.render.spp == 12
        assert job.memory > plain
    r = direct_render(12, estimator="mis")
    want = r.buffer("indirect").astype(np.float16).astype(np.float32)
    np.testing.assert_allclose(px, want, rtol=2e-3, atol=1e-4)
    wait_until(lambda: not render_threads(), 10)


def test_renders_of_distinct_settings_fit_where_fewer_did():
    """A bound of 8 MiB held 2 renders of 64x64 when each kept every buffer (3.3 MB); ten
    renders of distinct settings now render side by side, none waits in line, none freed."""
    mib, pixels, n = 8, 64 * 64, 10
    assert (mib << 20) // (EVERY_BUFFER_PIXEL_BYTES * pixels) == 2
    app = create_app(max_resolution=64, max_memory_mib=mib, render_threads=1)
    with TestClient(app) as c, c.websocket_connect("/ws") as ws1, c.websocket_connect("/ws") as ws2:
        pages = [Page(ws1), Page(ws2)]
        for i in range(n):
            pages[i % 2].set_pane(pane=i // 2, target_spp=4096, estimator=("mis", "nee")[i % 2], seed=10 + i)
        for i in range(n):
            pages[i % 2].wait_json("pane", pane=i // 2)
        # all of them render at once: each gets frames while every other is still rendering
        for i in range(n):
            pages[i % 2].wait_stats(timeout=120, pane=i // 2, state="rendering")
        st = c.get("/api/status").json()
        assert st["renders"] == n and st["in_line"] == 0, st
        assert st["memory_mib"] < mib and app.state.hub.evictions == 0
        assert all(j["state"] == "rendering" for j in st["jobs"]), [j["state"] for j in st["jobs"]]
        errors = [m[1] for p in pages for m in p.messages if m[0] == "json" and m[1]["type"] in ("error", "queue")
                  and (m[1]["type"] == "error" or m[1].get("room"))]
        assert not errors, errors
    wait_until(lambda: not render_threads(), 10)
