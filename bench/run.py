"""PathLab's benchmark: run time against error, peers, scaling, memory, profile.

    python bench/run.py --out bench/RESULTS.md          # the full run (about 15–20 minutes)
    python bench/run.py --quick --out /tmp/quick.md     # a smoke run (about 2 minutes)

Options: --only scenes,scaling,threads,bare,interactive,memory,heavy,profile,gallery (default:
all; gallery only with --gallery FOLDER, a copy of Mitsuba's documentation gallery:
bench/gallery_efficiency.py, its QUICK_SCENES with --quick); --no-peers (skip Mitsuba 3);
--json PATH (raw results; default beside --out).
Every measurement runs in a subprocess of its own (bench/pathlab_job.py, which measures with
pathlab.bench.series, and pathlab.mitsuba's worker for Mitsuba 3); bench/report.py writes
the report and the plots beside --out. See bench/README.md for what is measured and how.
"""
from __future__ import annotations

import argparse
import datetime as _dt
import json
import subprocess
import sys
import time
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from bench import profile as _profile                                   # noqa: E402
from bench.common import (PEER_VARIANTS, ROOT, SCENE_FILES, THREADS,  # noqa: E402
                          children_cpu_seconds, find_reference, loadavg, machine,
                          machine_busy_seconds, probe, reference_floor, repo_path, run_worker)
from bench.report import evaluate, last, plot, report                   # noqa: E402
from pathlab import mitsuba                                             # noqa: E402
from pathlab.bench import doubling                                      # noqa: E402
from pathlab.common import BatchError                                   # noqa: E402

#: the bare section's (scene, light selection) pairs: those of the efficiency targets
BARE_RUNS = (("cbox", "power"), ("veach_mis", "power"), ("veach_mis", "uniform"))
SECTIONS = ("scenes", "scaling", "threads", "bare", "interactive", "memory", "heavy", "profile", "gallery")


CONFIG = {
    "full": {
        "scenes": {
            "cbox": {"spp": 256, "mitsuba": [4, 16, 64, 256],
                     "pathlab": [("mis", {"estimator": "mis"}), ("nee", {"estimator": "nee"}),
                                 ("bsdf", {"estimator": "bsdf"})]},
            "veach_mis": {"spp": 128, "mitsuba": [4, 16, 64, 128],
                          "pathlab": [("mis", {"estimator": "mis"}),
                                      ("mis, uniform selection", {"estimator": "mis", "light_selection": "uniform"}),
                                      ("nee", {"estimator": "nee"}), ("bsdf", {"estimator": "bsdf"})]},
            "many_lights": {"spp": 128, "mitsuba": [4, 16, 64, 128],
                            "pathlab": [("mis, power selection", {"estimator": "mis", "light_selection": "power"}),
                                        ("mis, uniform selection", {"estimator": "mis", "light_selection": "uniform"}),
                                        ("nee, power selection", {"estimator": "nee", "light_selection": "power"}),
                                        ("nee, uniform selection", {"estimator": "nee", "light_selection": "uniform"})]},
        },
        "resolution": [64, 128, 256, 512, 1024], "resolution_samples": 1 << 21,
        "triangles": [1_000, 10_000, 100_000, 1_000_000], "triangles_spp": 8,
        "lights": [10, 100, 1_000, 10_000], "lights_spp": 8,
        "threads_spp": 32, "threads_order": [1, 2, "2 threads", 1, 2, "2 threads"],
        "bare_spp": 32, "bare_repeats": 2, "interactive_repeats": 15, "memory_size": 2048, "memory_spp": 1, "profile_spp": 16,
        "heavy_schedule": [8, 16], "heavy_repeats": 3, "startup_spp": 16, "profile_heavy_spp": 4,
    },
    "quick": {
        "scenes": {
            "cbox": {"spp": 16, "mitsuba": [4, 16],
                     "pathlab": [("mis", {"estimator": "mis"}), ("nee", {"estimator": "nee"}),
                                 ("bsdf", {"estimator": "bsdf"})]},
            "veach_mis": {"spp": 8, "mitsuba": [8],
                          "pathlab": [("mis", {"estimator": "mis"}),
                                      ("mis, uniform selection", {"estimator": "mis", "light_selection": "uniform"})]},
            "many_lights": {"spp": 8, "mitsuba": [8],
                            "pathlab": [("mis, power selection", {"estimator": "mis", "light_selection": "power"}),
                                        ("mis, uniform selection", {"estimator": "mis", "light_selection": "uniform"})]},
        },
        "resolution": [64, 256], "resolution_samples": 1 << 18,
        "triangles": [1_000, 100_000], "triangles_spp": 2,
        "lights": [10, 10_000], "lights_spp": 2,
        "threads_spp": 4, "threads_order": [1, 2, "2 threads"],
        "bare_spp": 4, "bare_repeats": 1, "interactive_repeats": 5, "memory_size": 2048, "memory_spp": 1, "profile_spp": 2,
        "heavy_schedule": [1, 2], "heavy_repeats": 1, "startup_spp": 2, "profile_heavy_spp": 1,
    },
}

