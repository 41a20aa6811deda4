"""The viewer's server over its WebSocket (Starlette's TestClient), on small renders."""
from __future__ import annotations

import json
import os
import threading
import time

import anyio
import numpy as np
import pytest
from starlette.testclient import TestClient

from renderer import Render
from server.app import create_app
from server.hub import next_milestone
from server.scheduler import THREAD_PREFIX, cpu_cores
from server import protocol as P
from server.protocol import HEADER, MAGIC, MAX_MESSAGE_BYTES, decode_frame

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")

SMALL = {"width": 64, "height": 64}


def render_threads():
    return [t for t in threading.enumerate() if t.name.startswith(THREAD_PREFIX)]


def wait_until(pred, timeout=10.0, what="condition"):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if pred():
            return
        time.sleep(0.02)
    raise AssertionError(f"timed out waiting for {what}")


def new_threads(baseline):
    """Threads started since `baseline`, other than the test client's event loop thread and
    its idle executor workers."""
    return [t.name for t in threading.enumerate() if t.ident not in baseline
            and not t.name.startswith(("asyncio_", "asyncio-portal", "AnyIO worker"))]


class Page:
    """A WebSocket client that keeps every message and can wait for one, with a timeout."""

    def __init__(self, ws):
        self.ws = ws
        self.messages = []          # ("json", dict) or ("frame", header, pixels)
        self.welcome = self.wait_json("welcome")

    def send(self, msg):
        self.ws.send_text(json.dumps(msg) if not isinstance(msg, str) else msg)

    def set_pane(self, pane=0, scene="cbox", target_spp=8, view=None, paused=None, **settings):
        msg = {"type": "set_pane", "pane": pane, "scene": scene, "target_spp": target_spp,
               "settings": {**SMALL, **settings}}
        if view:
            msg["view"] = view
        if paused is not None:
            msg["paused"] = paused
        self.send(msg)

    def recv(self, timeout=10.0):
        async def get(rx):
            with anyio.fail_after(timeout):
                return await rx.receive()
        m = self.ws.portal.call(get, self.ws._send_rx)
        if m["type"] == "websocket.close":
            raise AssertionError(f"socket closed: {m}")
        if m.get("bytes") is not None:
            header, pixels = decode_frame(m["bytes"])
            item = ("frame", header, pixels)
        else:
            item = ("json", json.loads(m["text"]))
        self.messages.append(item)
        return item

    def wait(self, pred, timeout=15.0, what="message"):
        deadline = time.monotonic() + timeout
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                raise AssertionError(f"timed out waiting for {what}; last: {self.summary()[-6:]}")
            try:
                item = self.recv(left)
            except TimeoutError:
                continue
            if pred(item):
                return item

    def seen_or_wait(self, pred, timeout=30.0, what="message"):
        """Like wait, but a message received earlier counts too."""
        for m in self.messages:
            if pred(m):
                return m
        return self.wait(pred, timeout, what)

    def wait_json(self, type_, timeout=15.0, **match):
        return self.wait(lambda m: m[0] == "json" and m[1]["type"] == type_
                         and all(m[1].get(k) == v for k, v in match.items()),
                         timeout, f"{type_} {match}")[1]

    def wait_frame(self, timeout=15.0, **match):
        return self.wait(lambda m: m[0] == "frame" and all(m[1].get(k) == v for k, v in match.items()),
                         timeout, f"frame {match}")

    def wait_stats(self, timeout=30.0, **match):
        return self.wait_json("stats", timeout, **match)

    def wait_done(self, pane=0, timeout=30.0):
        """The stats message that says the pane is done (one received earlier counts)."""
        return self.seen_or_wait(lambda m: m[0] == "json" and m[1]["type"] == "stats" and m[1]["pane"] == pane
                                 and m[1]["state"] == "done", timeout, f"pane {pane} done")[1]

    def roundtrip(self):
        """Everything the server sent before a pong to this ping."""
        n = len(self.messages)
        self.send({"type": "ping"})
        self.wait_json("pong")
        return self.messages[n:]

    def summary(self):
        return [((m[1]["type"] + (" " + m[1]["message"] if m[1]["type"] == "error" else ""))
                 if m[0] == "json" else f"frame {m[1]['buffer']} g{m[1]['gen']} spp{m[1]['spp']}")
                for m in self.messages]


@pytest.fixture
def app():
    return create_app(max_renders=4, max_resolution=256, max_spp=4096, render_threads=1)


@pytest.fixture
def client(app):
    with TestClient(app) as c:
        yield c
    wait_until(lambda: not render_threads(), what="render threads to end")


def connect(client) -> tuple:
    cm = client.websocket_connect("/ws")
    return cm, Page(cm.__enter__())


@pytest.fixture
def page(client):
    with client.websocket_connect("/ws") as ws:
        yield Page(ws)


# -- streaming ------------------------------------------------------------------------------

def test_welcome_lists_scenes_and_limits(page):
    w = page.welcome
    names = [s["name"] for s in w["scenes"]]
    assert "cbox" in names and "veach_mis" in names
    assert w["default_scene"] == "cbox"
    assert w["limits"]["max_resolution"] == 256 and w["limits"]["max_spp"] == 4096
    assert w["settings"] == json.loads(json.dumps(P.settings_schema()))     # the page's form
    assert "double-count" in w["settings"]["mistakes"] and "no-offset" in w["settings"]["mistakes"]
    assert "bug" not in w["settings"]["options"] and "options" not in w


def test_frames_have_valid_headers_and_spp_grows(page):
    page.set_pane(target_spp=12)
    ack = page.wait_json("pane")
    assert ack["width"] == 64 and ack["height"] == 64 and ack["gen"] >= 1
    last = page.wait_stats(spp=12)
    assert last["state"] == "done" and last["gen"] == ack["gen"]
    frames = [m for m in page.messages if m[0] == "frame" and m[1]["buffer"] == "mean"]
    assert frames, page.summary()
    spps = [f[1]["spp"] for f in frames]
    assert spps == sorted(spps) and spps[-1] == 12 and len(set(spps)) >= 2
    seqs = [f[1]["seq"] for f in frames]
    assert seqs == sorted(seqs) and len(set(seqs)) == len(seqs)
    for _, h, px in frames:
        assert (h["version"], h["channels"], h["dtype"], h["pane"]) == (1, 3, 1, 0)
        assert (h["width"], h["height"], h["gen"]) == (64, 64, ack["gen"])
        assert px.shape == (64, 64, 3) and np.isfinite(px).all() and px.min() >= 0
    assert frames[-1][2].mean() > 0.01            # the Cornell box is lit
    # statistics: samples/s, relative standard error, and relMSE against the reference
    assert last["samples_per_second"] > 0 and last["rel_stderr"] > 0
    assert ack["has_reference"] and 0 < last["relmse"] < 10
    history = [p for m in page.messages if m[0] == "json" and m[1]["type"] == "stats" for p in m[1]["history"]]
    assert [p[0] for p in history] == sorted(set(p[0] for p in history)) and history[-1][0] == 12


def test_raw_frame_layout(page):
    """The binary header is 40 bytes, little-endian, followed by H*W*3 float16 values."""
    page.set_pane(target_spp=1)
    page.wait_stats(spp=1)
    raw = []
    orig = page.ws.receive
    page.send({"type": "control", "action": "reset"})
    page.wait_json("pane")
    # read the next binary frame raw
    while True:
        m = orig()
        if m.get("bytes") is not None:
            raw = m["bytes"]
            break
    assert raw[:4] == MAGIC and HEADER.size == 40
    fields = HEADER.unpack_from(raw)
    assert fields[1] == 1 and fields[2] == 1 and fields[3] == 3
    assert len(raw) == 40 + 64 * 64 * 3 * 2
    assert np.isfinite(np.frombuffer(raw, np.float16, offset=40)).all()


