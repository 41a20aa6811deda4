"""The benchmark's report: the targets, the tables of RESULTS.md and the plots, from the
raw results that bench/run.py gathers (results.json)."""
from __future__ import annotations

import math
import os
from pathlib import Path

from bench import gallery_efficiency, heavy
from bench.common import PEER_VARIANTS, ROOT, THREADS, find_reference
from pathlab.bench import efficiency


# -- efficiency ------------------------------------------------------------------------------
def last(run):
    pts = run["result"].get("points") or []
    return pts[-1] if pts else None


def point_efficiency(point, cpu=False):
    """pathlab.bench.efficiency of a point, on wall or CPU seconds (None without relMSE)."""
    if not point or not point.get("relmse"):
        return None
    return efficiency(point["relmse"], point["cpu_seconds"] if cpu else point["seconds"])


def relmse_at(points, T):
    """relMSE at time T, interpolated log-log between the (seconds, relMSE) points; outside
    their range extrapolated from the nearest one with relMSE ∝ 1/seconds."""
    pts = sorted((p["seconds"], p["relmse"]) for p in points if p.get("relmse"))
    if not pts:
        return None
    if T <= pts[0][0]:
        return pts[0][1] * pts[0][0] / T
    if T >= pts[-1][0]:
        return pts[-1][1] * pts[-1][0] / T
    for (t0, e0), (t1, e1) in zip(pts, pts[1:]):
        if t0 <= T <= t1:
            a = (math.log(T) - math.log(t0)) / (math.log(t1) - math.log(t0)) if t1 > t0 else 0
            return math.exp(math.log(e0) + a * (math.log(e1) - math.log(e0)))
    return None


# -- reporting ---------------------------------------------------------------------------------
def g(x, digits=3):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    if isinstance(x, int):
        return f"{x:,}"
    if x == 0:
        return "0"
    a = abs(x)
    if a >= 1e5 or a < 1e-3:
        return f"{x:.{digits - 1}e}"
    return f"{x:.{max(0, digits - 1 - int(math.floor(math.log10(a))))}f}"


def mega(x):
    return "–" if x is None else f"{x / 1e6:.2f} M"


def run_share(res):
    """Embree run() alone over wall × threads: measured only where run() ran in the bench's
    own process (one thread, or threads), not in render worker processes."""
    x = res.get("embree_run_share")
    return "– (in worker processes)" if x is None else f"{100 * x:.0f} %"


def probe_text(res):
    """The machine probe before a measurement (GB/s), or – where the results predate it."""
    return f"{res['probe_gbps']:.1f}" if "probe_gbps" in res else "–"


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def peer_runs(runs):
    return {r["renderer"].split()[-1]: r for r in runs if r["renderer"].startswith("Mitsuba") and not r.get("missing")
            and "error" not in r["result"]}


def busy(data):
    """Other processes kept more than a quarter of a core busy during some measurement."""
    return max(data.get("other_cores", []), default=0) > 0.25


