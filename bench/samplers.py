"""Samplers: independent, stratified and Sobol, beside Mitsuba 3's samplers on the same scenes.

For the Cornell box, the Veach plates and the material spheres (half their resolution,
against their references box-filtered to it), renders each PathLab sampler progressively to
4, 16, 64 and 256 spp (MIS, one render thread, the CPU seconds of the render), and Mitsuba 3
(scalar_rgb, two threads — with one, it deadlocks loading an environment map — and the CPU
seconds of both, an independent render at each spp) with each of its samplers:
independent, stratified, multijitter, ldsampler, and orthogonal at the prime squares 9, 25,
49 and 121. Rounds of different seeds, interleaved (each round renders every sampler in
turn, so a change in the machine's load falls on all alike); the mean of the rounds.

Reported per scene and renderer:
  relMSE at equal spp (64 and 256), minus the reference's own noise (the floor);
  the slope of log(relMSE − floor) against log(spp), a least-squares fit (−1: 1/N);
  efficiency 1 / (relMSE × CPU seconds) at 64 spp;
  equal-error speed-up: the CPU seconds the independent sampler of the same renderer takes
  to reach its relMSE at 64 spp over the seconds this sampler takes to reach that relMSE
  (log-log interpolation along its series), and the same against PathLab's independent.
Also the relMSE at 64 spp of every PathLab estimator with each sampler (cbox, veach_mis).
Writes bench/samplers.md and bench/samplers.json (after each scene, so that --resume can take
the scenes already measured from it).

    python3 bench/samplers.py [--rounds 2] [--quick] [--no-peers] [--scenes cbox,...] [--resume]
"""
from __future__ import annotations

import argparse
import json
import tempfile
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from pathlab import mitsuba, resources
from pathlab.common import BatchError
from renderer import Render, Settings, load_scene
from renderer.metrics import relmse

from bench.common import loadavg, machine, probe, reference_floor

BENCH = Path(__file__).resolve().parent
SAMPLERS = Settings.options()["sampler"].choices
SCENES = ("cbox", "veach_mis", "material_spheres")
SCALE = 2                                   # render at 1/SCALE of the resolution
SPP = (4, 16, 64, 256)
EQUAL_SPP = 64
PEER_SAMPLERS = {"independent": SPP, "stratified": SPP, "multijitter": SPP, "ldsampler": SPP,
                 "orthogonal": (9, 25, 49, 121)}     # orthogonal takes prime squares
ESTIMATORS = ("bsdf", "nee", "mis")
ESTIMATOR_SCENES = ("cbox", "veach_mis")
PEER_THREADS = 2


def downsample(a, k):
    if a is None:
        return None
    h, w = a.shape[0] // k, a.shape[1] // k
    return a.reshape(h, k, w, k, -1).mean(axis=(1, 3))


def reference(name):
    path = resources.reference(name)
    ref = np.load(path)
    se_path = path.with_name(f"{name}.stderr.npy")
    se = np.load(se_path) if se_path.exists() else None
    # the box-filtered stderr: k² independent pixels averaged
    return downsample(ref, SCALE), None if se is None else np.sqrt(downsample(se ** 2, SCALE)) / SCALE


def pathlab_series(scene, ref, sampler, seed, estimator="mis", spps=SPP):
    h, w = ref.shape[:2]
    st = Settings(estimator=estimator, sampler=sampler, seed=seed, width=w, height=h, threads=1)
    points = []
    with Render(scene, st) as render:
        c0, done = time.process_time(), 0
        for spp in spps:
            render.step(spp - done)
            done = spp
            points.append({"spp": spp, "relmse": relmse(render.mean(), ref),
                           "cpu_seconds": time.process_time() - c0})
    return points


def mitsuba_series(name, scene, ref, sampler, seed):
    """Mitsuba 3 with `sampler` in place of the file's: the same scene at our film size."""
    h, w = ref.shape[:2]
    path = resources.builtin_scene(name)
    root = ET.fromstring(mitsuba.mitsuba_xml(path, scene, Settings(width=w, height=h)))
    for node in root.iter("sampler"):
        node.set("type", sampler)
    with tempfile.TemporaryDirectory(prefix="pathlab-samplers-") as tmp:
        xml = Path(tmp) / Path(path).name
        xml.write_text(ET.tostring(root, encoding="unicode"))
        r = mitsuba.render_series(xml, variant="scalar_rgb", seed=seed, seed_step=1,
                                  schedule=PEER_SAMPLERS[sampler], threads=PEER_THREADS, reference=ref,
                                  scene_dir=path.parent, timeout=3600)
    return [{"spp": p["spp"], "relmse": p["relmse"], "cpu_seconds": p["cpu_seconds"]}
            for p in r["points"]], r["version"]