def test_target_spp_is_exact_and_panes_of_one_render_share_it(page, app):
    """The 1/4/16 spp figure: three panes with the same settings share one render and each
    stops at exactly its target."""
    for pane, spp in enumerate((1, 4, 16)):
        page.set_pane(pane=pane, target_spp=spp, estimator="nee")
    for pane in range(3):
        page.seen_or_wait(lambda m, p=pane: m[0] == "json" and m[1]["type"] == "stats" and m[1]["pane"] == p
                          and m[1]["state"] == "done", 30, f"pane {pane} done")
    assert app.state.hub.active() == 1
    for pane, spp in enumerate((1, 4, 16)):
        frames = [m[1]["spp"] for m in page.messages if m[0] == "frame" and m[1]["pane"] == pane
                  and m[1]["buffer"] == "mean"]
        assert frames and frames[-1] == spp and max(frames) == spp, (pane, frames)


def test_the_sampler_is_a_pane_setting(page):
    """A page chooses the sampler per pane, null for the scene file's (cbox.xml's
    independent): the render is the renderer's with that sampler (as the frame's float16)."""
    from common import builtin_scene
    from renderer import Settings
    images = {}
    for sampler in ("sobol", None):
        page.set_pane(target_spp=2, estimator="nee", sampler=sampler)
        ack = page.wait_json("pane")
        assert ack["settings"]["sampler"] == sampler
        _, h, images[sampler] = page.wait_frame(gen=ack["gen"], spp=2, buffer="mean")
        with Render(builtin_scene("cbox"), Settings(**SMALL, estimator="nee",
                                                    sampler=sampler or "independent")) as r:
            r.step(2)
            assert np.array_equal(images[sampler], r.mean().astype(np.float16).astype(np.float32)), sampler
    assert not np.array_equal(images["sobol"], images[None])


def test_direct_illumination_and_mis_toggles_change_the_stream(page):
    gens, images = [], []
    for est in ("bsdf", "nee", "mis"):
        page.set_pane(target_spp=4, estimator=est)
        ack = page.wait_json("pane")
        assert ack["settings"]["estimator"] == est
        gens.append(ack["gen"])
        _, h, px = page.wait_frame(gen=ack["gen"], spp=4, buffer="mean")
        images.append(px)
        # no frame of an older generation arrives once the new one is announced
        idx = next(i for i, m in enumerate(page.messages) if m[0] == "json" and m[1].get("gen") == ack["gen"])
        assert all(m[1]["gen"] >= ack["gen"] for m in page.messages[idx:] if m[0] == "frame")
    assert len(set(gens)) == 3 and gens == sorted(gens)
    for a in range(3):
        for b in range(a + 1, 3):
            assert not np.array_equal(images[a], images[b])
    # all three estimate the same image
    means = [im.mean() for im in images]
    assert max(means) / min(means) < 1.5


def test_heuristic_change_is_a_new_render_but_target_change_is_not(page):
    page.set_pane(target_spp=2, estimator="mis")
    g1 = page.wait_json("pane")["gen"]
    page.wait_stats(spp=2)
    page.set_pane(target_spp=4, estimator="mis")
    ack = page.wait_json("pane")
    assert ack["gen"] == g1                     # same render, continued
    page.wait_stats(spp=4, gen=g1)
    page.set_pane(target_spp=4, estimator="mis", heuristic="power")
    assert page.wait_json("pane")["gen"] > g1


def test_split_buffers_and_heatmap_layers(page):
    page.set_pane(target_spp=3, view={"component": "direct", "heatmap": "stderr"})
    ack = page.wait_json("pane")
    page.wait_stats(spp=3)
    got = {m[1]["buffer"] for m in page.messages if m[0] == "frame" and m[1]["gen"] == ack["gen"]}
    assert {"direct", "stderr"} <= got
    # switching between parts of the same split is the same render
    page.set_pane(target_spp=3, view={"component": "indirect"})
    assert page.wait_json("pane")["gen"] == ack["gen"]
    _, h, px = page.wait_frame(buffer="indirect")
    assert h["spp"] == 3 and px.shape == (64, 64, 3)
    page.set_pane(target_spp=2, view={"component": "bounce1"})
    ack2 = page.wait_json("pane")
    _, h, px = page.wait_frame(buffer="bounce1", gen=ack2["gen"], spp=2)
    assert px.mean() > 0                        # direct light: paths of two segments


def test_pause_step_resume(page):
    page.set_pane(target_spp=64, paused=True)
    page.wait_json("pane")
    assert not [m for m in page.roundtrip() if m[0] == "frame"]
    page.send({"type": "control", "action": "step"})
    page.wait_stats(spp=1)
    t0 = time.monotonic()
    page.send({"type": "control", "action": "step"})
    st = page.wait_stats(spp=2)
    # a step's round trip is one pass and its snapshot on this machine: a render that went
    # on would show a frame within a few of them, so "no frame" is waited for that long
    quiet = 3 * (time.monotonic() - t0)
    time.sleep(max(0.3, quiet))
    assert not [m for m in page.roundtrip() if m[0] == "frame" and m[1]["spp"] > 2]
    page.send({"type": "control", "action": "resume"})
    page.wait(lambda m: m[0] == "frame" and m[1]["spp"] > 2, 15, "frames after resume")
    page.send({"type": "control", "action": "pause"})
    st = page.wait_stats(state="paused")
    spp = st["spp"]
    time.sleep(max(0.4, quiet))
    later = [m[1]["spp"] for m in page.roundtrip() if m[0] == "frame"]
    assert all(s <= spp for s in later)


def test_reset_starts_again_from_zero(page):
    page.set_pane(target_spp=4)
    g = page.wait_json("pane")["gen"]
    page.wait_stats(spp=4)
    page.send({"type": "control", "action": "reset"})
    g2 = page.wait_json("pane")["gen"]
    assert g2 > g
    st = page.seen_or_wait(lambda m: m[0] == "json" and m[1]["type"] == "stats" and m[1]["gen"] == g2
                           and m[1]["history"], 30)[1]
    assert st["history_reset"] and st["history"][0][0] == 1


def test_equal_spp_sync_keeps_panes_together(page):
    page.send({"type": "sync", "mode": "spp"})
    page.wait_json("sync")
    page.set_pane(pane=0, target_spp=12, estimator="bsdf")
    page.set_pane(pane=1, target_spp=12, estimator="mis", max_depth=3)
    for p in (0, 1):
        page.seen_or_wait(lambda m, p=p: m[0] == "json" and m[1]["type"] == "stats" and m[1]["pane"] == p
                          and m[1]["spp"] == 12, 40, f"pane {p} at 12 spp")
    # every frame lands on a sync point and no pane ran past the next one above the other's
    seen = {0: 0, 1: 0}
    for m in page.messages:
        if m[0] == "frame" and m[1]["buffer"] == "mean":
            p, s = m[1]["pane"], m[1]["spp"]
            assert s <= next_milestone(seen[1 - p]) or s <= seen[1 - p], (p, s, seen)
            seen[p] = s


def test_equal_time_sync_stops_at_the_time_budget(page):
    page.send({"type": "sync", "mode": "time", "target_seconds": 0.5})
    page.set_pane(pane=0, target_spp=4096, estimator="bsdf")
    page.set_pane(pane=1, target_spp=4096, estimator="nee")
    for p in (0, 1):
        st = page.seen_or_wait(lambda m, p=p: m[0] == "json" and m[1]["type"] == "stats" and m[1]["pane"] == p
                               and m[1]["state"] == "done", 30, f"pane {p} out of time")[1]
        # the budget is checked between chunks of passes: it can be overrun by a pass or two,
        # whose time (seconds / spp, measured by this render) is allowed on top of 1 s
        assert 0.3 < st["seconds"] < 1.5 + 2 * st["seconds"] / st["spp"], st


# -- sharing, stopping, the cap -------------------------------------------------------------