def evaluate(data):
    """The targets of the issue: (name, measured text, met?)."""
    T = []
    sc = data.get("scenes", {})

    def eff_of(scene, label):
        for r in sc.get(scene, {}).get("runs", []):
            if r["label"] == label and "error" not in r["result"]:
                return point_efficiency(last(r)), r
        return None, None

    e_mis, mis_run = eff_of("cbox", "PathLab mis")
    for v, need in (("scalar_rgb", 1.5), ("llvm_ad_rgb", 0.5)) if "cbox" in sc else ():
        e_p, _ = eff_of("cbox", f"Mitsuba 3 {v}")
        status = data.get("peers", {}).get(v, "?")
        if e_mis and e_p:
            x = e_mis / e_p
            T.append((f"Cornell box mis efficiency ≥ {need}× Mitsuba 3 {v}", f"{x:.2f}×", x >= need))
        else:
            T.append((f"Cornell box mis efficiency ≥ {need}× Mitsuba 3 {v}", status if status != "ok" else "–", None))
    if mis_run:
        res = mis_run["result"]
        T.append(("≥ 50 % of render time inside Embree calls (Render.stats['embree_share'], Cornell box mis, 2 threads)",
                  f"{100 * res['embree_share']:.0f} % (of wall × threads: {100 * res['embree_thread_share']:.0f} %; "
                  f"Embree run() alone: {run_share(res)})", res["embree_share"] >= 0.5))
    for label, what in (("PathLab mis", "power"), ("PathLab mis, uniform selection", "uniform")):
        e_v, run = eff_of("veach_mis", label)
        if run is None:
            continue
        res = run["result"]
        T.append((f"Veach plates mis ({what} selection): ≥ 40 % of render time inside Embree calls",
                  f"{100 * res['embree_share']:.0f} %", res["embree_share"] >= 0.4))
        for v, need in (("scalar_rgb", 0.8), ("llvm_ad_rgb", 0.25)):
            e_p, _ = eff_of("veach_mis", f"Mitsuba 3 {v}")
            name = f"Veach plates mis ({what} selection) efficiency ≥ {need}× Mitsuba 3 {v}"
            if e_v and e_p:
                T.append((name, f"{e_v / e_p:.2f}×", e_v / e_p >= need))
            else:
                status = data.get("peers", {}).get(v, "?")
                T.append((name, status if status != "ok" else "–", None))
    th = data.get("threads")
    if th:
        best = {}
        for r in th:
            if "error" not in r["result"]:
                best[r["threads"]] = min(best.get(r["threads"], 1e9), r["result"]["seconds"])
        if 1 in best and 2 in best:
            x = best[1] / best[2]
            # (warm: each timed render follows a warm-up render of its own; the target, start-up
            # included, is the heavy section's: heavy.targets)
            T.append(("(information) two worker processes against one thread, warm (after a warm-up render)",
                      f"{x:.2f}×", None))
            if "2 threads" in best:
                T.append(("(information) two worker processes against two threads of one process",
                          f"{best['2 threads'] / best[2]:.2f}× faster", None))
            one = [r["result"] for r in th if r["threads"] == 1 and "error" not in r["result"]]
            if one:
                T.append(("≥ 50 % of wall time inside Embree, one thread (where the share is of wall time)",
                          f"{100 * one[0]['embree_share']:.0f} % (Embree run() alone: "
                          f"{run_share(one[0])})", one[0]["embree_share"] >= 0.5))
    T.extend(bare_targets(data, lambda scene, label: eff_of(scene, label)[0]))
    T.extend(heavy.targets(data))
    T.extend(gallery_efficiency.targets(data))
    for est in ("mis", "nee"):
        ep, _ = eff_of("many_lights", f"PathLab {est}, power selection")
        eu, _ = eff_of("many_lights", f"PathLab {est}, uniform selection")
        if ep and eu:
            T.append((f"many lights: power selection ≥ 3× the efficiency of uniform ({est})", f"{ep / eu:.2f}×",
                      ep / eu >= 3))
    ml = sc.get("many_lights", {}).get("runs", [])
    pl = next((r for r in ml if r["label"] == "PathLab mis, power selection" and "error" not in r["result"]), None)
    llvm = peer_runs(ml).get("llvm_ad_rgb")
    if pl and llvm and last(pl).get("relmse") and last(llvm).get("relmse"):
        Tc = min(last(pl)["seconds"], last(llvm)["seconds"])
        a, b = relmse_at(pl["result"]["points"], Tc), relmse_at(llvm["result"]["points"], Tc)
        T.append(("many lights: at equal time a lower error than Mitsuba 3 llvm_ad_rgb",
                  f"at {Tc:.1f} s: relMSE {g(a)} vs {g(b)} ({b / a:.2f}× lower)", a < b))
    elif sc.get("many_lights"):
        T.append(("many lights: at equal time a lower error than Mitsuba 3 llvm_ad_rgb",
                  data.get("peers", {}).get("llvm_ad_rgb", "no reference") if not llvm else "no reference", None))
    lights = data.get("scaling", {}).get("lights", [])
    pw = {r["lights"]: r["result"] for r in lights if r["selection"] == "power" and "error" not in r["result"]}
    if len(pw) > 1:
        lo, hi = min(pw), max(pw)
        x = pw[hi]["seconds"] / pw[lo]["seconds"]
        xc = pw[hi]["cpu_seconds"] / pw[lo]["cpu_seconds"]
        judged = xc if busy(data) else x
        T.append((f"light selection O(1): {hi:,} lights cost about what {lo} do (≤ 1.25×)",
                  f"{x:.2f}× the wall time, {xc:.2f}× the CPU time per spp"
                  + (" (judged on CPU time: the machine was busy)" if busy(data) else ""), judged <= 1.25))
    it = data.get("interactive")
    if it and "error" not in it:
        T.append(("interactive: 256² one-spp pass of the Cornell box ≤ 80 ms (median)",
                  f"{1000 * it['median']:.0f} ms (min {1000 * it['min']:.0f} ms)", it["median"] <= 0.080))
    mem = data.get("memory")
    if mem and "error" not in mem:
        T.append((f"memory: a {mem['width']}² render under 2 GB peak RSS",
                  f"{mem['peak_rss_mb']:.0f} MiB (before the render: {mem['rss_before_render_mb']:.0f} MiB)",
                  mem["peak_rss_mb"] < 2048))
    return T


