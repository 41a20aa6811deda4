"""Where PathLab's time goes: py-spy samples of a render, summed by function and by line.

    python -m bench.profile [--spp 16] [--threads 1] [--scene cbox] [--selection power]
                                                        (needs `pip install py-spy`)

Records `python -m bench.pathlab_job` rendering a scene (the Cornell box by default; mis,
256², one thread by default, so that every sample is the one render thread; light selection
as given) and sums the samples that fall inside
Render.step: self time by function and by source line, and the inclusive time of the
integrator's phases.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
from collections import Counter

from bench.common import ROOT, SCENE_FILES

PHASES = ["Scene.intersect", "Scene.occluded", "Scene.surface", "PathTracer.emitted",
          "PathTracer.direct", "LightSampler.sample", "AreaLights.sample", "PathTracer.indirect",
          "PathTracer.russian_roulette", "Paths.take", "Accumulator.deposit", "Scene.spawn",
          "SphereLights.sample", "LightSampler.sample_point",
          "Film.add", "onb", "to_local", "to_world", "sample_keys", "uniform2",
          "Camera.generate_rays", "Materials.groups", "Materials.sample"]


def available() -> bool:
    return shutil.which("py-spy") is not None


def scene_path(name) -> str:
    """A bench scene's file: the built-in ones, and 'cairn', bench/cairn.py's (generated)."""
    if name == "cairn":
        from bench import cairn
        return str(cairn.ensure())
    return str(SCENE_FILES[name])


def record(spp=16, threads=1, rate=200, scene="cbox", selection="power"):
    job = {"kind": "cost", "scene": scene_path(scene), "spp": spp, "warmup": 1, "time_embree": False,
           "settings": {"estimator": "mis", "threads": threads, "light_selection": selection}}
    with tempfile.TemporaryDirectory() as d:
        raw = os.path.join(d, "profile.txt")
        env = dict(os.environ, PYTHONPATH=str(ROOT))
        p = subprocess.run(["py-spy", "record", "-r", str(rate), "-f", "raw", "-o", raw, "--",
                            sys.executable, "-m", "bench.pathlab_job"], input=json.dumps(job),
                           capture_output=True, text=True, cwd=ROOT, env=env, timeout=1800)
        if not os.path.exists(raw):
            return {"error": (p.stderr or p.stdout)[-1000:]}
        lines = open(raw).read().splitlines()
    return summarise(lines, {**job, "scene": scene})


def _name(frame):
    return frame.rsplit(" (", 1)[0]


def _where(frame):
    return frame.rsplit(" (", 1)[-1].rstrip(")")


def summarise(lines, job=None):
    by_func, by_line, incl, by_own = Counter(), Counter(), Counter(), Counter()
    total = 0
    for line in lines:
        stack, _, count = line.rpartition(" ")
        try:
            n = int(count)
        except ValueError:
            continue
        frames = stack.split(";")
        names = [_name(f) for f in frames]
        if "Render.step" not in names:
            continue
        total += n
        leaf = frames[-1]
        by_func[_name(leaf)] += n
        by_line[f"{_name(leaf)} ({_where(leaf)})"] += n
        for name in set(names):
            incl[name] += n
        # the innermost frame in PathLab's own code: numpy's Python wrappers (np.take,
        # np.stack, …) are charged to the renderer line that called them
        own = next((f for f in reversed(frames) if "renderer/" in f), leaf)
        by_own[f"{_name(own)} ({_where(own)})"] += n
    share = lambda c: [(k, v / total) for k, v in c.most_common(18)] if total else []
    phases = [(p, incl[p] / total) for p in PHASES if incl.get(p)] if total else []
    return {"samples": total, "self_by_function": share(by_func), "self_by_line": share(by_line),
            "self_by_renderer_line": share(by_own),
            "inclusive_phases": sorted(phases, key=lambda x: -x[1]), "job": job}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--spp", type=int, default=16)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--scene", default="cbox", choices=sorted(SCENE_FILES) + ["cairn"])
    ap.add_argument("--selection", default="power", choices=("uniform", "power", "tree"))
    a = ap.parse_args(argv)
    if not available():
        print("py-spy not installed (pip install py-spy)")
        return 1
    r = record(a.spp, a.threads, scene=a.scene, selection=a.selection)
    if "error" in r:
        print(r["error"])
        return 1
    print(f"{r['samples']} samples inside Render.step")
    for title, key in (("self time by function", "self_by_function"), ("self time by line", "self_by_line"),
                       ("self time by renderer line (numpy wrappers charged to their caller)", "self_by_renderer_line"),
                       ("inclusive time of the phases", "inclusive_phases")):
        print(f"\n{title}:")
        for k, v in r[key]:
            print(f"  {100 * v:5.1f} %  {k}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
