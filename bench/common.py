"""Shared helpers of the benchmark: paths, references, machine facts, subprocess workers.

relMSE and efficiency are pathlab's (renderer.metrics, pathlab.bench); built-in scenes and
their references are found through pathlab.resources."""
from __future__ import annotations

import json
import os
import platform
import resource
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np

from pathlab import resources
from renderer.metrics import relmse

BENCH = Path(__file__).resolve().parent
ROOT = BENCH.parent

THREADS = 2                                       # PathLab's and Mitsuba 3's, in every measurement
PEER_VARIANTS = ("scalar_rgb", "llvm_ad_rgb")      # the Mitsuba 3 variants, in the report's order

# The scenes of the benchmark, each judged against the reference of the same name.
SCENE_FILES = {name: resources.builtin_scene(name) for name in ("cbox", "veach_mis", "many_lights")}


def reference_floor(ref, ref_stderr) -> float:
    """The relMSE that the reference's own noise adds to every measurement: an independent
    render x has E[relMSE] ≈ relMSE_true(x) + mean(se_ref² / (r² + 0.01)), the relMSE of the
    reference displaced by its standard error."""
    if ref_stderr is None:
        return 0.0
    r = np.asarray(ref, np.float64)
    return relmse(r + np.asarray(ref_stderr, np.float64), r)


def find_reference(name):
    """(image, stderr or None, path) of the converged render of built-in scene `name`, or None."""
    p = resources.reference(name)
    if p is None:
        return None
    se = p.with_name(f"{name}.stderr.npy")
    return np.load(p), (np.load(se) if se.exists() else None), p


def repo_path(path) -> str:
    """A path as the results record it: relative to the repository when inside it."""
    p = Path(path).resolve()
    return str(p.relative_to(ROOT.resolve())) if p.is_relative_to(ROOT.resolve()) else p.name


def loadavg() -> tuple[float, float, float]:
    return os.getloadavg()


def _worker_pids() -> list[int]:
    """The live render worker processes of this process (renderer.workers), if any."""
    w = sys.modules.get("renderer.workers")
    return w.running_pids() if w is not None else []


def _proc_mb(pid, file, key, missing=float("nan")) -> float:
    """The figure `key` (in kB) of /proc/PID/FILE, in MB."""
    try:
        for line in open(f"/proc/{pid}/{file}"):
            if line.startswith(key):
                return int(line.split()[1]) / 1024
    except OSError:
        pass
    return missing


def _vm_hwm_mb(pid="self") -> float:
    return _proc_mb(pid, "status", "VmHWM:")


def peak_rss_mb() -> float:
    """Peak resident set size (VmHWM) of this process plus that of each live render worker
    process, MB (a sum of peaks: at least the peak of the sum)."""
    own = _vm_hwm_mb()
    if own != own:
        own = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    return own + sum(x for x in map(_vm_hwm_mb, _worker_pids()) if x == x)


def _pss_mb(pid) -> float:
    """Proportional set size of a process, MB: its private pages plus its share of the pages
    it shares (a page that n processes map counts 1/n in each), from smaps_rollup."""
    return _proc_mb(pid, "smaps_rollup", "Pss:", 0.0)


class TreeMemory:
    """The peak memory of this process and its render workers together, as the sum of their
    proportional set sizes sampled every `interval` s in a thread (with forked workers the
    scene's pages are shared: a sum of the processes' RSS would count them once per worker);
    and the sum of their peak RSS (VmHWM), which counts shared pages in every process."""

    def __init__(self, interval=0.05):
        self.interval = interval
        self.peak_pss_mb = 0.0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True, name="bench-memory")

    def __enter__(self):
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join()
        self.sample()

    def sample(self):
        total = _pss_mb("self") + sum(_pss_mb(p) for p in _worker_pids())
        self.peak_pss_mb = max(self.peak_pss_mb, total)

    def _run(self):
        while not self._stop.wait(self.interval):
            self.sample()

    def report(self) -> dict:
        return {"peak_pss_mb": self.peak_pss_mb, "peak_rss_sum_mb": peak_rss_mb()}