def bare_best(data):
    """(scene, selection) → {"bare": fastest run, "PathLab": fastest run} of the bare section."""
    best = {}
    for x in data.get("bare", []):
        r = x["result"]
        slot = best.setdefault((x["scene"], x["selection"]), {})
        if "error" not in r and (x["who"] not in slot or r["seconds"] < slot[x["who"]]["seconds"]):
            slot[x["who"]] = r
    return best


#: the issue's Embree share of a render's time at least, by scene (the box, the plates)
FLOOR_EMBREE_SHARE = {"cbox": 0.5, "veach_mis": 0.4}


def bare_targets(data, peer_efficiency):
    """What the bare tracer tells of the targets, per scene and selection: its Embree share,
    PathLab's time per sample over its own, and its efficiency on two threads (twice one
    thread's) against Mitsuba 3's (peer_efficiency(scene, variant) → efficiency or None)."""
    T = []
    for (scene, selection), runs in bare_best(data).items():
        bare, pl = runs.get("bare"), runs.get("PathLab")
        if bare is None:
            continue
        parts = [f"Embree {100 * bare['embree_run_share']:.0f} % (all ray queries {100 * bare['embree_share']:.0f} %)"]
        if pl is not None:
            ratio = bare["samples_per_second"] / pl["samples_per_second"]
            parts.append(f"PathLab one thread {ratio:.2f}× its time per sample")
            T.append((f"floor: PathLab's time per sample ≤ 1.10× the bare tracer's ({scene} mis, {selection} "
                      "selection, one thread, alternated)", f"{ratio:.2f}×", ratio <= 1.10))
            share = FLOOR_EMBREE_SHARE.get(scene)
            if share is not None:
                T.append((f"floor: Embree share of PathLab's render ≥ {100 * share:.0f} % ({scene} mis, {selection} "
                          "selection, one thread, the run beside the bare tracer's)",
                          f"{100 * pl['embree_share']:.0f} %", pl["embree_share"] >= share))
        for v in ("scalar_rgb", "llvm_ad_rgb"):
            e = peer_efficiency(scene, f"Mitsuba 3 {v}")
            if e and bare.get("relmse"):
                parts.append(f"on two threads {2 / (bare['relmse'] * bare['seconds']) / e:.2f}× the efficiency of {v}")
        T.append((f"(information) the bare tracer (bench/bare.py), {scene} mis, {selection} selection",
                  "; ".join(parts), None))
    return T