def mean_points(rounds):
    """The mean over rounds of each point (the same spp in every round)."""
    return [{k: (p[0][k] if k == "spp" else float(np.mean([q[k] for q in p]))) for k in p[0]}
            for p in zip(*rounds)]


def slope(points, floor):
    x = np.log([p["spp"] for p in points])
    y = np.log([max(p["relmse"] - floor, 1e-12) for p in points])
    return float(np.polyfit(x, y, 1)[0])


def seconds_to(points, target):
    """CPU seconds at which the series reaches relMSE `target`: log-log interpolation
    between the points that bracket it, extrapolated from the nearest two outside them.
    Also whether it was extrapolated."""
    t = np.log([p["cpu_seconds"] for p in points])
    e = np.log([p["relmse"] for p in points])
    g = np.log(target)
    below = np.flatnonzero(e <= g)
    i = int(below[0]) if len(below) else len(e) - 1
    i = min(max(i, 1), len(e) - 1)
    f = (g - e[i - 1]) / (e[i] - e[i - 1]) if e[i] != e[i - 1] else 0.0
    outside = not (e.min() <= g <= e.max())
    return float(np.exp(t[i - 1] + f * (t[i] - t[i - 1]))), outside


def at(points, spp):
    return next((p for p in points if p["spp"] == spp), None)


def summarise(series, floor, baseline):
    """Per sampler: relMSE − floor at equal spp, slope, efficiency, equal-error speed-ups
    against this renderer's independent and against `baseline` (PathLab's independent)."""
    own = series["independent"]
    target_own = at(own, EQUAL_SPP)
    target_base = at(baseline, EQUAL_SPP)
    out = {}
    for name, pts in series.items():
        p64 = at(pts, EQUAL_SPP)
        row = {"slope": slope(pts, floor), "points": pts}
        for spp in (EQUAL_SPP, 256):
            p = at(pts, spp)
            row[f"relmse_{spp}"] = None if p is None else p["relmse"] - floor
        row["efficiency"] = None if p64 is None else 1 / (p64["relmse"] * p64["cpu_seconds"])
        t, out_own = seconds_to(pts, target_own["relmse"])
        row["speedup"], row["speedup_extrapolated"] = target_own["cpu_seconds"] / t, out_own
        t, out_base = seconds_to(pts, target_base["relmse"])
        row["speedup_vs_pathlab"], row["speedup_vs_pathlab_extrapolated"] = target_base["cpu_seconds"] / t, out_base
        out[name] = row
    return out


def measure(rounds, spps, peers, scenes, results, save):
    """Each scene not yet in `results`, into it; save(results, version) after each."""
    version = None
    for name in scenes:
        if name in results:
            continue
        scene = load_scene(resources.builtin_scene(name))
        ref, ref_se = reference(name)
        floor = reference_floor(ref, ref_se)
        runs = {("pathlab", s): [] for s in SAMPLERS}
        if peers:
            runs.update({("mitsuba", s): [] for s in PEER_SAMPLERS})
        probes = []
        for r in range(rounds):
            probes.append({"gb_s": probe(), "load": loadavg()[0]})
            keys = list(runs)
            for key in keys[r % len(keys):] + keys[:r % len(keys)]:
                who, sampler = key
                if who == "pathlab":
                    runs[key].append(pathlab_series(scene, ref, sampler, 100 + r, spps=spps))
                else:
                    pts, version = mitsuba_series(name, scene, ref, sampler, 100 + r)
                    runs[key].append(pts)
            print(f"{name}: round {r + 1} of {rounds} done", flush=True)
        pathlab_pts = {s: mean_points(runs["pathlab", s]) for s in SAMPLERS}
        res = {"floor": floor, "size": f"{ref.shape[1]}x{ref.shape[0]}", "probes": probes,
               "pathlab": summarise(pathlab_pts, floor, pathlab_pts["independent"])}
        if peers:
            peer_pts = {s: mean_points(runs["mitsuba", s]) for s in PEER_SAMPLERS}
            res["mitsuba"] = summarise(peer_pts, floor, pathlab_pts["independent"])
        results[name] = res
        save(results, version)
    return results, version