def machine_busy_seconds() -> float:
    """CPU-seconds the whole machine has spent busy since boot (all cores, /proc/stat)."""
    try:
        f = open("/proc/stat").readline().split()[1:]
        user, nice, system, idle, iowait, irq, softirq, steal = (int(x) for x in f[:8])
        return (user + nice + system + irq + softirq + steal) / os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError):
        return float("nan")


def children_cpu_seconds() -> float:
    u = resource.getrusage(resource.RUSAGE_CHILDREN)
    return u.ru_utime + u.ru_stime


def cpu_seconds() -> float:
    """CPU seconds of this process, of its ended children and of its live render workers."""
    u = resource.getrusage(resource.RUSAGE_SELF)
    c = resource.getrusage(resource.RUSAGE_CHILDREN)
    total = u.ru_utime + u.ru_stime + c.ru_utime + c.ru_stime
    tick = os.sysconf("SC_CLK_TCK")
    for pid in _worker_pids():
        try:
            f = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
            total += (int(f[11]) + int(f[12])) / tick        # utime, stime
        except (OSError, IndexError, ValueError):
            pass
    return total


#: the machine probe's array: larger than a core's cache, about the working set of a render
PROBE_BYTES = 64 << 20


def probe() -> float:
    """GB/s of a numpy multiply streaming over PROBE_BYTES (read and write, the best of three):
    how fast numpy's memory-bound steps run at this moment. On a shared host this moves with
    the neighbours' use of the memory system, which /proc/stat cannot see; PathLab, whose
    steps are memory-bound, slows with it much more than a compiled renderer does."""
    a = np.ones(PROBE_BYTES // 4, np.float32)
    b = np.empty_like(a)
    best = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        np.multiply(a, np.float32(1.5), out=b)
        best = min(best, time.perf_counter() - t0)
    return 2 * a.nbytes / best / 1e9


def machine() -> dict:
    cpu = "unknown"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem = 0.0
    try:
        for line in open("/proc/meminfo"):
            if line.startswith("MemTotal:"):
                mem = int(line.split()[1]) / 1024 ** 2
    except OSError:
        pass
    versions = {"python": platform.python_version(), "numpy": np.__version__}
    for mod in ("embreex", "mitsuba", "drjit"):
        try:
            from importlib.metadata import version
            versions[mod] = version(mod)
        except Exception:
            versions[mod] = "not installed"
    return {"nproc": os.cpu_count(), "affinity": len(os.sched_getaffinity(0)),
            "cpu": cpu, "memory_gb": round(mem, 1), "kernel": platform.release(),
            "versions": versions}


def run_worker(module: str, args: dict, timeout: float = 1800, env: dict | None = None,
               argv: tuple = ()) -> dict:
    """Run `python -m bench.<module>` with a JSON job on stdin; the worker prints one JSON
    line starting with RESULT. Each measurement gets its own process, so that peak memory and
    JIT caches are its own."""
    e = dict(os.environ)
    e["PYTHONPATH"] = str(ROOT) + os.pathsep + e.get("PYTHONPATH", "")
    if env:
        e.update(env)
    t0 = time.perf_counter()
    p = subprocess.run([sys.executable, "-m", f"bench.{module}", *argv], input=json.dumps(args),
                       capture_output=True, text=True, timeout=timeout, cwd=ROOT, env=e)
    for line in p.stdout.splitlines()[::-1]:
        if line.startswith("RESULT "):
            out = json.loads(line[7:])
            out.setdefault("process_seconds", time.perf_counter() - t0)
            return out
    if p.returncode == 0 and not p.stdout.strip():
        p.stderr = p.stderr or "no result"
    return {"error": (p.stderr or p.stdout)[-2000:], "returncode": p.returncode}


def worker_main(fn):
    """The entry point of a worker module: job from stdin, result to stdout."""
    job = json.loads(sys.stdin.read())
    out = fn(job)
    out["peak_rss_mb"] = peak_rss_mb()
    print("RESULT " + json.dumps(out), flush=True)