def test_two_clients_with_the_same_settings_share_one_render(client, app):
    cm1, a = connect(client)
    cm2, b = connect(client)
    try:
        a.set_pane(target_spp=6, estimator="nee")
        b.set_pane(target_spp=6, estimator="nee")
        a.wait_json("pane")
        b.wait_json("pane")
        assert app.state.hub.active() == 1
        sa, sb = a.wait_stats(spp=6), b.wait_stats(spp=6)
        assert sa["viewers"] == 2 or sb["viewers"] == 2
        fa = [m for m in a.messages if m[0] == "frame" and m[1]["spp"] == 6][-1][2]
        fb = [m for m in b.messages if m[0] == "frame" and m[1]["spp"] == 6][-1][2]
        np.testing.assert_array_equal(fa, fb)
        # a different setting is a render of its own
        b.set_pane(target_spp=6, estimator="bsdf")
        b.wait_json("pane")
        assert app.state.hub.active() == 2
    finally:
        cm1.__exit__(None, None, None)
        cm2.__exit__(None, None, None)


def test_a_page_that_comes_later_shares_a_render_already_past_its_target(client, app):
    """The lecture's 1/4/16 spp step, then a follower with the same panes: its 1-spp and
    4-spp panes join the render, already at 16 spp, and are shown the frames and numbers the
    first page saw at 1 and 4 spp; the server renders once. Then the first page's panes
    move on to other targets, as on a step change, and the second page's follow them."""
    cm1, a = connect(client)
    cm2, b = connect(client)
    try:
        def figure(page):
            for pane, spp in enumerate((1, 4, 16)):
                page.set_pane(pane=pane, target_spp=spp, estimator="bsdf")
            return [page.wait_done(pane) for pane in range(3)]

        def last_frame(page, pane):
            return [m for m in page.messages if m[0] == "frame" and m[1]["pane"] == pane
                    and m[1]["buffer"] == "mean"][-1]

        def history(page, pane):
            return [h for m in page.messages if m[0] == "json" and m[1]["type"] == "stats"
                    and m[1]["pane"] == pane for h in m[1]["history"]]

        first = figure(a)
        wait_until(lambda: app.state.hub.jobs[0].spp == 16, what="the render at 16 spp")
        later = figure(b)
        assert app.state.hub.active() == 1 and app.state.hub.jobs[0].viewers() == 6
        for pane, spp in enumerate((1, 4, 16)):
            fa, fb = last_frame(a, pane), last_frame(b, pane)
            assert fa[1]["spp"] == fb[1]["spp"] == spp
            np.testing.assert_array_equal(fa[2], fb[2])
            for k in ("spp", "rel_stderr", "relmse", "relmse_est", "seconds"):
                assert first[pane][k] == later[pane][k], (pane, k)
            assert history(b, pane) == history(a, pane) and history(b, pane)[-1][0] == spp
        # the frames kept for the viewers that stop at 1 and 4 spp count against the bound
        job = app.state.hub.jobs[0]
        assert sorted(job.kept) == [1, 4, 16] and job.memory > job.film_memory
        # the next step: both pages' pane 0 goes on to 64 spp in the same render
        for page in (a, b):
            page.set_pane(pane=0, target_spp=64, estimator="bsdf")
        sa, sb = a.wait_stats(pane=0, spp=64), b.wait_stats(pane=0, spp=64)
        assert app.state.hub.active() == 1 and sa["relmse"] == sb["relmse"]
        assert sorted(job.kept) == [4, 16, 64]           # nobody stops at 1 spp any more
    finally:
        cm1.__exit__(None, None, None)
        cm2.__exit__(None, None, None)


def test_a_setting_returned_to_continues_where_it_was(client, app):
    """DI off, then on again: the render with DI on was kept, idle, and the pane finds it at
    its spp and goes on from there; the page's kept renders go with the page."""
    hub = app.state.hub
    cm, page = connect(client)
    try:
        page.set_pane(target_spp=4096, estimator="nee")
        g = page.wait_json("pane")["gen"]
        before = page.wait(lambda m: m[0] == "json" and m[1]["type"] == "stats" and m[1]["gen"] == g
                           and m[1]["spp"] >= 12, 30, "12 spp with DI on")[1]["spp"]
        page.set_pane(target_spp=4096, estimator="bsdf")
        g = page.wait_json("pane")["gen"]
        page.wait_stats(gen=g)
        kept = [j for j in hub.jobs if j.viewers() == 0]
        assert len(kept) == 1 and kept[0].spp >= before and not kept[0].wants_slice()
        sched = hub.scheduler          # the slice under way when it was left ends, then no more
        wait_until(lambda: kept[0] not in sched.running and kept[0] not in sched.ready, 10, "its slice to end")
        at = kept[0].spp
        time.sleep(0.3)
        assert kept[0].spp == at                         # kept idle: it renders for nobody
        page.set_pane(target_spp=4096, estimator="nee")
        g = page.wait_json("pane")["gen"]
        first = page.wait_stats(gen=g)
        assert first["spp"] == at and first["history_reset"] and first["history"][-1][0] == at
        # and on from there (a slice may pass at + 4 without a frame at exactly that spp)
        page.wait(lambda m: m[0] == "json" and m[1]["type"] == "stats" and m[1]["gen"] == g
                  and m[1]["spp"] >= at + 4, 30, f"stats of {at + 4} spp or more")
        assert hub.active() == 2 and kept[0] in hub.jobs and kept[0].viewers() == 1
        assert client.get("/api/status").json()["jobs"][1]["state"] == "kept"
    finally:
        cm.__exit__(None, None, None)
    wait_until(lambda: hub.active() == 0, 10, "the page's kept renders to go with it")


def test_kept_renders_are_the_first_freed_and_at_most_a_few_a_page():
    app = create_app(max_renders=3, max_resolution=256, render_threads=1)
    hub = app.state.hub
    with TestClient(app) as c, c.websocket_connect("/ws") as ws:
        page = Page(ws)
        page.set_pane(pane=0, target_spp=2, estimator="bsdf")
        page.wait_done(0)
        for seed in (1, 2, 3):               # pane 1 leaves two renders behind, then a third
            page.set_pane(pane=1, target_spp=2, estimator="nee", seed=seed)
            g = page.wait_json("pane", pane=1)["gen"]
            page.wait_stats(gen=g, spp=2)
        # at most 3 renders: pane 0's (done, watched), pane 1's, and the newest kept one
        assert hub.active() == 3 and sorted(j.settings.seed for j in hub.jobs if j.viewers() == 0) == [2]
        assert not [m for m in page.messages if m[0] == "json" and m[1]["type"] == "error"]
        assert hub.jobs[0].viewers() == 1                # the watched one stays
    from server.hub import Recent
    r = Recent(size=2)
    assert r.add("a") == [] and r.add("b") == [] and r.add("a") == [] and r.add("c") == ["b"]
    assert r.jobs == ["a", "c"]
    wait_until(lambda: hub.active() == 0 and not render_threads(), 10)


def test_render_stops_when_the_last_viewer_leaves(client, app):
    baseline = {t.ident for t in threading.enumerate()}
    cm1, a = connect(client)
    cm2, b = connect(client)
    a.set_pane(target_spp=4096, estimator="mis")
    b.set_pane(target_spp=4096, estimator="mis")
    a.wait_frame()
    b.wait_frame()
    assert app.state.hub.active() == 1 and len(render_threads()) == 1
    cm1.__exit__(None, None, None)
    # the server has seen a leave once a stats message counts one viewer
    b.wait(lambda m: m[0] == "json" and m[1]["type"] == "stats" and m[1]["viewers"] == 1, 15,
           "stats after the first viewer left")
    assert app.state.hub.active() == 1          # b still watches
    n = len([m for m in b.messages if m[0] == "frame"])
    b.wait(lambda m: m[0] == "frame", 10)
    assert len([m for m in b.messages if m[0] == "frame"]) > n
    cm2.__exit__(None, None, None)
    wait_until(lambda: app.state.hub.active() == 0 and not render_threads(), 10, "render to stop")
    wait_until(lambda: not new_threads(baseline), 10, "no threads left behind")