# -- running -----------------------------------------------------------------------------------
class Bench:
    def __init__(self, mode, use_peers, log=print, wait_quiet=0.0, repeat=1, scenes=None,
                 checkpoint=lambda: None, gallery=None):
        self.gallery_folder = gallery      # Mitsuba's documentation gallery (the gallery section)
        self.checkpoint = checkpoint       # called after each scene of the scenes section
        self.wait_quiet = wait_quiet
        self.repeat = max(1, int(repeat))
        self.only_scenes = scenes
        self.mode = mode
        self.cfg = CONFIG[mode]
        self.use_peers = use_peers
        self.log = log
        self.data = {"mode": mode, "loads": []}

    def quiet(self):
        """With --wait-quiet S: before a measurement, wait up to S seconds for the other
        processes to use less than a quarter of a core (probed over 2 s)."""
        if not self.wait_quiet:
            return 0.0
        t0 = time.perf_counter()
        while True:
            b0 = machine_busy_seconds()
            time.sleep(2.0)
            busy = (machine_busy_seconds() - b0) / 2.0
            waited = time.perf_counter() - t0
            if busy < 0.25 or waited >= self.wait_quiet:
                self.data.setdefault("waited_s", []).append(waited)
                return busy

    def job(self, label, run):
        """One measurement: run() in a subprocess, with the load and others' CPU around it."""
        self.quiet()
        speed = probe()
        l0 = loadavg()
        b0, c0 = machine_busy_seconds(), children_cpu_seconds()
        t0 = time.perf_counter()
        r = run()
        dt = time.perf_counter() - t0
        b1, c1 = machine_busy_seconds(), children_cpu_seconds()
        l1 = loadavg()
        self.data["loads"].append(l1[0])
        r["load_before"], r["load_after"] = l0, l1
        # the cores that other processes kept busy while this measurement ran: the machine's
        # busy CPU time minus the worker's own, over the wall time
        others = max(0.0, ((b1 - b0) - (c1 - c0)) / dt) if dt > 0 else float("nan")
        r["other_cores"] = others
        self.data.setdefault("other_cores", []).append(others)
        r["probe_gbps"] = speed
        self.data.setdefault("probe_gbps", []).append(speed)
        status = "error: " + r["error"].strip().splitlines()[-1] if "error" in r else "ok"
        self.log(f"  [{dt:6.1f} s, load {l1[0]:.1f}, others {others:.2f} cores, probe {speed:.1f} GB/s] "
                 f"{label}: {status}")
        return r

    def pathlab(self, job):
        job = dict(job)
        job["settings"] = dict(job.get("settings", {}))
        job["settings"].setdefault("threads", THREADS)
        return self.job(job.get("label", job["kind"]), lambda: run_worker("pathlab_job", job))

    def mitsuba(self, label, variant, name, schedule):
        """Mitsuba 3 on a built-in scene (pathlab.mitsuba): one untimed warm-up render, then
        an independent render at each spp of the schedule, 2 threads."""
        ref = find_reference(name)

        def run():
            try:
                r = mitsuba.render_series(SCENE_FILES[name], variant=variant, seed=1000, seed_step=1,
                                          schedule=schedule, threads=THREADS, warmup_spp=schedule[0],
                                          warmup_seed=10_000, reference=ref[0] if ref else None,
                                          timeout=1800)
            except BatchError as e:
                return {"error": str(e)}
            r["mitsuba"] = r.pop("version")
            if ref is not None:
                r["reference"] = repo_path(ref[2])
                r["reference_floor"] = reference_floor(ref[0], ref[1])
            return r
        return self.job(label, run)

    def scenes(self):
        if self.use_peers and mitsuba.available():
            status = mitsuba.variant_status(PEER_VARIANTS)
        elif self.use_peers:
            status = {v: "not installed (pip install mitsuba)" for v in PEER_VARIANTS}
        else:
            status = {v: "skipped (--no-peers)" for v in PEER_VARIANTS}
        self.data["peers"] = status
        self.data["peer_env"] = mitsuba.environment()
        out = {}
        for name, sc in self.cfg["scenes"].items():
            if self.only_scenes and name not in self.only_scenes:
                continue
            self.log(f"scene {name}")
            runs = []
            ref = find_reference(name)
            refname = name if ref is not None else None
            configs = list(sc["pathlab"])
            # PathLab's first estimator, then the peers, then the rest: the pairs compared
            # most are measured back to back, under the most similar load
            order = [("pathlab", configs[0])] + [("mitsuba", v) for v in PEER_VARIANTS] + \
                    [("pathlab", c) for c in configs[1:]]
            best = {}
            for rep in range(self.repeat):
                for i, (kind, what) in enumerate(order):
                    tag = f" (repeat {rep + 1})" if self.repeat > 1 else ""
                    if kind == "pathlab":
                        label, st = what
                        r = self.pathlab({"kind": "converge", "label": f"{name} PathLab {label}{tag}",
                                          "scene": str(SCENE_FILES[name]), "reference": refname,
                                          "settings": st, "schedule": doubling(sc["spp"]), "seed": 1})
                        run = {"renderer": "PathLab", "label": f"PathLab {label}", "settings": st, "result": r}
                    elif status.get(what) != "ok":
                        if rep:
                            continue
                        run = {"renderer": f"Mitsuba 3 {what}", "label": f"Mitsuba 3 {what}",
                               "result": {"error": status.get(what)}, "missing": True}
                    else:
                        r = self.mitsuba(f"{name} Mitsuba 3 {what}{tag}", what, name, sc["mitsuba"])
                        run = {"renderer": f"Mitsuba 3 {what}", "label": f"Mitsuba 3 {what}", "result": r}
                    # with --repeat, keep the fastest repeat of each run (the least disturbed; the
                    # images are the same, the seeds being fixed) and note every repeat's time
                    fin = last(run)["seconds"] if "error" not in run["result"] and last(run) else None
                    prev, times = best.get(i, (None, []))
                    if fin is not None:
                        times = times + [fin]
                    if prev is None or "error" in prev["result"] or (fin is not None and fin < last(prev)["seconds"]):
                        prev = run
                    best[i] = (prev, times)
            for i in sorted(best):
                run, times = best[i]
                if self.repeat > 1:
                    run["result"]["repeat_seconds"] = times
                runs.append(run)
            out[name] = {"runs": runs, "reference": repo_path(ref[2]) if ref else None, "spp": sc["spp"]}
            self.data["scenes"] = out
            self.checkpoint()
        self.data["scenes"] = out

    def scaling(self):
        c = self.cfg
        cbox = str(SCENE_FILES["cbox"])
        self.log("scaling: resolution")
        res = []
        for n in c["resolution"]:
            spp = max(1, c["resolution_samples"] // (n * n))
            r = self.pathlab({"kind": "cost", "label": f"cbox mis {n}² × {spp} spp", "scene": cbox,
                              "spp": spp, "settings": {"estimator": "mis", "width": n, "height": n}})
            res.append({"size": n, "result": r})
        self.log("scaling: triangles")
        tri = []
        for t in c["triangles"]:
            r = self.pathlab({"kind": "cost", "label": f"cbox + mesh of {t} triangles",
                              "generate": {"kind": "mesh", "triangles": t}, "spp": c["triangles_spp"],
                              "settings": {"estimator": "mis"}})
            tri.append({"triangles": t, "result": r})
        self.log("scaling: lights")
        lights = []
        for n in c["lights"]:
            for sel in ("power", "uniform"):
                r = self.pathlab({"kind": "cost", "label": f"cbox with {n} lamps, {sel} selection",
                                  "generate": {"kind": "lights", "lights": n}, "spp": c["lights_spp"],
                                  "settings": {"estimator": "mis", "light_selection": sel}})
                lights.append({"lights": n, "selection": sel, "result": r})
        self.data["scaling"] = {"resolution": res, "triangles": tri, "lights": lights}

    def threads(self):
        self.log("threads")
        c = self.cfg
        runs = []
        # 1 and 2: this process, and two worker processes (the default); "2 threads": two
        # threads of one process (Render(..., parallel="threads"))
        for t in c["threads_order"]:
            n, parallel = (2, "threads") if t == "2 threads" else (t, "auto")
            label = "2 threads of one process" if t == "2 threads" else f"{t} thread(s)"
            r = self.pathlab({"kind": "cost", "label": f"cbox mis 256², {label}",
                              "scene": str(SCENE_FILES["cbox"]), "spp": c["threads_spp"],
                              "settings": {"estimator": "mis", "threads": n}, "parallel": parallel})
            runs.append({"threads": t, "result": r})
        self.data["threads"] = runs

    def bare(self):
        """bench/bare.py and PathLab's one-thread render, alternating, on the scenes and
        light selections of the targets."""
        self.log("bare")
        c, runs = self.cfg, []
        for scene, selection in BARE_RUNS:
            for _ in range(c["bare_repeats"]):
                for who in ("bare", "PathLab"):
                    if who == "bare":
                        job = {"kind": "bare", "label": f"{scene}, {selection} selection, the bare tracer, one thread",
                               "scene": str(SCENE_FILES[scene]), "spp": c["bare_spp"], "reference": scene,
                               "selection": selection}
                    else:
                        job = {"kind": "cost", "label": f"{scene} mis, {selection} selection, PathLab, one thread",
                               "scene": str(SCENE_FILES[scene]), "spp": c["bare_spp"], "parallel": "auto",
                               "settings": {"estimator": "mis", "threads": 1, "light_selection": selection}}
                    runs.append({"scene": scene, "selection": selection, "who": who, "result": self.pathlab(job)})
        self.data["bare"] = runs

    def interactive(self):
        self.log("interactive")
        self.data["interactive"] = self.pathlab({"kind": "interactive", "label": "cbox mis 256², step(1)",
                                                 "scene": str(SCENE_FILES["cbox"]), "warmup": 2,
                                                 "repeats": self.cfg["interactive_repeats"],
                                                 "settings": {"estimator": "mis"}})

    def memory(self):
        self.log("memory")
        n = self.cfg["memory_size"]
        self.data["memory"] = self.pathlab({"kind": "memory", "label": f"cbox mis {n}²",
                                            "scene": str(SCENE_FILES["cbox"]), "spp": self.cfg["memory_spp"],
                                            "settings": {"estimator": "mis", "width": n, "height": n}})

    def heavy(self):
        """bench/heavy.py: the cairn's load, start-up, render and memory beside Mitsuba 3's,
        the viewer's first frame, and every bench scene's start-up."""
        self.log("heavy")
        from bench import heavy
        self.data["heavy"] = heavy.section(self, self.cfg, SCENE_FILES)

    def gallery(self):
        """bench/gallery_efficiency.py: PathLab against Mitsuba 3 scalar_rgb at equal error on
        the scenes of Mitsuba's documentation gallery (--gallery FOLDER)."""
        from bench import gallery_efficiency
        if not self.use_peers:
            self.data["gallery"] = {"error": "skipped (--no-peers)"}
            return
        self.data["gallery"] = gallery_efficiency.section(self, self.gallery_folder, self.mode == "quick")

    def profile(self):
        self.log("profile")
        if not _profile.available():
            self.data["profile"] = {"error": "py-spy not installed (pip install py-spy)"}
            return
        self.data["profile"] = {}
        for scene in ("cbox", "veach_mis", "cairn"):
            self.quiet()
            l0 = loadavg()
            t0 = time.perf_counter()
            spp = self.cfg["profile_heavy_spp" if scene == "cairn" else "profile_spp"]
            r = _profile.record(spp=spp, threads=1, scene=scene)
            r["load_before"], r["load_after"] = l0, loadavg()
            self.log(f"  [{time.perf_counter() - t0:6.1f} s] py-spy of {scene} mis: {r.get('samples', r.get('error'))}")
            self.data["profile"][scene] = r


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="a smoke run of about two minutes")
    ap.add_argument("--out", default=str(ROOT / "bench" / "RESULTS.md"))
    ap.add_argument("--json", default=None, help="raw results (default: results.json beside --out)")
    ap.add_argument("--only", default=",".join(SECTIONS), help="comma-separated: " + ",".join(SECTIONS))
    ap.add_argument("--no-peers", action="store_true", help="skip Mitsuba 3")
    ap.add_argument("--repeat", type=int, default=1, metavar="N",
                    help="measure every run of the scenes section N times, interleaved, and keep the fastest")
    ap.add_argument("--scenes", default=None, help="comma-separated subset of " + ",".join(SCENE_FILES))
    ap.add_argument("--gallery", default=None, metavar="FOLDER",
                    help="Mitsuba's documentation gallery (docs/scenes/*.xml, IN.txt) for the gallery "
                         "section; without it the section is left out")
    ap.add_argument("--wait-quiet", type=float, default=0.0, metavar="S",
                    help="before each measurement wait up to S seconds for other processes to "
                         "use less than a quarter of a core")
    a = ap.parse_args(argv)
    only = [s.strip() for s in a.only.split(",") if s.strip()]
    bad = [s for s in only if s not in SECTIONS]
    if bad:
        ap.error(f"unknown section(s) {', '.join(bad)}")
    out = Path(a.out).resolve()
    out.parent.mkdir(parents=True, exist_ok=True)
    jpath = Path(a.json) if a.json else out.parent / "results.json"
    todo = [s for s in SECTIONS if s in only and (s != "gallery" or a.gallery)]
    if "gallery" in only and not a.gallery and a.only != ",".join(SECTIONS):
        ap.error("the gallery section needs --gallery FOLDER")

    def write(remaining):
        """The report so far (after every section and every scene): an interrupted run keeps
        what it measured and says which sections it did not reach."""
        d["not_measured"] = remaining
        d["duration_s"] = time.perf_counter() - t0
        d["load_end"] = loadavg()
        plots = plot(d, out.parent)
        out.write_text(report(d, plots) + "\n")
        jpath.write_text(json.dumps(d, indent=1, default=str) + "\n")
        return plots

    b = Bench("quick" if a.quick else "full", not a.no_peers, wait_quiet=a.wait_quiet, repeat=a.repeat,
              scenes=[x.strip() for x in a.scenes.split(",")] if a.scenes else None,
              checkpoint=lambda: write(todo[todo.index("scenes"):]), gallery=a.gallery)
    d = b.data
    d["command"] = "python bench/run.py " + " ".join(argv if argv is not None else sys.argv[1:])
    d["date"] = _dt.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")
    d["machine"] = machine()
    try:
        d["commit"] = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                                     text=True).stdout.strip() or "?"
    except OSError:
        d["commit"] = "?"
    d["load_start"] = loadavg()
    d["repeat"] = b.repeat
    t0 = time.perf_counter()
    plots = {}
    for i, s in enumerate(todo):
        getattr(b, s)()
        plots = write(todo[i + 1:])
    print(f"wrote {out}, {jpath}" + "".join(f", {out.parent / p}" for p in plots.values()))
    for name, text, ok in evaluate(d):
        print(f"  {'met' if ok else ('NOT MET' if ok is False else 'n/a'):8s} {name}: {text}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
