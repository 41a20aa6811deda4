"""Light selection: uniform, by power, by importance at the shading point (the light tree).

For every scene with several lights (the built-in scenes, the test scenes of scenes/tests/
with their Mitsuba 3 references, among them the held-out room lit by a spot and the sun),
renders MIS with each selection at the same spp and seeds, in one run, interleaved (each round renders the three selections in turn, so
that a change in the machine's load falls on all three alike), and reports relMSE against
the reference, the CPU seconds of the render (one render thread: the figure a shared machine
disturbs least), the efficiency 1 / (relMSE × seconds), and the efficiency ratios. Also the
cost of one selection among 10,000 lights. Writes bench/light_selection.md and
bench/light_selection.png.

    python3 bench/light_selection.py [--rounds 3] [--quick] [--scenes a,b]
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
TESTS = BENCH.parent / "scenes" / "tests"
SELECTIONS = ("uniform", "power", "tree")
# built-in scene -> (box-filter factor of the reference, spp of each render)
BUILTIN = {"veach_mis": (2, 32), "many_lights": (2, 16), "textured_room": (4, 64)}
# test scene (its references' name) -> (file, scene parameters): those with several lights
TEST_SCENES = {name: (f"{name}.xml", {}) for name in (
    "spot_sun_room", "anisotropic", "blend_and_maps", "directional", "mask", "materials",
    "mesh_attribute", "orthographic", "shapes", "spot", "textured", "textured_materials",
    "textured_roughness", "thinlens")}
TEST_SCENES["blend_mirror_gold"] = ("blend_mirror.xml", {"part": "gold"})
TEST_SPP = 64
# the selections the tree should match or beat in efficiency: both, everywhere
TARGETS = ("uniform", "power")


def downsample(a, k):
    h, w = a.shape[0] // k, a.shape[1] // k
    return a.reshape(h, k, w, k, 3).mean(axis=(1, 3))


def scene_and_reference(name):
    """The scene, its reference (at the render's size) and the spp of one render."""
    if name in BUILTIN:
        k, spp = BUILTIN[name]
        return (load_scene(resources.builtin_scene(name)),
                downsample(np.load(resources.reference(name)), k), spp)
    file, params = TEST_SCENES[name]
    return (load_scene(str(TESTS / file), params or None),
            np.load(TESTS / "references" / f"{name}.npy"), TEST_SPP)


def lights_of(scene):
    """The number of lights light selection picks among, and of the scene's emitters."""
    kinds = scene.lights.kinds()
    return sum(k.count for k in kinds), sum(len(np.unique(k.emitter)) for k in kinds)


def measure(name, rounds, spp_scale):
    """{selection: {relmse, cpu_seconds, wall_seconds, efficiency}} of one scene."""
    scene, ref, spp = scene_and_reference(name)
    spp = max(1, int(spp * spp_scale))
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
    lights, emitters = lights_of(scene)
    for sel, rs in runs.items():
        e, cpu, wall = (float(np.mean(x)) for x in zip(*rs))
        out[sel] = {"relmse": e, "cpu_seconds": cpu, "wall_seconds": wall,
                    "efficiency": 1 / (e * cpu), "spp": spp, "size": f"{w}x{h}",
                    "lights": lights, "emitters": emitters,
                    "round_efficiency": [1 / (x[0] * x[1]) for x in rs]}
    print(name, {s: round(out[s]["efficiency"] / out["uniform"]["efficiency"], 3) for s in out},
          flush=True)
    return out


def selection_cost(n=10_000, count=65_536, seed=1):
    """Seconds per sample of picking one light among n: the alias table and the tree."""
    g = np.random.default_rng(seed)
    lo = g.uniform(-5, 5, (3, n))
    w = g.normal(size=(3, n))
    bounds = LightBounds(lo, lo + 0.1, 10.0 ** g.uniform(0, 3, n), w / np.linalg.norm(w, axis=0),
                         np.ones(n), np.zeros(n))
    tree, table = LightTree(bounds), AliasTable(bounds.intensity)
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
    names = list(results)
    x = np.arange(len(names))
    fig, ax = plt.subplots(figsize=(max(6, 0.55 * len(names) + 2), 3.6))
    for k, (rival, colour) in enumerate((("uniform", "#56b4e9"), ("power", "#e69f00"))):
        ratio = [results[n]["tree"]["efficiency"] / results[n][rival]["efficiency"] for n in names]
        ax.bar(x + (k - 0.5) * 0.4, ratio, 0.4, color=colour, label=f"tree / {rival}")
    ax.axhline(1, color="gray", lw=0.8, ls=":")
    ax.set_yscale("log")
    ax.set_xticks(x, names, rotation=60, ha="right", fontsize=8)
    ax.set_ylabel("efficiency ratio")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def ratio_of(res, rival):
    """The tree's efficiency over rival's, and the lowest and highest of the rounds'."""
    rounds = [t / r for t, r in zip(res["tree"]["round_efficiency"], res[rival]["round_efficiency"])]
    return res["tree"]["efficiency"] / res[rival]["efficiency"], min(rounds), max(rounds)


def report(results, cost, depth, rounds):
    lines = ["# Light selection: uniform, power, light tree", "",
             "Written by `python3 bench/light_selection.py`. MIS (balance heuristic), one render "
             f"thread, {rounds} rounds of interleaved renders (seeds 100, 101, ...), the mean of the "
             "rounds. relMSE against the scene's reference (the built-in scenes' box-filtered to "
             "the render size; the test scenes' Mitsuba 3 references at their own size, "
             f"{TEST_SPP} spp); seconds are the render's CPU seconds; efficiency = 1 / (relMSE × "
             "seconds). All figures come from the same run; compare the ratios. The tree walks "
             f"its whole depth at the first {WALK_DEPTH} vertices of a path and stops at its cut "
             "at deeper ones; in a scene of few lights the deep vertices pick uniformly "
             "(renderer/lights/selection.py). `spot_sun_room` is the held-out room lit by a spot "
             "and the sun (scenes/tests/spot_sun_room.xml).", "",
             "## Efficiency of the tree against uniform and power selection", "",
             "Every scene with several emitters (lights: what selection picks among, a mesh "
             "emitter's triangles each one; emitters: the scene's). In brackets the lowest and "
             "highest ratio of the rounds (each round's renders have the same seed). Ratios "
             "within about 10 % of 1 are within the spread of CPU seconds from run to run on a "
             "shared machine.", "",
             "| scene | lights (emitters) | size, spp | tree / uniform | tree / power | target |",
             "|---|---:|---|---:|---:|---|"]
    met = 0
    for name, res in results.items():
        t = res["tree"]
        cells = []
        ok = True
        for rival in TARGETS:
            r, lo, hi = ratio_of(res, rival)
            ok &= r >= 1.0
            cells.append(f"{r:.2f} [{lo:.2f}–{hi:.2f}]")
        met += ok
        lines.append(f"| {name} | {t['lights']} ({t['emitters']}) | {t['size']}, {t['spp']} | "
                     f"{cells[0]} | {cells[1]} | {'met' if ok else 'not met'} |")
    lines += ["", f"Target (tree ≥ 1.0× uniform and ≥ 1.0× power): met on {met} of "
              f"{len(results)} scenes.", "", "## Every render", "",
              "| scene | selection | relMSE | CPU s | wall s | efficiency |",
              "|---|---|---:|---:|---:|---:|"]
    for name, res in results.items():
        for sel in SELECTIONS:
            x = res[sel]
            lines.append(f"| {name} | {sel} | {x['relmse']:.4g} | {x['cpu_seconds']:.2f} | "
                         f"{x['wall_seconds']:.2f} | {x['efficiency']:.3g} |")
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
    ap.add_argument("--scenes", help="comma-separated names (default: every one)")
    a = ap.parse_args(argv)
    rounds, scale = (1, 0.25) if a.quick else (a.rounds, 1.0)
    names = a.scenes.split(",") if a.scenes else list(TEST_SCENES) + list(BUILTIN)
    results = {name: measure(name, rounds, scale) for name in names}
    cost, depth = selection_cost()
    out = Path(a.out)
    figure(results, out.with_suffix(".png"))
    out.write_text(report(results, cost, depth, rounds))
    print(out.read_text())


if __name__ == "__main__":
    main()