def test_renders_trace_in_worker_processes():
    """The server's renders (one thread each) trace their passes in worker processes, so two
    of them side by side do not queue for one GIL; the images are those of one thread."""
    from renderer import workers
    app = create_app(max_resolution=256)
    with TestClient(app) as client:
        with client.websocket_connect("/ws") as ws:
            page = Page(ws)
            page.set_pane(target_spp=8)
            page.wait(lambda m: m[0] == "json" and m[1]["type"] == "stats" and m[1].get("spp", 0) >= 8,
                      60, "8 spp")
            job = app.state.hub.jobs[0]
            assert job.render.parallel == "processes" and job.render.threads == 1
            # alone, it leases a worker a core (the image does not depend on it)
            assert job.render.workers == cpu_cores()
            assert workers.running_pids()
            with Render(job.scene, job.settings.replace(threads=1), parallel="threads") as r:
                r.step(job.render.spp)
                assert np.array_equal(r.mean(), job.render.mean())


def test_a_render_alone_leases_a_worker_a_core_and_shares_them_otherwise():
    """Scheduler.lease_for: every core for a slice of the only render running or waiting,
    its own threads as soon as another runs or waits."""
    from server.scheduler import Scheduler
    from renderer import Settings

    class Job:
        settings = Settings(threads=1)
    a, b = Job(), Job()
    s = Scheduler(2)
    s.running = {a}
    assert s.lease_for(a) == cpu_cores()
    s.running = {a, b}
    assert s.lease_for(a) == 1
    s.running, s.ready = {a}, [b]
    assert s.lease_for(a) == 1


def test_render_thread_pool_is_closed():
    """Renders of two threads each: by the worker processes (the default), whose work is
    traced there, or by a thread pool of their own, whose threads end with the render."""
    from renderer import workers

    def threaded(scene, settings):
        return Render(scene, settings, parallel="threads")

    baseline = {t.ident for t in threading.enumerate()}
    for factory, threads_then in ((None, 1), (threaded, 2)):     # the job thread (and its pool)
        app = create_app(max_resolution=256, render_threads=2, render_factory=factory)
        with TestClient(app) as client:
            with client.websocket_connect("/ws") as ws:
                page = Page(ws)
                page.set_pane(target_spp=4096)
                page.wait_frame()
                page.wait_frame()
                assert len(new_threads(baseline)) >= threads_then
                if factory is None:
                    assert len(workers.shared_pool().pids) >= 2
            wait_until(lambda: app.state.hub.active() == 0, 10)
            wait_until(lambda: not new_threads(baseline), 10, "render and pool threads to end")


def test_render_cap_is_honoured(client):
    app = create_app(max_renders=2, max_resolution=256, render_threads=1)
    with TestClient(app) as c, c.websocket_connect("/ws") as ws:
        page = Page(ws)
        page.set_pane(pane=0, target_spp=4096, estimator="mis")
        page.set_pane(pane=1, target_spp=4096, estimator="bsdf")
        page.wait_json("pane", pane=0)
        page.wait_json("pane", pane=1)
        # a third render waits in line for room, told its place, and holds nothing
        page.set_pane(pane=2, target_spp=4096, estimator="nee")
        page.wait_json("pane", pane=2)
        q = page.wait_json("queue", pane=2)
        assert q["room"] and q["ahead"] == 0
        assert app.state.hub.active() == 2 and c.get("/api/status").json()["in_line"] == 1
        # the same settings as a running render share it: no new render needed
        page.set_pane(pane=2, target_spp=4096, estimator="mis")
        page.wait_json("pane", pane=2)
        assert app.state.hub.active() == 2 and not app.state.hub.line
        # a pane may change its own render at the cap (the render it leaves makes room)
        page.set_pane(pane=1, target_spp=4096, estimator="nee")
        g = page.wait_json("pane", pane=1)["gen"]
        page.wait_stats(gen=g)
        assert app.state.hub.active() == 2
        # a second page waits in line too, and comes in when a render ends
        with c.websocket_connect("/ws") as ws2:
            other = Page(ws2)
            other.set_pane(target_spp=8, estimator="bsdf", max_depth=2)
            assert other.wait_json("queue")["room"]
            page.send({"type": "remove_pane", "pane": 1})
            other.wait_stats(spp=8)
            assert app.state.hub.active() == 2
    wait_until(lambda: app.state.hub.active() == 0 and not render_threads(), 10)


# -- scheduling: every render progresses, on no more threads than the cores -----------------

class GatedRender(Render):
    """A render whose passes wait for `gate`: renders stay queued as long as a test needs."""
    gate = threading.Event()

    def step(self, spp=1):
        assert GatedRender.gate.wait(60), "the gate was never opened"
        return super().step(spp)


def test_a_class_of_renders_all_progress_on_at_most_the_cores():
    """12 pages with 12 distinct settings on one server: every one reaches its 16 spp, and
    no more worker threads ever run than the cores (each render single-threaded)."""
    app = create_app(max_resolution=256, max_connections_per_client=32)
    hub = app.state.hub
    cores = len(os.sched_getaffinity(0))
    seen = []
    stop = threading.Event()

    def watch():
        while not stop.is_set():
            seen.append(len(render_threads()))
            time.sleep(0.01)
    watcher = threading.Thread(target=watch)
    with TestClient(app) as c:
        cms = [c.websocket_connect("/ws") for _ in range(12)]
        pages = [Page(cm.__enter__()) for cm in cms]
        watcher.start()
        try:
            for i, p in enumerate(pages):
                p.set_pane(target_spp=16, width=32, height=32, estimator=("mis", "nee", "bsdf")[i % 3], seed=i)
            for p in pages:
                p.seen_or_wait(lambda m: m[0] == "json" and m[1]["type"] == "stats" and m[1]["spp"] == 16,
                               120, "16 spp")
            assert hub.active() == 12
            for p in pages:
                assert not [m for m in p.messages if m[0] == "json" and m[1]["type"] == "error"], p.summary()
                spps = [m[1]["spp"] for m in p.messages if m[0] == "frame" and m[1]["buffer"] == "mean"]
                assert spps and spps[-1] == 16 and spps == sorted(spps)
            status = c.get("/api/status").json()
            assert status["workers"] == cores and len(status["viewers"]) == 12
            assert len(status["jobs"]) == 12 and {j["state"] for j in status["jobs"]} == {"idle"}
        finally:
            stop.set()
            watcher.join()
            for cm in cms:
                cm.__exit__(None, None, None)
    assert max(seen) <= cores, max(seen)
    assert 1 <= hub.scheduler.most_running <= cores
    wait_until(lambda: hub.active() == 0 and not render_threads(), 10)


def test_renders_interleave_by_the_time_each_has_had():
    """Two long renders on one worker: neither waits for the other to finish, and the render
    times they have had stay within two of their slices of each other."""
    app = create_app(max_resolution=256, render_threads=1)
    hub = app.state.hub
    hub.scheduler.workers = 1               # one core's worth: the renders must take turns
    with TestClient(app) as c, c.websocket_connect("/ws") as ws:
        page = Page(ws)
        page.set_pane(pane=0, target_spp=4096, estimator="nee")
        page.set_pane(pane=1, target_spp=4096, estimator="bsdf")
        for pane in (0, 1):
            page.seen_or_wait(lambda m, p=pane: m[0] == "frame" and m[1]["pane"] == p and m[1]["spp"] >= 8,
                              60, f"pane {pane} at 8 spp")
        jobs = {j["id"]: j for j in c.get("/api/status").json()["jobs"]}
        assert len(jobs) == 2 and all(j["spp"] >= 8 for j in jobs.values())
        with hub.scheduler.cond:
            a, b = (j.vtime for j in hub.jobs)
        longest = max(j.longest_slice for j in hub.jobs)
        assert abs(a - b) <= 2 * longest, (a, b, longest)
    wait_until(lambda: hub.active() == 0 and not render_threads(), 10)