def report(data, plots):
    L = []
    m = data["machine"]
    loads = data["loads"]
    L.append("# PathLab benchmark results\n")
    L.append(f"- date: {data['date']} ({data['duration_s'] / 60:.1f} minutes), mode: **{data['mode']}**")
    if data.get("not_measured"):
        L.append(f"- **incomplete run**: stopped before {', '.join(data['not_measured'])}")
    L.append(f"- command: `{data['command']}` (commit {data['commit']})")
    L.append(f"- machine: {m['nproc']} cores (affinity {m['affinity']}), {m['cpu']}, {m['memory_gb']} GB memory, "
             f"Linux {m['kernel']}")
    L.append("- software: " + ", ".join(f"{k} {v}" for k, v in m["versions"].items()))
    L.append(f"- load average (1 min): {data['load_start'][0]:.2f} at the start, {data['load_end'][0]:.2f} at the end, "
             f"{min(loads, default=0):.2f}–{max(loads, default=0):.2f} after the measurements "
             f"(per measurement in bench/results.json)")
    oc = data.get("other_cores", [])
    if oc:
        L.append(f"- CPU used by other processes during each measurement (machine busy time from /proc/stat "
                 f"minus the worker's own CPU time, over the wall time): median {sorted(oc)[len(oc) // 2]:.2f}, "
                 f"max {max(oc):.2f} cores of {m['nproc']} (column \"others' cores\")")
    pg = data.get("probe_gbps", [])
    if pg:
        L.append(f"- machine probe before each measurement (a numpy multiply streaming over 64 MB, bench/common.py "
                 f"probe): median {sorted(pg)[len(pg) // 2]:.1f} GB/s, {min(pg):.1f}–{max(pg):.1f} (column \"probe "
                 f"GB/s\")" + (f"; **the machine's speed for numpy changed by {max(pg) / min(pg):.2f}× during the "
                                "run**: compare measurements taken at similar probes, and read ratios between "
                                "sections with care" if max(pg) > 1.25 * min(pg) else ""))
    if busy(data):
        L.append("- **the machine was busy** (other processes used more than a quarter of a core during some "
                 "measurements): absolute times are inflated there; the ratios of measurements taken back to back "
                 "are what this run can tell, and CPU-second figures are given beside the wall-time ones.")
    if data.get("waited_s"):
        w = data["waited_s"]
        L.append(f"- run with --wait-quiet: waited {sum(w):.0f} s in all for quiet moments before measurements "
                 f"(longest {max(w):.0f} s)")
    if data.get("repeat", 1) > 1:
        L.append(f"- --repeat {data['repeat']}: every run of the error-against-time tables was measured "
                 f"{data['repeat']} times, interleaved; the fastest is shown (all final times in results.json, "
                 "`repeat_seconds`)")
    L.append(f"- PathLab and Mitsuba 3 both use {THREADS} threads; every measurement runs in a fresh process.\n")

    L.append("## Targets\n")
    rows = [(name, text, "met" if ok else ("**not met**" if ok is False else "n/a")) for name, text, ok in evaluate(data)]
    L.append(table(["target", "measured", ""], rows))
    L.append("")

    if "scenes" in data:
        L.append("## Error against time\n")
        L.append("Efficiency = 1 / (relMSE × seconds) at the largest spp of each run (PathLab renders "
                 "progressively and is timed cumulatively; Mitsuba 3 renders each spp anew and is timed "
                 "per render, after an untimed warm-up render). relMSE = mean((x − r)² / (r² + 0.01)). "
                 "'floor' is the part of relMSE that the reference's own noise contributes "
                 "(mean of se_ref² / (r² + 0.01)); 'relMSE − floor' estimates the error against the true image. "
                 "The ratios compare each run with each Mitsuba 3 variant on the same scene at the same spp.\n")
        peers = data.get("peers", {})
        L.append("Peers: " + "; ".join(f"Mitsuba 3 {v}: {s}" for v, s in peers.items()) +
                 (f" (DRJIT_LIBLLVM_PATH={data['peer_env'].get('DRJIT_LIBLLVM_PATH')})" if data.get("peer_env") else "") + "\n")
        if "convergence" in plots:
            L.append(f"![relMSE against seconds]({plots['convergence']})\n")
        for name, s in data["scenes"].items():
            runs = s["runs"]
            pr = peer_runs(runs)
            ref = s["reference"]
            floor = next((r["result"].get("reference_floor") for r in runs if "reference_floor" in r["result"]), None)
            first = next((r["result"] for r in runs if "width" in r["result"]), {})
            L.append(f"### {name} ({first.get('width', '?')}×{first.get('height', '?')}, reference "
                     f"`{(os.path.relpath(ref, ROOT) if os.path.isabs(ref) else ref) if ref else 'none'}`, floor {g(floor)})\n")
            if ref:
                rimg = find_reference(name)[0]
                L.append("Reference image mean RGB: " + ", ".join(f"{c:.4f}" for c in rimg.reshape(-1, 3).mean(0)) + "\n")
            rows = []
            for r in runs:
                res = r["result"]
                if "error" in res:
                    rows.append([r["label"], "–", "–", "–", "–", "–", "–", "–", "–", "–", "–", "–",
                                 (res["error"] or "").strip().splitlines()[-1][:80] if res.get("error") else "–",
                                 probe_text(res)])
                    continue
                p = last(r)
                e, ec = point_efficiency(p), point_efficiency(p, cpu=True)
                ratios = []
                for v in PEER_VARIANTS:
                    q = pr.get(v)
                    ep = point_efficiency(last(q)) if q else None
                    ratios.append(f"{e / ep:.2f}×" if e and ep and q is not r else "–")
                sps = res.get("samples_per_second") or p.get("samples_per_second")
                rows.append([r["label"], p["spp"], g(p["seconds"]), mega(sps), g(p.get("relmse")),
                             g(p["relmse"] - floor) if p.get("relmse") and floor is not None else "–",
                             g(e), g(ec), *ratios, f"{res.get('peak_rss_mb', 0):.0f}",
                             ", ".join(f"{c:.4f}" for c in res.get("mean_rgb", [])),
                             f"{res.get('other_cores', float('nan')):.2f}", probe_text(res)])
            L.append(table(["run", "spp", "seconds", "samples/s", "relMSE", "relMSE − floor", "efficiency",
                            "efficiency (CPU s)", "vs scalar_rgb", "vs llvm_ad_rgb", "peak RSS MiB",
                            "image mean RGB", "others' cores", "probe GB/s"], rows))
            L.append("")
            rows = []
            for r in runs:
                res = r["result"]
                if r["renderer"] != "PathLab" or "error" in res:
                    continue
                rps = res["rays_per_second"]
                er = res.get("embree_run_rays_per_second", {})
                rows.append([r["label"], mega(rps.get("camera")), mega(rps.get("extension")), mega(rps.get("shadow")),
                             mega(rps.get("total")), g(res["rays_per_sample"]),
                             f"{100 * res['embree_share']:.0f} %", f"{100 * res['embree_thread_share']:.0f} %",
                             run_share(res),
                             f"{mega(er.get('INTERSECT'))} / {mega(er.get('OCCLUDED'))}",
                             mega(res["samples_per_second"] / res["embree_run_share"]) if res.get("embree_run_share") else "–"])
            if rows:
                L.append(table(["PathLab run", "camera rays/s", "extension rays/s", "shadow rays/s", "all rays/s",
                                "rays/sample", "embree_share", "Embree / (wall × threads)", "Embree run() / (wall × threads)",
                                "Embree rays/s in run(): intersect / occluded (per thread)",
                                "samples/s if only Embree run() took time"], rows))
                L.append("")
            # equal-time comparison with every peer
            rows = []
            for r in runs:
                if r["renderer"] != "PathLab" or "error" in r["result"] or not last(r).get("relmse"):
                    continue
                for v, q in pr.items():
                    if not last(q).get("relmse"):
                        continue
                    Tc = min(last(r)["seconds"], last(q)["seconds"])
                    a, b = relmse_at(r["result"]["points"], Tc), relmse_at(q["result"]["points"], Tc)
                    rows.append([r["label"], f"Mitsuba 3 {v}", g(Tc), g(a), g(b), f"{b / a:.2f}×"])
            if rows:
                L.append("Equal time (relMSE interpolated log-log at the shorter of the two final times):\n")
                L.append(table(["PathLab run", "peer", "seconds", "PathLab relMSE", "peer relMSE",
                                "peer / PathLab"], rows))
                L.append("")

    if "scaling" in data:
        S = data["scaling"]
        L.append("## Scaling (Cornell box, mis, 2 threads)\n")
        if "scaling" in plots:
            L.append(f"![cost against resolution, triangles and lights]({plots['scaling']})\n")
        rows = []
        for x in S["resolution"]:
            r = x["result"]
            if "error" in r:
                rows.append([f"{x['size']}²", "error", "", "", "", ""])
                continue
            rows.append([f"{x['size']}²", r["spp"], g(r["seconds"]), mega(r["samples_per_second"]),
                         g(1e9 / r["samples_per_second"]), g(1e9 * r["cpu_seconds"] / r["samples"]),
                         f"{100 * r['embree_thread_share']:.0f} %", f"{r['peak_rss_mb']:.0f}"])
        L.append("Resolution (about the same number of samples at every size):\n")
        L.append(table(["image", "spp", "seconds", "samples/s", "ns per sample", "CPU ns per sample",
                        "Embree / (wall × threads)", "peak RSS MiB"], rows))
        L.append("")
        rows = []
        for x in S["triangles"]:
            r = x["result"]
            if "error" in r:
                rows.append([g(x["triangles"]), "error", "", "", "", "", ""])
                continue
            er = r.get("embree_run_rays_per_second", {})
            rows.append([f"{r['n_triangles']:,}", g(r["build_seconds"]), g(r["seconds"] / r["spp"]),
                         g(r["cpu_seconds"] / r["spp"]), mega(r["samples_per_second"]),
                         f"{100 * r['embree_thread_share']:.0f} %",
                         f"{mega(er.get('INTERSECT'))} / {mega(er.get('OCCLUDED'))}", f"{r['peak_rss_mb']:.0f}"])
        L.append("Triangles (a displaced sphere with smooth normals added to the box; 256²):\n")
        L.append(table(["triangles", "scene build s (compile + BVH)", "seconds per spp", "CPU s per spp", "samples/s",
                        "Embree / (wall × threads)", "Embree rays/s: intersect / occluded", "peak RSS MiB"], rows))
        L.append("")
        rows = []
        for x in S["lights"]:
            r = x["result"]
            if "error" in r:
                rows.append([g(x["lights"]), x["selection"], "error", "", "", ""])
                continue
            rows.append([f"{x['lights']:,}", x["selection"], f"{r['n_lights']:,}", g(r["build_seconds"]),
                         g(r["seconds"] / r["spp"]), g(r["cpu_seconds"] / r["spp"]), mega(r["samples_per_second"]),
                         f"{100 * r['embree_thread_share']:.0f} %"])
        L.append("Lights (the box's light replaced by a grid of N small square lamps of equal total power; 256²):\n")
        L.append(table(["lamps", "selection", "light primitives", "scene build s", "seconds per spp", "CPU s per spp",
                        "samples/s", "Embree / (wall × threads)"], rows))
        L.append("")
    if "threads" in data:
        rows = []
        for x in data["threads"]:
            r = x["result"]
            if "error" in r:
                continue
            rows.append([x["threads"], r["spp"], g(r["seconds"]), g(r["cpu_seconds"]), mega(r["samples_per_second"]),
                         f"{100 * r['embree_share']:.0f} %", run_share(r),
                         f"{r.get('other_cores', float('nan')):.2f}", probe_text(r)])
        L.append("Threads (Cornell box mis 256², alternating; 1: this process, 2: two worker processes, the "
                 "default; '2 threads': two threads of one process; the best of each is used for the ratios):\n")
        L.append(table(["threads", "spp", "seconds", "CPU seconds", "samples/s", "embree_share",
                        "Embree run() / (wall × threads)", "others' cores", "probe GB/s"], rows))
        L.append("")
    best = bare_best(data)
    if best:
        L.append("## The bare tracer\n")
        L.append("bench/bare.py runs the estimator (mis, balance heuristic, the light selection shown, Russian "
                 "roulette) in the fewest numpy steps: float32, only these scenes' materials and lights, numpy's "
                 "random generator, no film. Alternating with PathLab's one-thread render of the same scene and "
                 "selection, the fastest of each; 'ray queries' adds the bare tracer's numpy sphere tests to "
                 "Embree, as PathLab's embree_share counts its own:\n")
        rows = []
        for (scene, selection), runs in best.items():
            for who in ("bare", "PathLab"):
                r = runs.get(who)
                if r is None:
                    continue
                bare = who == "bare"
                rows.append([scene, selection, "the bare tracer" if bare else "PathLab, one thread", r["spp"],
                             g(r["seconds"]), mega(r["samples_per_second"]),
                             run_share(r),
                             f"{100 * r['embree_share']:.0f} %",
                             g(r["relmse"]) if bare and r.get("relmse") else "–",
                             ", ".join(f"{100 * v:+.2f} %" for v in r.get("mean_difference", [])) or "–",
                             probe_text(r)])
        L.append(table(["scene", "selection", "run", "spp", "seconds", "samples/s", "Embree run()",
                        "ray queries (embree_share)", "relMSE", "masked mean vs reference", "probe GB/s"], rows))
        L.append("")
    if "interactive" in data and "error" not in data["interactive"]:
        it = data["interactive"]
        L.append("## Interactive pass\n")
        L.append(f"Cornell box 256², mis, {it['threads']} threads, Render.step(1) after two warm-up passes: median "
                 f"{1000 * it['median']:.0f} ms, min {1000 * it['min']:.0f} ms, all: "
                 + ", ".join(f"{1000 * t:.0f}" for t in it["step_seconds"]) + " ms.\n")
    if "memory" in data and "error" not in data["memory"]:
        mm = data["memory"]
        L.append("## Memory\n")
        L.append(f"Cornell box {mm['width']}×{mm['height']}, mis, {mm['spp']} spp, {mm['threads']} threads, in a "
                 f"subprocess: peak RSS (VmHWM) {mm['peak_rss_mb']:.0f} MiB; {mm['rss_before_render_mb']:.0f} MiB "
                 f"after loading the scene, before the render; render {mm['render_seconds']:.1f} s.\n")
    L.extend(heavy.report_lines(data))
    L.extend(gallery_efficiency.report_lines(data))
    profiles = data.get("profile") or {}
    if "samples" in profiles or "error" in profiles:        # one profile (the Cornell box)
        profiles = {"cbox": profiles}
    if profiles:
        L.append("## Profile\n")
    for scene, pf in profiles.items():
        L.append(f"### {scene}\n")
        if "error" in pf:
            L.append(f"not measured: {pf['error']}\n")
        else:
            L.append(f"py-spy at 200 Hz of `python -m bench.pathlab_job` ({scene} mis at its own resolution, "
                     f"{pf['job']['spp']} spp, one thread), {pf['samples']} samples inside Render.step "
                     f"(load {pf['load_after'][0]:.1f}). Self time is where the samples' innermost Python frame "
                     f"was: a line that calls into numpy or Embree counts that call.\n")
            L.append(table(["inclusive: phase", "share"], [(k, f"{100 * v:.1f} %") for k, v in pf["inclusive_phases"]]))
            L.append("")
            L.append(table(["self: renderer line (numpy's Python wrappers charged to the caller)", "share"],
                           [(f"`{k}`", f"{100 * v:.1f} %") for k, v in pf["self_by_renderer_line"][:15]]))
            L.append("")
    L.append("## How to read this\n")
    L.append("See bench/README.md: what each figure is, how the references were made, and how to "
             "reproduce a single measurement.\n")
    return "\n".join(L)


