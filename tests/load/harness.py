"""Load and fault scenarios against a real viewer server on the loopback interface.

`Server` starts `python -m server` in a subprocess on a free 127.0.0.1 port and reads its
memory, threads and listening sockets from /proc. `Viewer` is a WebSocket page (the
`websockets` client): it reads the welcome, then every message in a background task, and
measures ping -> pong and set_pane -> pane round trips. Each scenario returns a dict of
figures; tests/test_reliability_server.py asserts on them and tests/load/run.py prints them.

Every loop here is bounded in count and in time, and every address is 127.0.0.1.
"""
from __future__ import annotations

import asyncio
import threading
import json
import os
import random
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request
from pathlib import Path

from websockets.asyncio.client import connect
from websockets.exceptions import ConnectionClosed

ROOT = Path(__file__).resolve().parents[2]
HOST = "127.0.0.1"
SMALL = {"width": 32, "height": 32}


def free_port() -> int:
    with socket.socket() as s:
        s.bind((HOST, 0))
        return s.getsockname()[1]


class Server:
    """`python -m server` in a subprocess, bound to 127.0.0.1 (or `host`) on a free port."""

    def __init__(self, *args: str, host: str | None = HOST, env: dict | None = None):
        self.port = free_port()
        self.log_file = tempfile.NamedTemporaryFile("w+", prefix="pathlab-server-", suffix=".log",
                                                    delete=False)
        cmd = [sys.executable, "-m", "server", "--port", str(self.port), *args]
        if host is not None:
            cmd += ["--host", host]
        self.proc = subprocess.Popen(cmd, cwd=ROOT, stdin=subprocess.DEVNULL, stdout=self.log_file,
                                     stderr=subprocess.STDOUT, env={**os.environ, **(env or {})})
        self.pid = self.proc.pid

    @property
    def http(self) -> str:
        return f"http://{HOST}:{self.port}"

    @property
    def ws_url(self) -> str:
        return f"ws://{HOST}:{self.port}/ws"

    def wait_ready(self, timeout: float = 60.0):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise RuntimeError(f"server exited with {self.proc.returncode}:\n{self.log()[-3000:]}")
            try:
                self.status()
                return self
            except (OSError, ValueError):
                time.sleep(0.1)
        raise RuntimeError(f"server not ready after {timeout} s:\n{self.log()[-3000:]}")

    def get(self, path: str, timeout: float = 10.0) -> tuple[int, bytes]:
        try:
            with urllib.request.urlopen(self.http + path, timeout=timeout) as r:
                return r.status, r.read()
        except urllib.error.HTTPError as e:
            return e.code, e.read()

    def status(self) -> dict:
        code, body = self.get("/api/status", timeout=5.0)
        if code != 200:
            raise ValueError(code)
        return json.loads(body)

    def rss_mib(self) -> float:
        for line in Path(f"/proc/{self.pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
        return float("nan")

    def os_threads(self) -> int:
        return len(os.listdir(f"/proc/{self.pid}/task"))

    def cpu_seconds(self) -> float:
        fields = Path(f"/proc/{self.pid}/stat").read_text().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")

    def listening(self) -> list[str]:
        """The local addresses (hex from /proc/net/tcp[6], decoded) listening on our port."""
        found = []
        for name in ("tcp", "tcp6"):
            try:
                rows = Path(f"/proc/net/{name}").read_text().splitlines()[1:]
            except OSError:
                continue
            for row in rows:
                cols = row.split()
                addr, port = cols[1].split(":")
                if cols[3] == "0A" and int(port, 16) == self.port:
                    found.append(_decode_addr(addr))
        return found

    def log(self) -> str:
        self.log_file.flush()
        return Path(self.log_file.name).read_text(errors="replace")

    def stop(self, timeout: float = 20.0) -> int:
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(10)
        self.log_file.close()
        return self.proc.returncode

    def __enter__(self):
        return self.wait_ready()

    def __exit__(self, *exc):
        self.stop()
        try:
            os.unlink(self.log_file.name)
        except OSError:
            pass


def _decode_addr(hexaddr: str) -> str:
    raw = bytes.fromhex(hexaddr)
    if len(raw) == 4:
        return socket.inet_ntop(socket.AF_INET, raw[::-1])
    words = b"".join(raw[i:i + 4][::-1] for i in range(0, 16, 4))
    return socket.inet_ntop(socket.AF_INET6, words)


def wait_idle(server: Server, timeout: float = 20.0) -> float:
    """Seconds until the server reports no render and no render thread, or inf after
    `timeout`: a bound that only turns a hang into a failure (a render that was left stops
    within one wave of paths, well under a second here even at 256x256)."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        st = server.status()
        if st["renders"] == 0 and st.get("render_threads", 0) == 0:
            return time.monotonic() - t0
        time.sleep(0.05)
    return float("inf")


def percentile(values, q):
    v = sorted(values)
    if not v:
        return float("nan")
    k = min(len(v) - 1, max(0, int(round(q / 100 * (len(v) - 1)))))
    return v[k]


def summary_ms(values) -> dict:
    ms = [1000 * x for x in values]
    return {"n": len(ms), "median_ms": statistics.median(ms) if ms else float("nan"),
            "p95_ms": percentile(ms, 95), "max_ms": max(ms) if ms else float("nan")}


class Viewer:
    """One page: a WebSocket, a reader task, and round-trip timers."""

    def __init__(self, url: str):
        self.url = url
        self.ws = None
        self.welcome = None
        self.frames = 0
        self.frame_bytes = 0
        self.counts: dict[str, int] = {}
        self.done_panes: set[int] = set()       # panes whose render reached its target
        self.sent_at = None                     # perf_counter of the last set_pane
        self.first_frame_at = None              # ... of the first frame
        self.done_at = None                     # ... of the first 'done' stats
        self.places: list[int] = []             # 'queue' messages: renders ahead of this one
        self.in_line: set[int] = set()          # panes told they wait in line for room
        self.errors: list[tuple[str, str]] = []
        self.closed_code = None
        self._pongs: list[asyncio.Future] = []
        self._acks: list[asyncio.Future] = []
        self._reader = None

    async def open(self, timeout: float = 15.0):
        self.ws = await asyncio.wait_for(connect(self.url, max_size=1 << 24, open_timeout=timeout,
                                                 close_timeout=2, ping_interval=None), timeout)
        self.welcome = json.loads(await asyncio.wait_for(self.ws.recv(), timeout))
        assert self.welcome["type"] == "welcome", self.welcome
        self._reader = asyncio.create_task(self._read())
        return self

    async def _read(self):
        try:
            async for m in self.ws:
                if isinstance(m, bytes):
                    if self.first_frame_at is None:
                        self.first_frame_at = time.perf_counter()
                    self.frames += 1
                    self.frame_bytes += len(m)
                    continue
                d = json.loads(m)
                t = d.get("type")
                self.counts[t] = self.counts.get(t, 0) + 1
                if t == "stats" and d.get("state") == "done":
                    self.done_panes.add(d.get("pane"))
                    if self.done_at is None:
                        self.done_at = time.perf_counter()
                if t == "queue":
                    self.places.append(d["ahead"])
                    if d.get("room"):
                        self.in_line.add(d.get("pane"))
                if t == "pong" and self._pongs:
                    _resolve(self._pongs.pop(0), "pong")
                elif t == "pane" and self._acks:
                    _resolve(self._acks.pop(0), "pane")
                elif t == "error":
                    self.errors.append((d.get("code"), d.get("message")))
                    # errors of a set_pane name it; a message that did not parse names nothing
                    # (a render's own errors, render_failed and render_freed, name its pane)
                    unparsed = "request" not in d and "pane" not in d
                    if (d.get("request") == "set_pane" or unparsed) and self._acks:
                        _resolve(self._acks.pop(0), d.get("code"))
        except ConnectionClosed as e:
            self.closed_code = e.rcvd.code if e.rcvd else None
        finally:
            for f in self._pongs + self._acks:
                _resolve(f, "closed")

    async def send(self, message):
        await self.ws.send(message if isinstance(message, (str, bytes)) else json.dumps(message))

    async def ping(self, timeout: float = 10.0) -> float | None:
        """ping -> pong seconds, or None on a timeout or a closed socket."""
        f = asyncio.get_running_loop().create_future()
        self._pongs.append(f)
        t0 = time.perf_counter()
        await self.send({"type": "ping"})
        try:
            r = await asyncio.wait_for(asyncio.shield(f), timeout)
        except asyncio.TimeoutError:
            return None
        return time.perf_counter() - t0 if r == "pong" else None

    async def set_pane(self, pane=0, scene="cbox", target_spp=1 << 16, wait=True, timeout=15.0,
                       **settings):
        """Send set_pane; with wait, the seconds until its 'pane' ack (or (None, error code))."""
        msg = {"type": "set_pane", "pane": pane, "scene": scene, "target_spp": target_spp,
               "settings": {**SMALL, **settings}}
        f = asyncio.get_running_loop().create_future()
        self._acks.append(f)
        t0 = self.sent_at = time.perf_counter()
        await self.send(msg)
        if not wait:
            return None, None
        try:
            r = await asyncio.wait_for(asyncio.shield(f), timeout)
        except asyncio.TimeoutError:
            return None, "timeout"
        return (time.perf_counter() - t0, None) if r == "pane" else (None, r)

    async def close(self):
        if self.ws is not None:
            await self.ws.close()
        if self._reader is not None:
            try:
                await asyncio.wait_for(self._reader, 5)
            except (asyncio.TimeoutError, Exception):
                self._reader.cancel()


def _resolve(f, value):
    if not f.done():
        f.set_result(value)


async def _poll_status(server: Server, stop: asyncio.Event, out: dict, every: float = 0.25):
    while not stop.is_set():
        try:
            st = await asyncio.to_thread(server.status)
            out["max_renders"] = max(out.get("max_renders", 0), st["renders"])
            # the renders some pane watches (the others are kept for a page to come back to)
            watched = sum(1 for j in st.get("jobs", []) if j["viewers"])
            out["max_watched"] = max(out.get("max_watched", 0), watched)
            out["max_render_threads"] = max(out.get("max_render_threads", 0), st.get("render_threads", 0))
            out["max_rss_mib"] = max(out.get("max_rss_mib", 0), server.rss_mib())
            out["max_render_mib"] = max(out.get("max_render_mib", 0), st.get("memory_mib", 0))
            out["most_running"] = max(out.get("most_running", 0), st.get("most_running", 0))
        except (OSError, ValueError) as e:
            out.setdefault("status_failures", []).append(repr(e))
        try:
            await asyncio.wait_for(stop.wait(), every)
        except asyncio.TimeoutError:
            pass


def run_async(coro):
    """asyncio.run() in a thread of its own: works even where the calling thread already
    runs an event loop (as it does after Playwright's synchronous API in the same process)."""
    out = {}

    def target():
        try:
            out["value"] = asyncio.run(coro)
        except BaseException as e:          # re-raised in the caller
            out["error"] = e
    t = threading.Thread(target=target, name="load-client")
    t.start()
    t.join()
    if "error" in out:
        raise out["error"]
    return out.get("value")


def warm_up(server: Server, timeout: float = 120.0) -> dict:
    """One short render of every setting the scenarios use, each to its end (however long
    that takes on this machine; `timeout` only turns a hang into a failure), then leave:
    loads the scene (cached for the server's life) and warms the allocator; returns the
    baseline."""
    async def go():
        v = await Viewer(server.ws_url).open()
        for i in range(4):
            await v.set_pane(pane=i, target_spp=8, **_variant(i))
        deadline = time.monotonic() + timeout
        while len(v.done_panes) < 4:
            if time.monotonic() > deadline:
                raise RuntimeError(f"warm-up renders not done after {timeout} s: {v.done_panes}")
            await asyncio.sleep(0.05)
        await v.close()
    run_async(go())
    wait_idle(server)
    time.sleep(0.5)
    return {"rss_mib": server.rss_mib(), "os_threads": server.os_threads()}


ESTIMATORS = ("mis", "nee", "bsdf", "mis")


def _variant(i: int) -> dict:
    """Four distinct render settings: 16 viewers share 4 renders."""
    return {"estimator": ESTIMATORS[i % 4], "seed": i % 4}


REFUSALS = {"render_limit", "connection_limit", "rate_limit", "limit"}


async def class_scenario(server: Server, n: int = 30, target_spp: int = 16, ping_every: float = 0.2,
                         hang_guard: float = 600.0) -> dict:
    """A class: n pages connect at once, each asks for a render of its own (estimator and
    seed: n distinct settings) to target_spp, and pings about every `ping_every` s until every
    page has reached its target. Figures: time from set_pane to the first frame and to the
    target, per page; ping round trips meanwhile; refusals and errors; the waiting places
    pages were told; the server's memory. `hang_guard` only turns a hang into a failure."""
    stop = asyncio.Event()
    polled: dict = {}
    rss0 = server.rss_mib()
    poller = asyncio.create_task(_poll_status(server, stop, polled, every=0.1))
    pages = await asyncio.gather(*[Viewer(server.ws_url).open() for _ in range(n)])
    seed0 = random.Random(n).randrange(1 << 20)         # settings no earlier scenario rendered
    t0 = time.perf_counter()
    await asyncio.gather(*[v.set_pane(target_spp=target_spp, wait=False, estimator=("mis", "nee", "bsdf")[i % 3],
                                      seed=seed0 + i) for i, v in enumerate(pages)])
    pings, failures = [], []
    guard = time.monotonic() + hang_guard

    def finished(v):
        return v.done_at is not None or v.closed_code is not None or v.errors

    async def page_loop(i, v):
        rng = random.Random(i)
        while not all(finished(p) for p in pages) and time.monotonic() < guard:
            lat = await v.ping()
            if lat is None:
                failures.append("ping timeout")
            else:
                pings.append(lat)
            await asyncio.sleep(ping_every * rng.uniform(0.5, 1.5))

    await asyncio.gather(*[page_loop(i, v) for i, v in enumerate(pages)])
    elapsed = time.perf_counter() - t0
    st = await asyncio.to_thread(server.status)
    errors = [e for v in pages for e in v.errors]
    result = {
        "viewers": n, "width": SMALL["width"], "height": SMALL["height"], "target_spp": target_spp,
        "seconds": elapsed,
        "distinct_settings": len({j["id"] for j in st["jobs"]}),
        "got_a_frame": sum(v.frames > 0 for v in pages),
        "reached_target": sum(v.done_at is not None for v in pages),
        "first_frame": summary_ms([v.first_frame_at - v.sent_at for v in pages if v.first_frame_at]),
        "to_target": summary_ms([v.done_at - v.sent_at for v in pages if v.done_at]),
        "ping": summary_ms(pings), "failures": failures, "errors": errors,
        "refused": sum(1 for code, _ in errors if code in REFUSALS),
        "most_ahead": max((max(v.places) for v in pages if v.places), default=0),
        "told_a_place": sum(bool(v.places) for v in pages),
        "workers": st["workers"], "rss_before_mib": rss0}
    await asyncio.gather(*[v.close() for v in pages])
    stop.set()
    await poller
    result["drain_seconds"] = await asyncio.to_thread(wait_idle, server)
    result["rss_after_mib"] = server.rss_mib()
    return {**result, **polled}


async def viewers_scenario(server: Server, n: int = 16, seconds: float = 10.0,
                           ping_every: float = 0.2, change_every: float = 1.0) -> dict:
    """n pages watch 4 shared renders for about `seconds`: each makes seconds / ping_every
    rounds (a count, not a deadline: every page makes all of them however fast the machine
    is), pinging once a round, about every `ping_every` s, and changing its target spp (an
    in-place change, acked by 'pane') every `change_every` s."""
    stop = asyncio.Event()
    polled: dict = {}
    poller = asyncio.create_task(_poll_status(server, stop, polled))
    pages = await asyncio.gather(*[Viewer(server.ws_url).open() for _ in range(n)])
    pings, acks, failures = [], [], []
    for i, v in enumerate(pages):
        dt, err = await v.set_pane(**_variant(i))
        if err:
            failures.append(err)
    cpu0, t_start = server.cpu_seconds(), time.monotonic()
    rounds = max(1, round(seconds / ping_every))

    async def page_loop(i, v):
        rng = random.Random(i)
        next_change = time.monotonic() + rng.uniform(0, change_every)
        for _ in range(rounds):
            lat = await v.ping()
            if lat is None:
                failures.append("ping timeout")
            else:
                pings.append(lat)
            if time.monotonic() >= next_change:
                next_change += change_every
                dt, err = await v.set_pane(target_spp=(1 << 16) - rng.randrange(1, 1000), **_variant(i))
                if err:
                    failures.append(err)
                else:
                    acks.append(dt)
            await asyncio.sleep(ping_every * rng.uniform(0.5, 1.5))

    await asyncio.gather(*[page_loop(i, v) for i, v in enumerate(pages)])
    elapsed = time.monotonic() - t_start
    busy = (server.cpu_seconds() - cpu0) / elapsed
    frames = sum(v.frames for v in pages)
    least_frames = min(v.frames for v in pages)
    errors = [e for v in pages for e in v.errors]
    await asyncio.gather(*[v.close() for v in pages])
    stop.set()
    await poller
    drain = await asyncio.to_thread(wait_idle, server)
    return {"viewers": n, "seconds": elapsed, "rounds": rounds, "ping": summary_ms(pings),
            "set_pane_ack": summary_ms(acks), "frames": frames, "least_frames": least_frames,
            "frames_per_viewer_per_s": frames / n / elapsed,
            "errors": errors, "failures": failures, "server_cpu_cores": busy,
            "drain_seconds": drain, **polled}


async def churn_scenario(server: Server, cycles: int = 100, concurrency: int = 4) -> dict:
    """Rapid connect / disconnect: pages that leave at once, after the welcome, in the middle
    of starting a render, or with an aborted TCP connection."""
    ok, failures = 0, []
    sem = asyncio.Semaphore(concurrency)
    t0 = time.monotonic()

    async def cycle(i):
        nonlocal ok
        async with sem:
            try:
                kind = i % 4
                ws = await asyncio.wait_for(connect(server.ws_url, open_timeout=10, close_timeout=1,
                                                    ping_interval=None), 15)
                if kind >= 1:
                    await asyncio.wait_for(ws.recv(), 10)
                if kind >= 2:
                    await ws.send(json.dumps({"type": "set_pane", "pane": i % 6, "scene": "cbox",
                                              "target_spp": 1 << 16, "settings": {**SMALL, **_variant(i)}}))
                if kind == 3:
                    ws.transport.abort()        # no close handshake
                else:
                    await ws.close()
                ok += 1
            except Exception as e:  # noqa: BLE001 - counted and reported
                failures.append(f"{type(e).__name__}: {e}"[:200])

    await asyncio.gather(*[cycle(i) for i in range(cycles)])
    elapsed = time.monotonic() - t0
    drain = await asyncio.to_thread(wait_idle, server)
    # and the server still serves a page afterwards
    v = await Viewer(server.ws_url).open()
    lat = await v.ping()
    await v.close()
    return {"cycles": cycles, "completed": ok, "failures": failures, "seconds": elapsed,
            "drain_seconds": drain, "ping_after_ms": None if lat is None else 1000 * lat}


async def burst_scenario(server: Server, rate: float = 100.0, seconds: float = 3.0, pages: int = 1) -> dict:
    """Each page sends rate × seconds set_pane messages (a count: all of them are sent however
    fast the machine is), paced at `rate` per second (new seeds, estimators, spp targets and
    panes), and pings; the renders stay within the cap and the pings answered."""
    stop = asyncio.Event()
    polled: dict = {}
    poller = asyncio.create_task(_poll_status(server, stop, polled, every=0.1))
    vs = await asyncio.gather(*[Viewer(server.ws_url).open() for _ in range(pages)])
    pings, sent = [], 0
    count = max(1, round(rate * seconds))
    t0 = time.monotonic()

    async def flood(k, v):
        nonlocal sent
        rng = random.Random(k)
        for i in range(count):
            target = t0 + i / rate
            if target > time.monotonic():
                await asyncio.sleep(target - time.monotonic())
            await v.set_pane(pane=rng.randrange(6), wait=False, target_spp=rng.randrange(1, 1 << 16),
                             estimator=rng.choice(["bsdf", "nee", "mis"]), seed=rng.randrange(8),
                             heuristic=rng.choice(["balance", "power"]))
            sent += 1
            if i % 10 == 0:
                v._pongs.append(asyncio.get_running_loop().create_future())
                f, tp = v._pongs[-1], time.perf_counter()
                await v.send({"type": "ping"})
                f.add_done_callback(lambda fut, tp=tp: pings.append(time.perf_counter() - tp)
                                    if fut.result() == "pong" else None)

    await asyncio.gather(*[flood(k, v) for k, v in enumerate(vs)])
    send_seconds = time.monotonic() - t0
    # every message is answered: a final ping per page comes back after all of them
    final = await asyncio.gather(*[v.ping(timeout=60) for v in vs])
    acks = sum(v.counts.get("pane", 0) for v in vs)
    codes: dict[str, int] = {}
    for v in vs:
        for code, _ in v.errors:
            codes[code] = codes.get(code, 0) + 1
    await asyncio.gather(*[v.close() for v in vs])
    stop.set()
    await poller
    drain = await asyncio.to_thread(wait_idle, server)
    return {"rate_per_page": rate, "pages": pages, "sent": sent, "planned": count * pages,
            "send_seconds": send_seconds,
            "acked": acks, "error_codes": codes, "ping": summary_ms(pings),
            "final_ping_ms": [None if x is None else 1000 * x for x in final],
            "drain_seconds": drain, **polled}


# message -> the error code the server must answer with (the connection stays open)
HOSTILE = {
    "not json": ("this is not json", "invalid_json"),
    "empty": ("", "invalid_json"),
    "json array": ("[1, 2, 3]", "invalid_message"),
    "json number": ("42", "invalid_message"),
    "null": ("null", "invalid_message"),
    "unknown type": ('{"type": "launch_missiles"}', "invalid_message"),
    "no type": ('{"pane": 0}', "invalid_message"),
    "extra field": ('{"type": "ping", "x": 1}', "invalid_message"),
    "pane -1": ('{"type": "remove_pane", "pane": -1}', "invalid_message"),
    "pane 1e9": ('{"type": "remove_pane", "pane": 1000000000}', "invalid_message"),
    "pane float": ('{"type": "remove_pane", "pane": 0.5}', "invalid_message"),
    "pane string": ('{"type": "remove_pane", "pane": "0"}', "invalid_message"),
    "pane bool": ('{"type": "remove_pane", "pane": true}', "invalid_message"),
    "big int": ('{"type": "remove_pane", "pane": ' + "9" * 4000 + "}", "invalid_message"),
    "inf": ('{"type": "set_pane", "pane": 0, "scene": "cbox", "target_spp": 1e999}', "invalid_message"),
    "NaN token": ('{"type": "set_pane", "pane": 0, "scene": "cbox", "target_spp": NaN}', "invalid_message"),
    "width 0": ('{"type": "set_pane", "pane": 0, "scene": "cbox", "settings": {"width": 0}}', "invalid_message"),
    "width over cap": ('{"type": "set_pane", "pane": 0, "scene": "cbox", "settings": {"width": 5000, "height": 8}}', "limit"),
    "spp over cap": ('{"type": "set_pane", "pane": 0, "scene": "cbox", "target_spp": 2000000000}', "limit"),
    "bad estimator": ('{"type": "set_pane", "pane": 0, "scene": "cbox", "settings": {"estimator": "magic"}}', "invalid_message"),
    "depth 1e6": ('{"type": "set_pane", "pane": 0, "scene": "cbox", "settings": {"max_depth": 1000000}}', "invalid_message"),
    "unknown pane": ('{"type": "inspect", "pane": 3, "x": 0, "y": 0}', "unknown_pane"),
    "sync time 0": ('{"type": "sync", "mode": "time", "target_seconds": 0}', "invalid_message"),
    "deep array": ("[" * 8000, "invalid_json"),
    "deep object": ('{"a":' * 2000 + "1" + "}" * 2000, "invalid_json"),
    "NUL byte": ('{"type": "ping"}\x00', "invalid_json"),
    "lone surrogate": ('{"type": "set_pane", "pane": 0, "scene": "\\ud800"}', "invalid_json"),
    "over 16 KiB": ('{"type": "ping", "pad": "' + "x" * 20000 + '"}', "too_large"),
    "16 KiB of multibyte": ("\u20ac" * 6000, "too_large"),
    "binary garbage": (bytes(random.Random(1).randrange(256) for _ in range(4096)), "binary_not_accepted"),
    "binary JSON": (b'{"type": "ping"}', "binary_not_accepted"),
    "many keys": ("{" + ",".join(f'"k{i}": {i}' for i in range(1000)) + "}", "invalid_message"),
}

TRAVERSAL_SCENES = ["..", "../scenes/cbox", "../../etc/passwd", "/etc/passwd", str(ROOT / "scenes" / "cbox.xml"),
                    "%2e%2e%2fetc%2fpasswd", "..%2F..%2Fetc%2Fpasswd", "%252e%252e", "cbox/../cbox",
                    "cbox.xml", "cbox\\..\\cbox", "C:\\Windows\\win.ini", "cbox\u0000", "~root",
                    "scenes/cbox", "file:///etc/passwd", "\u2025/cbox", "cbox ", "x" * 65, "references"]

TRAVERSAL_PATHS = ["/static/../server/app.py", "/static/%2e%2e/server/app.py", "/static/..%2fserver%2fapp.py",
                   "/static/%2e%2e%2f%2e%2e%2fetc%2fpasswd", "/static/..%5cserver%5capp.py",
                   "/static/%252e%252e/server/app.py", "//etc/passwd", "/static//etc/passwd",
                   "/static/%00", "/../../../etc/passwd", "/static/../../../../etc/passwd",
                   "/api/scenes/../../etc/passwd", "/static/.%2e/scenes/cbox.xml", "/scenes/cbox.xml",
                   "/static/../scenes/cbox.xml", "/static/%c0%ae%c0%ae/server/app.py"]


async def hostile_scenario(server: Server) -> dict:
    """Every HOSTILE message on one page: the expected error code each time and a pong after
    all of them; then a message over the 1 MiB frame limit, which closes that page (1009)
    and no other; the scene names of TRAVERSAL_SCENES are refused; HTTP TRAVERSAL_PATHS get 404."""
    v = await Viewer(server.ws_url).open()
    bystander = await Viewer(server.ws_url).open()
    got = {}
    for name, (message, expected) in HOSTILE.items():
        before = len(v.errors)
        await v.send(message)
        lat = await v.ping()
        got[name] = (v.errors[before][0] if len(v.errors) > before else None, expected, lat is not None)
    scenes = {}
    for name in TRAVERSAL_SCENES:
        before = len(v.errors)
        dt, err = await v.set_pane(scene=name)
        scenes[name] = err if dt is None else "ACCEPTED"
        assert len(v.errors) >= before
    alive = await v.ping() is not None
    # a frame over the server's 1 MiB limit closes this page only
    try:
        await v.send("x" * (2 << 20))
        await asyncio.wait_for(v._reader, 10)
    except (ConnectionClosed, asyncio.TimeoutError):
        pass
    big_close = v.closed_code
    bystander_alive = await bystander.ping() is not None
    await v.close()
    await bystander.close()
    http = {p: (await asyncio.to_thread(server.get, p)) for p in TRAVERSAL_PATHS}
    leaked = {p: code for p, (code, body) in http.items()
              if code != 404 or b"import" in body or b"root:" in body or b"<scene" in body}
    return {"messages": got, "alive_after_messages": alive, "oversized_close_code": big_close,
            "bystander_alive": bystander_alive, "scene_names": scenes,
            "http_codes": {p: c for p, (c, _) in http.items()}, "http_leaks": leaked}