def test_a_waiting_page_is_told_its_place():
    """With the workers busy, a new render waits in the queue: its page gets 'queue' messages
    with the renders ahead of it, counting down, then its frames."""
    GatedRender.gate.clear()
    app = create_app(max_resolution=256, max_connections_per_client=32, render_factory=GatedRender)
    hub = app.state.hub
    workers = hub.scheduler.workers
    n = workers + 3
    with TestClient(app) as c:
        cms = [c.websocket_connect("/ws") for _ in range(n)]
        pages = [Page(cm.__enter__()) for cm in cms]
        try:
            for i, p in enumerate(pages):
                p.set_pane(target_spp=2, width=16, height=16, seed=i)
                p.wait_json("pane")
            wait_until(lambda: hub.scheduler.most_running == workers, 10, "the workers to be busy")
            # with every worker busy, the renders queued before the last page's are ahead of
            # it (its first message may count more: the workers take their renders meanwhile)
            pages[-1].seen_or_wait(lambda m: m[0] == "json" and m[1]["type"] == "queue"
                                   and m[1]["ahead"] == n - workers - 1, 10, "its place")
            GatedRender.gate.set()
            for p in pages:
                p.seen_or_wait(lambda m: m[0] == "json" and m[1]["type"] == "stats" and m[1]["spp"] == 2, 60)
            places = [m[1]["ahead"] for m in pages[-1].messages if m[0] == "json" and m[1]["type"] == "queue"]
            assert places == sorted(places, reverse=True) and places[0] <= n - 1, places
        finally:
            GatedRender.gate.set()
            for cm in cms:
                cm.__exit__(None, None, None)
    wait_until(lambda: hub.active() == 0 and not render_threads(), 10)


def test_at_the_bound_the_oldest_idle_render_is_freed_and_its_viewer_told():
    app = create_app(max_renders=2, max_resolution=256, render_threads=1)
    with TestClient(app) as c, c.websocket_connect("/ws") as ws:
        page = Page(ws)
        page.set_pane(pane=0, target_spp=2, estimator="bsdf")
        page.wait_done(0)
        page.set_pane(pane=1, target_spp=4096, estimator="nee")
        page.wait_json("pane", pane=1)
        # a third render: pane 0's, done and idle, is freed for it
        page.set_pane(pane=2, target_spp=4096, estimator="mis")
        page.wait_json("pane", pane=2)
        err = page.wait_json("error", code="render_freed")
        assert err["pane"] == 0 and "reset" in err["message"]
        assert app.state.hub.active() == 2 and app.state.hub.evictions == 1
        # every render held is rendering: a fourth waits in line, told its place
        page.set_pane(pane=3, target_spp=4096, estimator="mis", seed=3)
        g3 = page.wait_json("pane", pane=3)["gen"]
        q = page.wait_json("queue", pane=3)
        assert q["room"] and q["ahead"] == 0 and app.state.hub.active() == 2
        # a render that ends makes room: pane 1's, removed (kept a moment, then freed for it)
        page.send({"type": "remove_pane", "pane": 1})
        page.wait_stats(gen=g3)
        assert app.state.hub.active() == 2
        # the freed pane starts again on reset, once there is room
        page.send({"type": "remove_pane", "pane": 3})
        page.send({"type": "control", "action": "reset", "pane": 0})
        g = page.wait_json("pane", pane=0)["gen"]
        page.wait_stats(gen=g, spp=2)
    wait_until(lambda: app.state.hub.active() == 0 and not render_threads(), 10)


def test_a_done_render_still_in_its_worker_s_hands_is_idle_and_can_be_freed():
    """Between a job's last frame (the page is told it is done) and its worker putting it
    down, the job is still in the scheduler's hands: it is idle all the same and is freed at
    the bound, not counted as rendering (the window is short, but a loaded machine hits it)."""
    app = create_app(max_renders=2, max_resolution=256, render_threads=1)
    hub = app.state.hub
    with TestClient(app) as c, c.websocket_connect("/ws") as ws:
        page = Page(ws)
        page.set_pane(pane=0, target_spp=2, estimator="bsdf")
        page.wait_done(0)
        done = hub.jobs[0]
        sched = hub.scheduler
        wait_until(lambda: done not in sched.running and done not in sched.ready, 10,
                   "the worker to put it down")
        with sched.cond:
            sched.running.add(done)              # as if its worker had not yet returned
        try:
            page.set_pane(pane=1, target_spp=4096, estimator="nee")
            page.wait_json("pane", pane=1)
            page.set_pane(pane=2, target_spp=4096, estimator="mis")
            page.wait(lambda m: m[0] == "json" and (m[1]["type"] == "pane" and m[1]["pane"] == 2
                                                    or m[1]["type"] == "error"), 15, "pane 2")
            assert page.messages[-1][1]["type"] == "pane", page.messages[-1][1]
            assert hub.evictions == 1 and done.cancelled
        finally:
            with sched.cond:
                sched.running.discard(done)
            sched.wake(done)
    wait_until(lambda: hub.active() == 0 and not render_threads(), 10)


def test_memory_bound_refuses_a_render_larger_than_it():
    app = create_app(max_resolution=256, max_memory_mib=1, render_threads=1)
    with TestClient(app) as c, c.websocket_connect("/ws") as ws:
        page = Page(ws)
        page.set_pane(target_spp=2, width=256, height=256)
        err = page.wait_json("error")
        assert err["code"] == "render_limit" and "MiB" in err["message"] and "lower resolution" in err["message"]
        page.set_pane(target_spp=2, width=32, height=32)         # 32x32 is 0.8 MiB
        page.wait_stats(spp=2)
        assert c.get("/api/status").json()["memory_mib"] < 1


def test_messages_over_the_rate_are_refused_with_a_message_and_pings_are_free():
    app = create_app(max_resolution=256, max_messages_per_second=5, render_threads=1)
    with TestClient(app) as c, c.websocket_connect("/ws") as ws:
        page = Page(ws)
        t0 = time.monotonic()
        for _ in range(30):
            page.send({"type": "sync", "mode": "none"})
        for _ in range(30):             # each is answered: "sync", or refused with an error
            page.wait(lambda m: m[0] == "json" and m[1]["type"] in ("sync", "error"), 15, "an answer")
        span = time.monotonic() - t0
        for _ in range(30):
            page.send({"type": "ping"})
        for _ in range(30):
            page.wait_json("pong")
        refused = [m[1] for m in page.messages if m[0] == "json" and m[1]["type"] == "error"]
        # the bucket holds 2 s worth, and refills at 5 a second while the burst is read (how
        # long that takes depends on the machine: `span`, measured around it)
        assert 10 <= 30 - len(refused) <= 12 + 5 * span, (len(refused), span)
        assert {e["code"] for e in refused} == {"rate_limit"}
        assert "5 a second" in refused[0]["message"] and refused[0]["request"] == "sync"
        assert c.get("/api/status").json()["viewers"][0]["refused"] == len(refused)


def test_connections_per_address_are_capped_with_a_message():
    from starlette.websockets import WebSocketDisconnect
    app = create_app(max_resolution=256, max_connections_per_client=2)
    with TestClient(app) as c, c.websocket_connect("/ws") as a, c.websocket_connect("/ws") as b:
        Page(a), Page(b)
        with c.websocket_connect("/ws") as third:
            err = json.loads(third.receive_text())
            assert err["code"] == "connection_limit" and "2 connections" in err["message"]
            with pytest.raises(WebSocketDisconnect) as closed:
                third.receive_text()
            assert closed.value.code == 4008
        assert c.get("/api/status").json()["refused_connections"] == 1
    # a connection that left frees its place
    with TestClient(app) as c, c.websocket_connect("/ws") as a, c.websocket_connect("/ws") as b:
        Page(a), Page(b)
    # followers of a class count against the same cap as pages
    with TestClient(app) as c, c.websocket_connect("/ws") as a:
        Page(a)
        cls = c.post("/api/class").json()
        with c.websocket_connect(f"/ws/follow/{cls['id']}"):
            with c.websocket_connect(f"/ws/follow/{cls['id']}") as third:
                err = json.loads(third.receive_text())
                assert err["code"] == "connection_limit", err


