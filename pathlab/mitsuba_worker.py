"""The Mitsuba 3 side of a peer measurement, run in a process of its own by pathlab.mitsuba:

    python -m pathlab.mitsuba_worker --probe llvm_ad_rgb     # does this variant render here?
    python -m pathlab.mitsuba_worker < job.json              # a timed series of renders

A process of its own because a variant can set and then fail while compiling its first
kernel (llvm_ad_rgb with a libLLVM it cannot use), and that failure aborts the process.

The job (JSON on stdin): xml, scene_dir, variant, defines, threads (None: Mitsuba's default),
warmup_spp / warmup_seed (one untimed render: JIT, caches), then either `schedule` (a list
of spp) or `budget` seconds (1, 2, 4, ... spp while the next render likely fits, up to
`max_spp`); render i uses seed + i·seed_step. Each render is timed up to the image in numpy
and saved as out_dir/mitsuba_SPP.npy. Every message is one JSON line on stdout.
"""
from __future__ import annotations

import json
import os
import resource
import sys
import time

import numpy as np


def say(**kw):
    print(json.dumps(kw), flush=True)


def cpu_seconds() -> float:
    u = resource.getrusage(resource.RUSAGE_SELF)
    return u.ru_utime + u.ru_stime


def peak_rss_mb() -> float:
    """Peak resident set size of this process (VmHWM), MB."""
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024
    return float("nan")


def probe(variant: str):
    """Set the variant and render a 4×4 image of a constant sky: the kernels compile."""
    import mitsuba as mi
    mi.set_variant(variant)
    scene = mi.load_dict({"type": "scene", "integrator": {"type": "path"},
                          "sensor": {"type": "perspective",
                                     "film": {"type": "hdrfilm", "width": 4, "height": 4}},
                          "sky": {"type": "constant"}})
    img = np.array(mi.render(scene, spp=1))
    if not np.isfinite(img).all():
        raise RuntimeError("the test render is not finite")
    say(ok=True, variant=variant, version=mi.__version__)


def run(job: dict):
    import drjit as dr
    import mitsuba as mi
    mi.set_variant(job["variant"])
    if job.get("threads"):
        dr.set_thread_count(int(job["threads"]))
    mi.Thread.thread().file_resolver().prepend(job["scene_dir"])
    t0 = time.perf_counter()
    scene = mi.load_file(job["xml"], **job.get("defines", {}))
    say(variant=mi.variant(), version=mi.__version__, threads=dr.thread_count(),
        load_seconds=time.perf_counter() - t0)

    def render(spp, seed):
        c0, t0 = cpu_seconds(), time.perf_counter()
        img = np.array(mi.render(scene, spp=spp, seed=seed), copy=True)
        dr.sync_thread()
        return img, time.perf_counter() - t0, cpu_seconds() - c0

    _, warm, _ = render(job["warmup_spp"], job["warmup_seed"])
    say(warmup=warm)
    schedule, budget, max_spp = job.get("schedule"), job.get("budget"), job.get("max_spp")
    seed, step = job["seed"], job.get("seed_step", 0)
    i, spp = 0, schedule[0] if schedule else 1
    while True:
        img, dt, cpu = render(spp, seed + i * step)
        f = os.path.join(job["out_dir"], f"mitsuba_{spp}.npy")
        np.save(f, np.ascontiguousarray(img[..., :3], np.float32))
        say(spp=spp, seconds=dt, cpu_seconds=cpu, file=f)
        i += 1
        if schedule:
            if i == len(schedule):
                break
            spp = schedule[i]
        else:
            if (max_spp and spp >= max_spp) or 2 * dt > budget:
                break
            spp = min(2 * spp, max_spp) if max_spp else 2 * spp
    say(done=True, peak_rss_mb=peak_rss_mb())


def main(argv):
    try:
        if argv[:1] == ["--probe"]:
            probe(argv[1])
        else:
            run(json.load(sys.stdin))
    except Exception as e:  # noqa: BLE001 - reported to the parent as one line
        say(error=(f"{type(e).__name__}: {e}".splitlines() or ["?"])[0])
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
