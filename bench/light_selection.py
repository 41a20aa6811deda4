"""Light selection: uniform, by power, by importance at the shading point (the light tree).

For the Veach plates and the many-lights room, renders MIS with each selection at the same
spp and seeds, in one run, interleaved (each round renders the three selections in turn, so
that a change in the machine's load falls on all three alike), and reports relMSE against
the reference, the CPU seconds of the render (one render thread: the figure a shared machine
disturbs least), the efficiency 1 / (relMSE × seconds), and the efficiency ratios. Also the
cost of one selection among 10,000 lights. Writes bench/light_selection.md and
bench/light_selection.png.

    python3 bench/light_selection.py [--rounds 3] [--quick]
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from pathlab import resources
from renderer import Render, Settings, load_scene
from renderer.lights import WALK_DEPTH
from renderer.lights.selection import AliasTable
from renderer.lights.tree import LightBounds, LightTree
from renderer.metrics import relmse

BENCH = Path(__file__).resolve().parent
SELECTIONS = ("uniform", "power", "tree")
# scene -> (box-filter factor of the reference, spp of each render)
SCENES = {"veach_mis": (2, 32), "many_lights": (2, 16)}
# the selections the tree should beat in efficiency, per scene
TARGETS = {"veach_mis": ("uniform", "power"), "many_lights": ("power",)}


def downsample(a, k):
    h, w = a.shape[0] // k, a.shape[1] // k
    return a.reshape(h, k, w, k, 3).mean(axis=(1, 3))


def measure(name, rounds, spp_scale):
    """{selection: {relmse, cpu_seconds, wall_seconds, efficiency}} of one scene."""
    k, spp = SCENES[name]
    spp = max(1, int(spp * spp_scale))
    scene = load_scene(resources.builtin_scene(name))
    ref = downsample(np.load(resources.reference(name)), k)
    h, w = ref.shape[:2]
    runs = {sel: [] for sel in SELECTIONS}
    for r in range(rounds):
        for sel in SELECTIONS[r % 3:] + SELECTIONS[:r % 3]:
            st = Settings(estimator="mis", light_selection=sel, seed=100 + r, width=w, height=h,
                          threads=1)
            with Render(scene, st) as render:
                c0, t0 = time.process_time(), time.perf_counter()
                render.step(spp)
                cpu, wall = time.process_time() - c0, time.perf_counter() - t0
                runs[sel].append((relmse(render.mean(), ref), cpu, wall))
    out = {}
    for sel, rs in runs.items():
        e, cpu, wall = (float(np.mean(x)) for x in zip(*rs))
        out[sel] = {"relmse": e, "cpu_seconds": cpu, "wall_seconds": wall,
                    "efficiency": 1 / (e * cpu), "spp": spp, "size": f"{w}x{h}",
                    "round_efficiency": [1 / (x[0] * x[1]) for x in rs]}
    return out


def selection_cost(n=10_000, count=65_536, seed=1):
    """Seconds per sample of picking one light among n: the alias table and the tree."""
    g = np.random.default_rng(seed)
    lo = g.uniform(-5, 5, (3, n))
    w = g.normal(size=(3, n))
    bounds = LightBounds(lo, lo + 0.1, 10.0 ** g.uniform(0, 3, n), w / np.linalg.norm(w, axis=0),
                         np.ones(n), np.zeros(n))
    tree, table = LightTree(bounds), AliasTable(bounds.phi)
    p = g.uniform(-6, 6, (3, count)).astype(np.float32)
    u = g.random((2, count))
    runs = {"alias table": lambda: table.sample(u[0], u[1]), "light tree": lambda: tree.sample(p, u[0])}
    times = {label: [] for label in runs}
    for _ in range(7):                 # interleaved, CPU seconds: what a shared machine disturbs least
        for label, run in runs.items():
            t0 = time.process_time()
            run()
            times[label].append(time.process_time() - t0)
    return {label: min(t) / count for label, t in times.items()}, tree.depth


def figure(results, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(results), figsize=(4.2 * len(results), 3.2))
    for ax, (name, res) in zip(np.atleast_1d(axes), results.items()):
        eff = [res[s]["efficiency"] / res["power"]["efficiency"] for s in SELECTIONS]
        ax.bar(SELECTIONS, eff, color=["#56b4e9", "#e69f00", "#009e73"])
        ax.axhline(1, color="gray", lw=0.8, ls=":")
        ax.set_title(f"{name}: efficiency / power's", fontsize=10)
        for i, v in enumerate(eff):
            ax.text(i, v, f"{v:.2f}", ha="center", va="bottom", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def report(results, cost, depth, rounds):
    lines = ["# Light selection: uniform, power, light tree", "",
             "Written by `python3 bench/light_selection.py`. MIS (balance heuristic), one render "
             f"thread, {rounds} rounds of interleaved renders (seeds 100, 101, ...), the mean of the "
             "rounds. relMSE against the scene's reference (box-filtered to the render size); "
             "seconds are the render's CPU seconds; efficiency = 1 / (relMSE × seconds). All "
             "figures come from the same run; compare the ratios. The tree walks its whole depth "
             f"at the first {WALK_DEPTH} vertices of a path and stops at its cut at deeper ones "
             "(renderer/lights/__init__.py, WALK_DEPTH).", ""]
    for name, res in results.items():
        r0 = next(iter(res.values()))
        lines += [f"## {name} ({r0['size']}, {r0['spp']} spp)", "",
                  "| selection | relMSE | CPU s | wall s | efficiency | vs power | vs uniform |",
                  "|---|---:|---:|---:|---:|---:|---:|"]
        for sel in SELECTIONS:
            x = res[sel]
            lines.append(f"| {sel} | {x['relmse']:.4g} | {x['cpu_seconds']:.2f} | {x['wall_seconds']:.2f} "
                         f"| {x['efficiency']:.3g} | {x['efficiency'] / res['power']['efficiency']:.2f} "
                         f"| {x['efficiency'] / res['uniform']['efficiency']:.2f} |")
        lines.append("")
    lines += ["## The targets", "",
              "The tree should beat both uniform and power selection in efficiency on the Veach "
              "plates, and power selection on the many-lights room. Ratios within about 10 % of 1 "
              "are within the spread of CPU seconds from run to run on a shared machine; in "
              "brackets the lowest and highest ratio of the rounds (each round's renders have the "
              "same seed).", ""]
    for name, rivals in TARGETS.items():
        res = results.get(name)
        if res is None:
            continue
        for rival in rivals:
            ratio = res["tree"]["efficiency"] / res[rival]["efficiency"]
            rounds_ratio = [t / r for t, r in zip(res["tree"]["round_efficiency"],
                                                  res[rival]["round_efficiency"])]
            lines.append(f"- {name}, tree against {rival}: {ratio:.2f}x "
                         f"[{min(rounds_ratio):.2f}–{max(rounds_ratio):.2f}], "
                         f"{'met' if ratio > 1 else 'not met'}")
    lines += ["", "## The cost of one selection among 10,000 lights", "",
              f"Random lights in a box, 65,536 shading points; the tree is {depth} levels deep "
              "(⌈log₂ 10,000⌉ = 14). CPU time, the best of 7 interleaved runs.", "",
              "| sampler | µs per sample |", "|---|---:|"]
    lines += [f"| {k} | {v * 1e6:.3f} |" for k, v in cost.items()]
    lines += ["", "![efficiency ratios](light_selection.png)", ""]
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="one round at a quarter of the spp")
    ap.add_argument("--out", default=str(BENCH / "light_selection.md"))
    a = ap.parse_args(argv)
    rounds, scale = (1, 0.25) if a.quick else (a.rounds, 1.0)
    results = {name: measure(name, rounds, scale) for name in SCENES}
    cost, depth = selection_cost()
    out = Path(a.out)
    figure(results, out.with_suffix(".png"))
    out.write_text(report(results, cost, depth, rounds))
    print(out.read_text())


if __name__ == "__main__":
    main()