def test_status_lists_viewers_and_renders(client):
    with client.websocket_connect("/ws") as ws:
        page = Page(ws)
        page.set_pane(target_spp=3, estimator="nee", seed=7)
        page.wait_stats(spp=3)
        st = client.get("/api/status").json()
        assert st["renders"] == 1 and st["render_threads"] <= st["workers"]
        (viewer,) = st["viewers"]
        assert viewer["address"] == "testclient" and viewer["panes"][0]["spp"] == 3
        assert viewer["panes"][0]["estimator"] == "nee" and viewer["panes"][0]["seed"] == 7
        (job,) = st["jobs"]
        assert job["id"] == viewer["panes"][0]["render"] and job["viewers"] == 1
        assert job["spp"] == 3 and job["state"] == "idle" and job["label"] == "cbox/nee"
        assert 0 < job["memory_mib"] == st["memory_mib"]


# -- robustness -----------------------------------------------------------------------------

BAD_MESSAGES = [
    ("malformed json", '{"type": "set_pane", "pane": 0,', "invalid_json"),
    ("not an object", '[1, 2, 3]', "invalid_message"),
    ("a bare string", '"hello"', "invalid_message"),
    ("unknown type", {"type": "shutdown"}, "invalid_message"),
    ("no type", {"pane": 0}, "invalid_message"),
    ("unknown field", {"type": "set_pane", "pane": 0, "scene": "cbox", "evil": 1}, "invalid_message"),
    ("unknown setting", {"type": "set_pane", "pane": 0, "scene": "cbox", "settings": {"threads": 64}},
     "invalid_message"),
    ("unknown estimator", {"type": "set_pane", "pane": 0, "scene": "cbox", "settings": {"estimator": "magic"}},
     "invalid_message"),
    ("unknown sampler", {"type": "set_pane", "pane": 0, "scene": "cbox", "settings": {"sampler": "halton"}},
     "invalid_message"),
    ("string for int", {"type": "set_pane", "pane": 0, "scene": "cbox", "target_spp": "16"}, "invalid_message"),
    ("bool for int", {"type": "set_pane", "pane": 0, "scene": "cbox", "target_spp": True}, "invalid_message"),
    ("pane id out of range", {"type": "set_pane", "pane": 99, "scene": "cbox"}, "invalid_message"),
    ("max_depth 0", {"type": "set_pane", "pane": 0, "scene": "cbox", "settings": {"max_depth": 0}},
     "invalid_settings"),
    ("too many spp", {"type": "set_pane", "pane": 0, "scene": "cbox", "target_spp": 10**6}, "limit"),
    ("too large an image", {"type": "set_pane", "pane": 0, "scene": "cbox",
                            "settings": {"width": 4096, "height": 4096}}, "limit"),
    ("traversal", {"type": "set_pane", "pane": 0, "scene": "../../etc/passwd"}, "invalid_message"),
    ("absolute path", {"type": "set_pane", "pane": 0, "scene": "/etc/passwd"}, "invalid_message"),
    ("url-encoded traversal", {"type": "set_pane", "pane": 0, "scene": "%2e%2e%2f%2e%2e%2fetc%2fpasswd"},
     "invalid_message"),
    ("encoded dots only", {"type": "set_pane", "pane": 0, "scene": "%2e%2e%2f"}, "invalid_message"),
    ("windows path", {"type": "set_pane", "pane": 0, "scene": "C:\\Windows\\win.ini"}, "invalid_message"),
    ("a file name", {"type": "set_pane", "pane": 0, "scene": "cbox.xml"}, "invalid_message"),
    ("a relative path", {"type": "set_pane", "pane": 0, "scene": "scenes/cbox"}, "invalid_message"),
    ("unlisted scene", {"type": "set_pane", "pane": 0, "scene": "passwd"}, "unknown_scene"),
    ("unknown pane", {"type": "control", "action": "pause", "pane": 5}, "unknown_pane"),
    ("bad action", {"type": "control", "action": "explode"}, "invalid_message"),
    ("inspect off-image", {"type": "inspect", "pane": 0, "x": 5000, "y": 1}, "invalid_message"),
    ("huge number", '{"type": "set_pane", "pane": 0, "scene": "cbox", "target_spp": 1' + "0" * 400 + "}",
     "invalid_message"),
]


def test_bad_messages_get_an_error_and_change_nothing(page, app):
    page.set_pane(target_spp=4096, estimator="nee")
    ack = page.wait_json("pane")
    page.wait_frame(gen=ack["gen"])
    for name, msg, code in BAD_MESSAGES:
        page.send(msg)
        err = page.wait_json("error", timeout=10)
        assert err["code"] == code, (name, err)
        assert isinstance(err["message"], str) and err["message"], name
        assert "Traceback" not in err["message"]
        after = page.roundtrip()
        assert not [m for m in after if m[0] == "json" and m[1]["type"] in ("pane", "error")], (name, after)
        assert app.state.hub.active() == 1, name
    page.ws.send_bytes(os.urandom(512))
    assert page.wait_json("error")["code"] == "binary_not_accepted"
    page.send('{"type": "ping", "pad": "' + "x" * (MAX_MESSAGE_BYTES + 10) + '"}')
    assert page.wait_json("error")["code"] == "too_large"
    page.send("\x00\xff garbage")
    assert page.wait_json("error")["code"] == "invalid_json"
    # the render carried on unchanged all along
    _, h, _ = page.wait_frame()
    assert h["gen"] == ack["gen"]
    assert app.state.hub.active() == 1
    st = page.wait_stats()
    assert st["gen"] == ack["gen"] and st["state"] == "rendering"


def test_http_serves_only_the_page_and_its_assets(client):
    r = client.get("/")
    assert r.status_code == 200 and "PathLab" in r.text
    assert "default-src 'self'" in r.headers["content-security-policy"]
    assert client.get("/static/app.js").status_code == 200
    for path in ("/static/../../etc/passwd", "/static/..%2f..%2fetc%2fpasswd", "/static/%2e%2e/%2e%2e/etc/passwd",
                 "/static/../server/app.py", "/static/%2e%2e/server/app.py", "/static//etc/passwd",
                 "/scenes/cbox.xml", "/static/../scenes/cbox.xml"):
        r = client.get(path)
        assert r.status_code == 404, path
        assert "root:" not in r.text and "def create_app" not in r.text
    assert client.get("/api/scenes").json()["default_scene"] == "cbox"


def test_cross_origin_pages_cannot_connect(client):
    from starlette.websockets import WebSocketDisconnect
    with pytest.raises(WebSocketDisconnect):
        with client.websocket_connect("/ws", headers={"origin": "http://evil.example"}) as ws:
            ws.receive_text()
    with client.websocket_connect("/ws", headers={"origin": "http://testserver"}) as ws:
        assert json.loads(ws.receive_text())["type"] == "welcome"


class ExplodingRender(Render):
    def step(self, spp=1):
        if self.spp >= 2:
            raise RuntimeError("the integrator exploded\ninternal detail")
        return super().step(spp)


def test_a_render_crash_is_reported_and_the_server_stays_up(client, app):
    app.state.hub.render_factory = ExplodingRender
    with client.websocket_connect("/ws") as ws:
        page = Page(ws)
        page.set_pane(target_spp=64)
        ack = page.wait_json("pane")
        err = page.wait_json("error")
        assert err["code"] == "render_failed" and err["pane"] == 0 and err["gen"] == ack["gen"]
        assert "exploded" in err["message"] and "internal detail" not in err["message"]
        wait_until(lambda: app.state.hub.active() == 0 and not render_threads(), 10)
        # the page can go on: a fresh render on the same connection works
        app.state.hub.render_factory = Render
        page.send({"type": "control", "action": "reset"})
        g = page.wait_json("pane")["gen"]
        # frames arrive: the newest snapshot is sent, so under load an exact spp may be skipped
        page.wait(lambda m: m[0] == "json" and m[1]["type"] == "stats" and m[1].get("gen") == g
                  and m[1].get("spp", 0) >= 4, 30, f"stats gen {g} spp >= 4")
    assert client.get("/api/status").json()["renders"] == 0
    with client.websocket_connect("/ws") as ws:
        page = Page(ws)
        page.set_pane(target_spp=1)
        page.wait_stats(spp=1)


