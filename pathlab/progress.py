"""Driving a progressive render: steps of passes that Ctrl-C can stop cleanly, towards a
number of passes or a time budget, with a progress bar (spp, samples/s, time left).

A step runs in a worker thread so that Ctrl-C (a KeyboardInterrupt in the main thread)
cancels it between passes: what was rendered so far stays consistent and can be written.
"""
from __future__ import annotations

import sys
import threading
import time

from renderer import Render

STEP_SECONDS = 0.25          # a step of passes lasts about this long (progress, Ctrl-C latency)
BAR_DELAY = 0.5              # the bar appears once an operation lasts this long
BAR_STEPS = 1000             # the bar's resolution
BAR_FORMAT = "{desc}: {percentage:3.0f}% |{bar:30}| "


def step_render(r: Render, n: int) -> int:
    """r.step(n) in a worker thread. On Ctrl-C the step is cancelled, and only once it has
    returned (the film consistent again) is the KeyboardInterrupt passed on."""
    box = {}

    def work():
        try:
            box["done"] = r.step(n)
        except BaseException as e:  # noqa: BLE001 - handed to the caller's thread
            box["error"] = e

    t = threading.Thread(target=work, name="pathlab-step", daemon=True)
    interrupted = False
    started = False
    while True:
        # every statement of the wait is inside the try: a Ctrl-C landing anywhere here
        # must still wait for the step to finish (or the film would be read mid-pass)
        try:
            if not started:
                started = True
                t.start()
            if interrupted:
                r.cancel()
            if not t.is_alive():
                break
            t.join(0.1)
        except KeyboardInterrupt:
            interrupted = True
    if "error" in box:
        raise box["error"]
    if interrupted:
        raise KeyboardInterrupt
    return box["done"]


def _in_notebook() -> bool:
    """A Jupyter kernel, where tqdm.auto draws a widget (stderr is no terminal there)."""
    import tqdm.auto  # noqa: F401 - makes the choice below, with its warning silenced
    from tqdm.autonotebook import tqdm as chosen
    from tqdm.std import tqdm as terminal
    return chosen is not terminal


class Progress:
    """A progress bar (tqdm.auto: a line on a terminal, a widget in a notebook) showing a
    fraction done and a text. `enabled` None: on when stderr is a terminal or in a notebook."""

    def __init__(self, desc: str, enabled: bool | None = None, stream=None):
        stream = stream or sys.stderr
        if enabled is None:
            enabled = (hasattr(stream, "isatty") and stream.isatty()) or _in_notebook()
        self.bar = None
        if enabled:
            from tqdm.auto import tqdm
            self.bar = tqdm(total=BAR_STEPS, desc=desc, file=stream, delay=BAR_DELAY, leave=False,
                            bar_format=BAR_FORMAT)

    def update(self, fraction: float, text: str):
        if self.bar is None:
            return
        self.bar.bar_format = BAR_FORMAT + text.replace("{", "{{").replace("}", "}}")
        self.bar.update(int(round(min(max(fraction, 0.0), 1.0) * BAR_STEPS)) - self.bar.n)

    def close(self):
        if self.bar is not None:
            self.bar.close()
            self.bar = None


def progress_text(spp, rate, left=None) -> str:
    text = f"{spp} spp, {rate / 1e6:.2f} M samples/s"
    if left is not None:
        text += f", {duration(left)} left"
    return text


def duration(s: float) -> str:
    """Seconds as '12.3 s', 'm:ss' or 'h:mm:ss'."""
    s = max(0.0, s)
    if s < 60:
        return f"{s:.1f} s"
    m, s = divmod(int(round(s)), 60)
    if m < 60:
        return f"{m}:{s:02d}"
    h, m = divmod(m, 60)
    return f"{h}:{m:02d}:{s:02d}"


class Progressive:
    """Steps a Render towards a number of passes or a time budget, in steps of about
    STEP_SECONDS. `seconds` is the time spent rendering (the clock of relMSE-vs-time)."""

    def __init__(self, r: Render, bar: Progress | None = None):
        self.r = r
        self.bar = bar
        self.seconds = 0.0
        self.pass_seconds = None

    def advance(self, spp: int | None = None, seconds: float | None = None):
        """More passes until r.spp ≥ spp or `seconds` of rendering are used up: a pass is
        not started when less than half of it would fit in the budget (at least one pass is
        always rendered). Raises KeyboardInterrupt after a clean cancel."""
        r = self.r
        while True:
            n = 1
            if self.pass_seconds:
                # whole rounds of the render's chunks: part of a round traces smaller waves,
                # which costs more per pass (and would time the step size, not the renderer)
                k = r.passes_per_round
                n = k * max(1, round(STEP_SECONDS / self.pass_seconds / k))
            if spp is not None:
                if r.spp >= spp:
                    return
                n = min(n, spp - r.spp)
            if seconds is not None:
                remaining = seconds - self.seconds
                if r.spp >= 1 and (remaining <= 0 or (self.pass_seconds is not None and
                                                      remaining < 0.5 * self.pass_seconds)):
                    return
                if self.pass_seconds:
                    n = min(n, max(1, int(round(remaining / self.pass_seconds))))
            t0 = time.perf_counter()
            done = step_render(r, n)
            dt = time.perf_counter() - t0
            self.seconds += dt
            if done:
                self.pass_seconds = dt / done
            if self.bar is not None:
                self._show(spp, seconds)
            if done < n:
                return

    def _show(self, spp, seconds):
        r = self.r
        rate = r.stats["samples_per_second"]
        if seconds is not None and (spp is None or (seconds - self.seconds) <
                                    (spp - r.spp) * (self.pass_seconds or 0)):
            frac, left = self.seconds / seconds, seconds - self.seconds
        elif spp is not None:
            frac, left = r.spp / spp, (spp - r.spp) * (self.pass_seconds or 0)
        else:
            frac, left = 0.0, None
        self.bar.update(frac, progress_text(r.spp, rate, left))