def measure_estimators(rounds, spp):
    out = {}
    for name in ESTIMATOR_SCENES:
        scene = load_scene(resources.builtin_scene(name))
        ref, ref_se = reference(name)
        floor = reference_floor(ref, ref_se)
        out[name] = {est: {s: float(np.mean([pathlab_series(scene, ref, s, 200 + r, est, (spp,))[0]["relmse"]
                                             for r in range(rounds)])) - floor
                           for s in SAMPLERS} for est in ESTIMATORS}
    return out


def _f(v, fmt=".3g"):
    return "—" if v is None else format(v, fmt)


def report(results, estimators, rounds, version, spps):
    m = machine()
    version = version or m["versions"].get("mitsuba", "")
    lines = ["# Samplers: independent, stratified, Sobol — and Mitsuba 3's", "",
             "Written by `python3 bench/samplers.py`. Each scene at half its resolution against its "
             "reference box-filtered to it; MIS (balance heuristic, power light selection) at the "
             f"scene's depth; one render thread; {rounds} round{'s' if rounds > 1 else ''} of interleaved "
             "renders (seeds 100, 101, ...), the mean of the rounds. PathLab renders progressively to "
             f"{', '.join(map(str, spps))} spp; Mitsuba 3 "
             f"{version or ''} (scalar_rgb, two threads, their CPU seconds added) renders each spp anew, with the sampler of "
             "the scene file replaced (Mitsuba picks lights uniformly, PathLab by power: on the Veach plates "
             "that alone gives Mitsuba's independent sampler half PathLab's error). relMSE is minus the "
             "reference's own noise (floor); seconds "
             "are CPU seconds. slope: of log relMSE against log spp (−1 is 1/N). efficiency = "
             f"1 / (relMSE × seconds) at {EQUAL_SPP} spp. speed-up: at equal error, the seconds the "
             f"renderer's own independent sampler needs to reach its {EQUAL_SPP}-spp relMSE over "
             "the seconds this sampler needs (vs PathLab: PathLab's independent instead); * marks "
             "an error reached outside the measured spp (extrapolated). All figures come from one "
             "run; compare ratios.", ""]
    lines += [f"Machine: {m['cpu']}, {m['nproc']} cores ({m['affinity']} usable), {m['memory_gb']} GB, "
              f"Linux {m['kernel']}; " + ", ".join(f"{k} {v}" for k, v in m["versions"].items()) + ". "
              "Probe (bench.common.probe: GB/s of a numpy multiply streaming over 64 MB, the best of "
              "three) and 1-minute load average at the start of each round, per scene below.", ""]
    for name, res in results.items():
        pr = res.get("probes", [])
        probe_text = ("; probe " + ", ".join(f"{q['gb_s']:.1f} GB/s at load {q['load']:.1f}" for q in pr)) if pr else ""
        lines += [f"## {name} ({res['size']}, floor {res['floor']:.2g}{probe_text})", "",
                  f"| renderer | sampler | relMSE {EQUAL_SPP} spp | relMSE 256 spp | slope | CPU s "
                  f"{EQUAL_SPP} spp | efficiency | speed-up | vs PathLab |",
                  "|---|---|---:|---:|---:|---:|---:|---:|---:|"]
        for who in ("pathlab", "mitsuba"):
            for s, row in res.get(who, {}).items():
                p = at(row["points"], EQUAL_SPP)
                lines.append(
                    f"| {'PathLab' if who == 'pathlab' else 'Mitsuba 3'} | {s} | {_f(row[f'relmse_{EQUAL_SPP}'], '.4g')} "
                    f"| {_f(row['relmse_256'], '.4g')} | {row['slope']:.2f} | {_f(p and p['cpu_seconds'], '.2f')} "
                    f"| {_f(row['efficiency'])} | {row['speedup']:.2f}{'*' if row['speedup_extrapolated'] else ''} "
                    f"| {row['speedup_vs_pathlab']:.2f}{'*' if row['speedup_vs_pathlab_extrapolated'] else ''} |")
        if "mitsuba" in res:
            o = res["mitsuba"]["orthogonal"]["points"]
            lines += ["", f"(Mitsuba's orthogonal renders {', '.join(str(p['spp']) for p in o)} spp; "
                      "its relMSE columns are empty, its speed-ups interpolate its series.)"]
        lines.append("")
    if results:
        lines += ["## The best sampler", "",
                  "By efficiency at equal error (the speed-up over the renderer's own independent "
                  "sampler); in brackets the relMSE at 64 spp over independent's.", "",
                  "| scene | PathLab's best | Mitsuba 3's best |", "|---|---|---|"]
        for name, res in results.items():
            cells = []
            for who in ("pathlab", "mitsuba"):
                rows = res.get(who)
                if not rows:
                    cells.append("—")
                    continue
                best = max(rows, key=lambda s: rows[s]["speedup"])
                e = rows[best][f"relmse_{EQUAL_SPP}"]
                ratio = "" if e is None else f" ({e / rows['independent'][f'relmse_{EQUAL_SPP}']:.2f})"
                cells.append(f"{best}: {rows[best]['speedup']:.2f}×{ratio}")
            lines.append(f"| {name} | {cells[0]} | {cells[1]} |")
        best = {max(res["pathlab"], key=lambda s: res["pathlab"][s]["speedup"]) for res in results.values()}
        lines += ["", f"PathLab's most efficient sampler on {'every scene here' if len(best) == 1 else 'these scenes'}: "
                  f"{', '.join(sorted(best))}. The default stays independent: a film's standard error (the page's "
                  "rel. σ and heat map, the EXR's stderr layer, the relMSE the variance implies where a scene "
                  "has no reference, and the z-tests of the test suite that use it) reads a pixel's samples as "
                  "independent, which for stratified and Sobol samples overstates the error; with Sobol as the "
                  "default those would mislead and those tests would lose their power without failing. Choose "
                  "`--sampler sobol` (or `Settings(sampler=\"sobol\")`) for a render judged against a reference."]
        lines.append("")
    if estimators:
        lines += [f"## Every estimator at {EQUAL_SPP} spp (relMSE − floor; in brackets over independent's)", "",
                  "| scene | estimator | " + " | ".join(SAMPLERS) + " |",
                  "|---|---|" + "---:|" * len(SAMPLERS)]
        for name, res in estimators.items():
            for est, row in res.items():
                lines.append(f"| {name} | {est} | " + " | ".join(
                    f"{row[s]:.4g} ({row[s] / row['independent']:.2f})" for s in SAMPLERS) + " |")
        lines.append("")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--quick", action="store_true", help="one round, to 64 spp, no estimator table")
    ap.add_argument("--no-peers", action="store_true", help="leave Mitsuba 3 out")
    ap.add_argument("--out", default=str(BENCH / "samplers.md"))
    ap.add_argument("--scenes", default=",".join(SCENES), help="comma-separated")
    ap.add_argument("--resume", action="store_true", help="keep the scenes already in the JSON")
    ap.add_argument("--report", action="store_true", help="only write the report from the JSON")
    a = ap.parse_args(argv)
    rounds, spps = (1, SPP[:3]) if a.quick else (a.rounds, SPP)
    peers = not a.no_peers and mitsuba.available()
    out = Path(a.out)
    if a.report and not out.with_suffix(".json").exists():
        raise SystemExit(f"bench/samplers.py: --report needs {out.with_suffix('.json')}")
    keep = (a.resume or a.report) and out.with_suffix(".json").exists()
    old = json.loads(out.with_suffix(".json").read_text()) if keep else {}
    state = {"results": old.get("results", {}), "estimators": old.get("estimators", {}),
             "rounds": rounds, "mitsuba": old.get("mitsuba")}

    def save(results=None, version=None):
        if results is not None:
            state["results"] = results
        state["mitsuba"] = version or state["mitsuba"]
        out.with_suffix(".json").write_text(json.dumps(state, indent=1))
        out.write_text(report(state["results"], state["estimators"], rounds, state["mitsuba"], spps))

    if a.report:
        rounds = state["rounds"] = old.get("rounds", rounds)
        save()
        print(out.read_text())
        return
    try:
        measure(rounds, spps, peers, a.scenes.split(","), state["results"], save)
    except BatchError as e:
        raise SystemExit(f"bench/samplers.py: {e}")
    if not a.quick and not state["estimators"]:
        state["estimators"] = measure_estimators(rounds, EQUAL_SPP)
        save()
    print(out.read_text())


if __name__ == "__main__":
    main()