def test_a_broken_scene_is_reported(tmp_path):
    (tmp_path / "broken.xml").write_text("<scene version='3.0.0'><shape type='nonsense'/></scene")
    app = create_app(scene_dirs=[tmp_path], render_threads=1)
    with TestClient(app) as c, c.websocket_connect("/ws") as ws:
        page = Page(ws)
        assert [s["name"] for s in page.welcome["scenes"]] == ["broken"]
        page.send({"type": "set_pane", "pane": 0, "scene": "broken"})
        err = page.wait_json("error")
        assert err["code"] == "scene_error" and "\n" not in err["message"]
        assert app.state.hub.active() == 0
        page.send({"type": "set_pane", "pane": 0, "scene": "cbox"})    # not in this server's folders
        assert page.wait_json("error")["code"] == "unknown_scene"


def test_path_inspector(page):
    page.set_pane(target_spp=1)
    page.wait_json("pane")
    page.send({"type": "inspect", "pane": 0, "x": 32, "y": 40, "n_paths": 3})
    res = page.wait_json("inspect", timeout=30)
    assert res["pane"] == 0 and (res["x"], res["y"]) == (32, 40)
    assert len(res["paths"]) == 3
    path = res["paths"][0]
    assert path["pixel"] == [32, 40] and len(path["radiance"]) == 3
    assert path["vertices"] and "screen" in path["vertices"][0]


def test_a_slow_page_gets_the_newest_frame_not_a_queue(page, monkeypatch):
    """Frames wait in a one-frame slot per pane: a page that takes as long per frame as the
    whole render took on this machine (a first, calibration render; at least 0.25 s) skips
    the frames it had no time for, ends on the final one, and still gets every point of the
    error history."""
    import asyncio
    from starlette.websockets import WebSocket

    page.set_pane(target_spp=48)
    t0 = time.monotonic()
    page.wait_stats(spp=48, timeout=60)
    delay = max(0.25, time.monotonic() - t0)
    send_bytes = WebSocket.send_bytes

    async def slow(self, data):
        await asyncio.sleep(delay)
        await send_bytes(self, data)

    monkeypatch.setattr(WebSocket, "send_bytes", slow)
    page.send({"type": "control", "action": "reset"})
    g = page.wait_json("pane")["gen"]
    page.wait_stats(gen=g, spp=48, timeout=60 + 10 * delay)
    frames = [m[1] for m in page.messages if m[0] == "frame" and m[1]["buffer"] == "mean"
              and m[1]["gen"] == g]
    assert frames[-1]["spp"] == 48
    assert len(frames) < frames[-1]["seq"]          # some snapshots were never sent
    history = [p[0] for m in page.messages if m[0] == "json" and m[1]["type"] == "stats"
               and m[1]["gen"] == g for p in m[1]["history"]]
    assert len(history) == frames[-1]["seq"] and history[-1] == 48


def test_resolution_and_reference_downsampling():
    from server.scenes import downsample
    from server.session import resolve_resolution
    assert resolve_resolution(256, 256, None, None, 1024) == (256, 256)
    assert resolve_resolution(2048, 1024, None, None, 1024) == (1024, 512)
    assert resolve_resolution(384, 256, 96, None, 1024) == (96, 64)
    with pytest.raises(Exception):
        resolve_resolution(256, 256, 2048, 2048, 1024)
    ref = np.random.default_rng(1).random((8, 12, 3), dtype=np.float32)
    small = downsample(ref, 6, 4)
    np.testing.assert_allclose(small[1, 2], ref[2:4, 4:6].mean(axis=(0, 1)), rtol=1e-6)
    assert downsample(ref, 5, 4) is None and downsample(ref, 12, 8) is ref