def plot(data, outdir: Path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except Exception:
        return {}
    plots = {}
    sc = data.get("scenes")
    if sc:
        fig, axes = plt.subplots(1, len(sc), figsize=(5.2 * len(sc), 4.4), squeeze=False)
        for ax, (name, s) in zip(axes[0], sc.items()):
            floor = None
            for r in s["runs"]:
                res = r["result"]
                pts = [p for p in res.get("points", []) if p.get("relmse")]
                floor = res.get("reference_floor", floor)
                if not pts:
                    continue
                style = "-o" if r["renderer"] == "PathLab" else "--s"
                ax.loglog([p["seconds"] for p in pts], [p["relmse"] for p in pts], style, ms=3, label=r["label"])
            if floor:
                ax.axhline(floor, color="gray", lw=0.8, ls=":", label="reference floor")
            if not ax.lines:
                ax.text(0.5, 0.5, "no reference", ha="center", transform=ax.transAxes)
            ax.set_title(name)
            ax.set_xlabel("seconds")
            ax.set_ylabel("relMSE")
            ax.grid(True, which="both", alpha=0.3)
            if ax.lines:
                ax.legend(fontsize=7)
        fig.tight_layout()
        p = outdir / "convergence.png"
        fig.savefig(p, dpi=110)
        plt.close(fig)
        plots["convergence"] = p.name
    S = data.get("scaling")
    if S:
        fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
        ok = lambda xs: [x for x in xs if "error" not in x["result"]]

        def cost(ax, xs, key, label=""):
            ax.semilogx(xs, [1e9 / r["samples_per_second"] for r in key], "-o", label=f"{label}wall".strip())
            ax.semilogx(xs, [1e9 * r["cpu_seconds"] / r["samples"] for r in key], "--s", ms=4,
                        label=f"{label}CPU (both threads)".strip())
            ax.set_ylabel("ns per sample")
            ax.grid(True, which="both", alpha=0.3)

        res = ok(S["resolution"])
        if res:
            cost(axes[0], [x["size"] ** 2 for x in res], [x["result"] for x in res])
            axes[0].set_xlabel("pixels")
            axes[0].set_title("resolution")
            axes[0].legend(fontsize=8)
        tri = ok(S["triangles"])
        if tri:
            ax = axes[1]
            xs = [x["result"]["n_triangles"] for x in tri]
            cost(ax, xs, [x["result"] for x in tri])
            ax2 = ax.twinx()
            ax2.loglog(xs, [x["result"]["build_seconds"] for x in tri], ":^", color="gray", label="scene build")
            ax2.set_ylabel("scene build seconds (compile + BVH)")
            ax.set_xlabel("triangles")
            ax.set_title("triangles")
            h1, l1 = ax.get_legend_handles_labels()
            h2, l2 = ax2.get_legend_handles_labels()
            ax.legend(h1 + h2, l1 + l2, fontsize=8, loc="upper left")
        li = ok(S["lights"])
        if li:
            ax = axes[2]
            for sel in ("power", "uniform"):
                xs = [x for x in li if x["selection"] == sel]
                cost(ax, [x["lights"] for x in xs], [x["result"] for x in xs], f"{sel} selection, ")
            ax.set_xlabel("lamps")
            ax.set_title("lights")
            ax.legend(fontsize=8)
        for ax in axes:
            if ax.lines:
                ax.set_ylim(bottom=0, top=1.15 * max(max(l.get_ydata()) for l in ax.lines))
        fig.tight_layout()
        p = outdir / "scaling.png"
        fig.savefig(p, dpi=110)
        plt.close(fig)
        plots["scaling"] = p.name
    return plots