def test_a_pane_asks_for_a_fraction_of_the_scene_s_size(page):
    """The page's reduced resolutions: the server divides the scene's size, so that a page's
    first set_pane of a scene it has not shown is already the render it keeps (a follower's
    pane joins the instructor's at once)."""
    page.send({"type": "set_pane", "pane": 0, "scene": "cbox", "scale": 4, "target_spp": 1})
    ack = page.wait_json("pane")
    assert (ack["width"], ack["height"]) == (ack["scene_width"] // 4, ack["scene_height"] // 4)
    page.send({"type": "set_pane", "pane": 0, "scene": "cbox", "scale": 4, "target_spp": 1,
               "settings": {"width": 32}})                       # a size given wins
    assert page.wait_json("pane")["width"] == 32
    page.send({"type": "set_pane", "pane": 0, "scene": "cbox", "scale": 3})
    assert page.wait_json("error")["code"] == "invalid_message"


def test_reset_of_all_panes_keeps_them_sharing_and_within_the_cap():
    app = create_app(max_renders=2, max_resolution=256, render_threads=1)
    with TestClient(app) as c, c.websocket_connect("/ws") as ws:
        page = Page(ws)
        for pane, (est, spp) in enumerate([("bsdf", 1), ("bsdf", 4), ("nee", 1), ("nee", 4)]):
            page.set_pane(pane=pane, target_spp=spp, estimator=est)
        for pane in range(4):
            page.seen_or_wait(lambda m, p=pane: m[0] == "json" and m[1]["type"] == "stats" and m[1]["pane"] == p
                              and m[1]["state"] == "done", 30, f"pane {pane} done")
        assert app.state.hub.active() == 2
        n = len(page.messages)
        page.send({"type": "control", "action": "reset"})
        acks = [page.wait_json("pane") for _ in range(4)]
        assert not [m for m in page.messages[n:] if m[0] == "json" and m[1]["type"] == "error"]
        assert len({a["gen"] for a in acks}) == 4
        for a in acks:          # each starts again from its first pass
            st = page.seen_or_wait(lambda m, g=a["gen"]: m[0] == "json" and m[1]["type"] == "stats"
                                   and m[1]["gen"] == g and m[1]["history"], 30)[1]
            assert st["history_reset"] and st["history"][0][0] == 1
        assert app.state.hub.active() == 2
    wait_until(lambda: app.state.hub.active() == 0 and not render_threads(), 10)


def test_pathlab_serve_takes_the_servers_options_and_warns_beyond_the_loopback(monkeypatch, capsys):
    """`pathlab serve` and `python -m server` take the same options with the same defaults
    (ServerConfig's, through server.LIMITS); binding anything but the loopback prints a warning
    with the limits."""
    import argparse
    import inspect

    import uvicorn
    from click.testing import CliRunner

    from pathlab.cli import cli
    from server import LIMITS, run
    from server.app import ServerConfig

    started = []
    monkeypatch.setattr(uvicorn, "run", lambda app, **kw: started.append((app, kw)))
    d = ServerConfig()
    names = ("max_renders", "max_memory_mib", "max_resolution", "max_spp", "max_messages_per_second",
             "max_connections_per_client", "max_scene_memory_mib", "max_upload_mib")
    assert tuple(limit.name for limit in LIMITS) == names
    params = inspect.signature(create_app).parameters
    assert all(params[n].default == getattr(d, n) for n in names)
    serve_params = {p.name: p for p in cli.commands["serve"].params}
    assert all(serve_params[n].default == getattr(d, n) for n in names)
    ap = argparse.ArgumentParser()
    run.add_limit_options(ap)
    assert run.limit_options(ap.parse_args([])) == {n: getattr(d, n) for n in names}
    with pytest.raises(SystemExit):
        ap.parse_args(["--max-renders", "0"])

    run.main(["--port", "1"])
    assert "warning" not in capsys.readouterr().err
    args = ["--host", "0.0.0.0", "--port", "1", "--max-renders", "9", "--max-memory", "77",
            "--max-resolution", "128", "--max-spp", "99", "--max-messages-per-second", "3",
            "--max-connections-per-client", "5", "--max-scene-memory", "300", "--max-upload", "4",
            "--scene-uploads", "all", "--scene-dir", str(run.Path(__file__).parents[1] / "scenes")]
    run.main(args)
    err = capsys.readouterr().err
    assert "warning: 0.0.0.0 is reachable from other machines" in err and "9 renders" in err
    result = CliRunner().invoke(cli, ["serve", *args])
    assert result.exit_code == 0, result.output
    assert "warning: 0.0.0.0 is reachable from other machines" in result.stderr
    configs = [app.state.ctx.config for app, _ in started]
    assert configs[1] == configs[2]
    c = configs[2]
    assert (c.max_renders, c.max_memory_mib, c.max_resolution, c.max_spp, c.max_messages_per_second,
            c.max_connections_per_client, c.max_scene_memory_mib, c.max_upload_mib, c.scene_uploads) == (
        9, 77, 128, 99, 3.0, 5, 300, 4, "all")
    assert configs[0].scene_uploads == "loopback"
    assert all(kw["host"] == "0.0.0.0" for _, kw in started[1:])
    assert run.is_loopback("127.0.0.1") and run.is_loopback("::1") and run.is_loopback("localhost")
    assert not run.is_loopback("0.0.0.0") and not run.is_loopback("192.168.1.10")


# -- views: every view of a pane comes from the running render ------------------------------

VIEWS = [{"component": "direct"}, {"component": "bounce2"}, {"component": "strategy_light"},
         {"component": "weight_bsdf"}, {"component": "emitted"},
         {"component": "total", "heatmap": "relstderr"}, {"component": "total"}]


def test_switching_the_view_keeps_the_render_and_its_spp(client, app, page):
    page.set_pane(target_spp=4096, estimator="mis")
    gen = page.wait_json("pane")["gen"]
    spp = page.wait_stats(timeout=30, gen=gen, state="rendering")["spp"]
    page.wait(lambda m: m[0] == "json" and m[1]["type"] == "stats" and m[1]["spp"] > spp, 30, "spp rising")
    for view in VIEWS:
        last = max(m[1]["spp"] for m in page.messages if m[0] == "json" and m[1]["type"] == "stats")
        page.set_pane(target_spp=4096, estimator="mis", view=view)
        ack = page.wait_json("pane", view={"heatmap": "none", **view})
        assert ack["gen"] == gen and ack["note"] is None
        name = {"total": "mean", "weight_bsdf": "strategy_bsdf"}.get(view["component"], view["component"])
        _, h, px = page.wait_frame(buffer=name, gen=gen)
        assert h["spp"] >= last and px.shape == (64, 64, 3), (view, h["spp"], last)
        if "heatmap" in view:
            assert page.wait_frame(buffer="stderr", gen=gen)[1]["spp"] >= last
    # a second page with the same settings shares the render, whatever it shows
    with client.websocket_connect("/ws") as ws2:
        other = Page(ws2)
        other.set_pane(target_spp=4096, estimator="mis", view={"component": "indirect"})
        other.wait_frame(buffer="indirect")
        assert app.state.hub.active() == 1
        assert other.wait_json("stats")["viewers"] == 2


def test_a_view_that_does_not_apply_says_so(page):
    page.set_pane(target_spp=2, estimator="nee", view={"component": "weight_light"})
    ack = page.wait_json("pane")
    assert "MIS weights" in ack["note"] and "nee" in ack["note"]
    page.set_pane(target_spp=2, estimator="nee", view={"component": "strategy_light"})
    assert page.wait_json("pane", gen=ack["gen"])["note"] is None
    page.set_pane(target_spp=2, estimator="mis", view={"component": "weight_light"})
    assert page.wait_json("pane")["note"] is None
    page.set_pane(target_spp=2, estimator="bsdf", view={"component": "strategy_light"})
    assert "samples no lights" in page.wait_json("pane")["note"]
    # a heatmap against the reference, at settings that have none (a different depth)
    page.set_pane(target_spp=2, estimator="mis", max_depth=2, view={"heatmap": "flip"})
    assert "reference" in page.wait_json("pane")["note"]


def test_flip_heatmap_layer_is_the_flip_map_of_the_mean(page):
    from renderer.metrics import flip_map
    page.set_pane(target_spp=4, view={"heatmap": "flip"})
    gen = page.wait_json("pane")["gen"]
    page.wait_stats(gen=gen, state="done")
    frames = {m[1]["buffer"]: m for m in page.messages if m[0] == "frame" and m[1]["gen"] == gen}
    _, h, flip_px = frames["flip"]
    assert h["spp"] == 4 and flip_px.shape == (64, 64, 3)
    assert np.array_equal(flip_px[..., 0], flip_px[..., 2]) and 0 <= flip_px.min() and flip_px.max() <= 1
    mean, ref = frames["mean"][2], frames["reference"][2]
    assert frames["mean"][1]["spp"] == 4
    assert abs(flip_px[..., 0].mean() - flip_map(mean, ref).mean()) < 0.01
    assert flip_px.mean() > 0


def test_a_large_render_shows_its_first_pass_at_once_from_a_render_without_the_buffers(monkeypatch):
    """The first frame of a large render whose pane shows the image comes from pass 0 traced
    without the viewer's buffers: the same samples, so the frame is the render's own 1-spp
    image bit for bit; a pane that shows a buffer waits for the render with them."""
    from server import job as job_module
    monkeypatch.setattr(job_module, "PREVIEW_PIXELS", 64 * 64)
    made = []

    def factory(scene, settings):
        made.append(Render(scene, settings, parallel="threads"))
        return made[-1]
    app = create_app(max_resolution=256, render_factory=factory)
    with TestClient(app) as client, client.websocket_connect("/ws") as ws:
        page = Page(ws)
        page.set_pane(target_spp=1)
        _, _, first = page.wait_frame(pane=0, spp=1)
        page.wait_done()
        page.set_pane(pane=1, target_spp=1, estimator="nee", view={"component": "direct"})
        page.wait_done(pane=1)
    assert [r.settings.buffers for r in made] == [(), P.ALL_BUFFERS, P.ALL_BUFFERS]
    assert [r.spp for r in made] == [1, 1, 1]
    assert np.array_equal(made[0].mean(), made[1].mean())
    shown = np.frombuffer(P.encode_layer(made[1].mean()), np.float16).reshape(64, 64, 3)
    assert np.array_equal(first, shown.astype(np.float32))
    assert made[2].settings.estimator == "nee"


def test_a_scene_is_parsed_once_for_every_pane_and_page(monkeypatch):
    """The catalog loads a scene once, and starts the render workers that hold it: a second
    render of it, another page's or another pane's, other settings, parses nothing again."""
    from renderer import workers
    from server import scenes as scenes_module
    loads, started = [], []
    real, start = scenes_module.load_scene, scenes_module.start_workers
    monkeypatch.setattr(scenes_module, "load_scene", lambda *a: (loads.append(a[0]), real(*a))[1])
    monkeypatch.setattr(scenes_module, "start_workers", lambda scene: (started.append(scene), start(scene))[1])
    app = create_app(max_resolution=256)
    with TestClient(app) as client:
        with client.websocket_connect("/ws") as a, client.websocket_connect("/ws") as b:
            first, second = Page(a), Page(b)
            first.set_pane(scene="veach_mis", target_spp=2)
            first.wait_done()
            first.set_pane(pane=1, scene="veach_mis", target_spp=2, estimator="nee")
            second.set_pane(scene="veach_mis", target_spp=3, light_selection="uniform")
            first.wait_done(pane=1)
            second.wait_done()
        scene = app.state.ctx.catalog.get("veach_mis").scene()
    assert [os.path.basename(p) for p in loads] == ["veach_mis.xml"] and app.state.ctx.catalog.cache.loads == 1
    assert started == [scene] and (not workers.FORK or workers.running_pids())
