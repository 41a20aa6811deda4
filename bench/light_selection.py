"""Light selection: uniform, by power, by importance at the shading point (the light tree).

For every scene with several lights (the built-in scenes, the test scenes of scenes/tests/
with their Mitsuba 3 references, among them the held-out room lit by a spot and the sun,
and the scenes with two emitters or more of an optional FOLDER of Mitsuba 3 scenes),
renders MIS with each selection at the same spp and seeds, in one run, interleaved (each
round renders the three selections in turn, so that a change in the machine's load falls
on all three alike), and reports relMSE against the reference, the CPU seconds of the
render (one render thread: the figure a shared machine disturbs least), the efficiency
1 / (relMSE × seconds), and the efficiency ratios. A scene gets --rounds rounds, and more
(up to --max-rounds) while the rounds' ratios leave its verdict unclear. Also the cost of
one selection among 10,000 lights. Writes bench/light_selection.md and
bench/light_selection.png.

    python3 bench/light_selection.py [FOLDER] [--rounds 3] [--max-rounds 8] [--quick] [--scenes a,b]

FOLDER's scenes (FOLDER/docs/scenes/*.xml, as Mitsuba's documentation gallery has them, or
FOLDER/*.xml) render as they are, at --gallery-resolution and --gallery-spp, against
Mitsuba 3 renders at --ref-spp made and cached by bench/gallery.py's machinery
(`mitsuba_renders`, its --cache).
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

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
#: a folder's scenes (name -> file), filled by main() from FOLDER
GALLERY: dict[str, Path] = {}
#: how a folder's scenes are rendered and referenced (main() sets them from the options)
GALLERY_OPTIONS = {"resolution": (40, 30), "spp": 32, "ref_spp": 1024, "passes": 4,
                   "variant": "scalar_rgb", "cache": None}


def downsample(a, k):
    h, w = a.shape[0] // k, a.shape[1] // k
    return a.reshape(h, k, w, k, 3).mean(axis=(1, 3))


def gallery_scenes(folder: Path) -> dict[str, Path]:
    """The scenes of FOLDER with two emitters or more (those PathLab loads), by name."""
    files = sorted((folder / "docs" / "scenes").glob("*.xml")) or sorted(folder.glob("*.xml"))
    out = {}
    for path in files:
        try:
            scene = load_scene(str(path), {"spp": str(GALLERY_OPTIONS["spp"])})
        except Exception:                  # not PathLab's domain: bench/gallery.md says why
            continue
        if lights_of(scene)[1] >= 2:
            out[path.stem] = path
    return out


def gallery_reference(path: Path):
    """Mitsuba 3's converged render of a folder's scene at the bench's film (cached)."""
    from bench.gallery import mitsuba, mitsuba_renders
    o = GALLERY_OPTIONS
    mi = mitsuba(o["variant"])
    ref, _, _ = mitsuba_renders(mi, path, *o["resolution"], o["spp"], o["ref_spp"], o["passes"],
                                o["cache"], o["variant"])
    return ref


def scene_and_reference(name):
    """The scene, its reference (at the render's size) and the spp of one render."""
    if name in GALLERY:
        path = GALLERY[name]
        spp = GALLERY_OPTIONS["spp"]
        return load_scene(str(path), {"spp": str(spp)}), gallery_reference(path), spp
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


def clear(runs):
    """Whether the rounds so far settle the verdict against each rival: the mean of the
    rounds' log efficiency ratios two standard errors or more from 0 (or the images the
    same: selection plays no part)."""
    for rival in TARGETS:
        logs = [np.log((r[0] * r[1]) / (t[0] * t[1])) for t, r in zip(runs["tree"], runs[rival])]
        if all(t[0] == r[0] for t, r in zip(runs["tree"], runs[rival])):
            continue
        se = np.std(logs, ddof=1) / np.sqrt(len(logs)) if len(logs) > 1 else np.inf
        if abs(np.mean(logs)) < 2 * se:
            return False
    return True


def measure(name, rounds, spp_scale, max_rounds=None):
    """{selection: {relmse, cpu_seconds, wall_seconds, efficiency}} of one scene: `rounds`
    rounds, then more up to max_rounds while the verdict is unclear (clear())."""
    scene, ref, spp = scene_and_reference(name)
    spp = max(1, int(spp * spp_scale))
    h, w = ref.shape[:2]
    runs = {sel: [] for sel in SELECTIONS}
    r = 0
    while r < rounds or (max_rounds and r < max_rounds and not clear(runs)):
        for sel in SELECTIONS[r % 3:] + SELECTIONS[:r % 3]:
            st = Settings(estimator="mis", light_selection=sel, seed=100 + r, width=w, height=h,
                          threads=1)
            with Render(scene, st) as render:
                c0, t0 = time.process_time(), time.perf_counter()
                render.step(spp)
                cpu, wall = time.process_time() - c0, time.perf_counter() - t0
                runs[sel].append((relmse(render.mean(), ref), cpu, wall))
        r += 1
    out = {}
    lights, emitters = lights_of(scene)
    for sel, rs in runs.items():
        e, cpu, wall = (float(np.mean(x)) for x in zip(*rs))
        out[sel] = {"relmse": e, "cpu_seconds": cpu, "wall_seconds": wall,
                    "efficiency": 1 / (e * cpu), "spp": spp, "size": f"{w}x{h}",
                    "lights": lights, "emitters": emitters, "rounds": len(rs),
                    "round_relmse": [x[0] for x in rs],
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
    """The tree's efficiency over rival's, the median of the rounds' and their lowest and
    highest."""
    rounds = [t / r for t, r in zip(res["tree"]["round_efficiency"], res[rival]["round_efficiency"])]
    return (res["tree"]["efficiency"] / res[rival]["efficiency"], float(np.median(rounds)),
            min(rounds), max(rounds))


def verdict(res):
    """'met', 'not met', 'unclear' (a ratio's rounds on both sides of 1 after every round
    allowed: within the noise) or 'same image' (the three selections render the same image:
    the scene's light is not light-sampled, or one light does all the work)."""
    if all(res[s]["round_relmse"] == res["tree"]["round_relmse"] for s in TARGETS):
        return "same image"
    states = []
    for rival in TARGETS:
        logs = np.log([t / r for t, r in zip(res["tree"]["round_efficiency"],
                                             res[rival]["round_efficiency"])])
        se = np.std(logs, ddof=1) / np.sqrt(len(logs)) if len(logs) > 1 else np.inf
        states.append("met" if logs.mean() >= 0 else
                      ("unclear" if abs(logs.mean()) < 2 * se else "not met"))
    return "not met" if "not met" in states else ("unclear" if "unclear" in states else "met")


def report(results, cost, depth, rounds, max_rounds, folder_note):
    lines = ["# Light selection: uniform, power, light tree", "",
             "Written by `python3 bench/light_selection.py`. MIS (balance heuristic; a folder's "
             "scenes with their own integrator), one render thread, "
             f"{rounds} to {max_rounds} rounds of interleaved renders (seeds 100, 101, ...: more "
             "where the verdict was unclear), the mean of the rounds. relMSE against the scene's "
             "reference (the built-in scenes' box-filtered to the render size; the test scenes' "
             f"Mitsuba 3 references at their own size, {TEST_SPP} spp{folder_note}); seconds are "
             "the render's CPU seconds; efficiency = 1 / (relMSE × seconds). All figures come "
             "from one run (each scene's three selections interleaved); compare the ratios. "
             "The tree walks its whole depth at the first "
             f"{WALK_DEPTH} vertices of a path and stops at its cut at deeper ones; a scene of few "
             "lights weighs each emitter at once without the walk, and picks uniformly at the "
             "deep vertices (renderer/lights/selection.py). `spot_sun_room` is the held-out room "
             "lit by a spot and the sun (scenes/tests/spot_sun_room.xml).", "",
             "## Efficiency of the tree against uniform and power selection", "",
             "Every scene with several emitters (lights: what selection picks among, a mesh "
             "emitter's triangles each one; emitters: the scene's). Each cell: the ratio of the "
             "mean efficiencies, then in brackets the median of the rounds' ratios (each round's "
             "three renders have the same seed) and their lowest and highest. Verdict: met "
             "(≥ 1.0 against both), not met (below 1.0 by more than twice the standard error of "
             "the rounds' mean log ratio), unclear (below 1.0 by less: within the rounds' "
             "spread), same image (the three selections render the same image: no light sample "
             "is drawn, or one light does all the work).", "",
             "| scene | lights (emitters) | size, spp | rounds | tree / uniform | tree / power | target |",
             "|---|---:|---|---:|---:|---:|---|"]
    tally = {}
    for name, res in results.items():
        t = res["tree"]
        cells = []
        for rival in TARGETS:
            r, med, lo, hi = ratio_of(res, rival)
            cells.append(f"{r:.2f} [{med:.2f}; {lo:.2f}–{hi:.2f}]")
        v = verdict(res)
        tally[v] = tally.get(v, 0) + 1
        lines.append(f"| {name} | {t['lights']} ({t['emitters']}) | {t['size']}, {t['spp']} | "
                     f"{t['rounds']} | {cells[0]} | {cells[1]} | {v} |")
    lines += ["", "Target (tree ≥ 1.0× uniform and ≥ 1.0× power) over "
              f"{len(results)} scenes: " + ", ".join(f"{v} {n}" for v, n in sorted(tally.items())) + ".",
              "", "## Every render", "",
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
    from bench.gallery import DEFAULT_CACHE
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("folder", nargs="?", type=Path,
                    help="a folder of Mitsuba 3 scenes: those with two emitters or more join")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--max-rounds", type=int, default=8,
                    help="more rounds, up to this many, while a scene's verdict is unclear")
    ap.add_argument("--quick", action="store_true", help="one round at a quarter of the spp")
    ap.add_argument("--out", default=str(BENCH / "light_selection.md"))
    ap.add_argument("--scenes", help="comma-separated names (default: every one)")
    ap.add_argument("--gallery-resolution", default="40x30",
                    type=lambda s: tuple(int(v) for v in s.lower().split("x")))
    ap.add_argument("--gallery-spp", type=int, default=32)
    ap.add_argument("--ref-spp", type=int, default=1024)
    ap.add_argument("--passes", type=int, default=4)
    ap.add_argument("--variant", default="scalar_rgb")
    ap.add_argument("--cache", type=Path, default=DEFAULT_CACHE)
    a = ap.parse_args(argv)
    rounds, scale = (1, 0.25) if a.quick else (a.rounds, 1.0)
    max_rounds = rounds if a.quick else max(a.max_rounds, rounds)
    GALLERY_OPTIONS.update(resolution=a.gallery_resolution, spp=a.gallery_spp,
                           ref_spp=a.ref_spp, passes=a.passes, variant=a.variant, cache=a.cache)
    folder_note = ""
    if a.folder:
        GALLERY.update(gallery_scenes(a.folder.resolve()))
        w, h = a.gallery_resolution
        folder_note = (f"; the folder's scenes at {w}x{h}, {a.gallery_spp} spp, against "
                       f"Mitsuba 3 renders of {a.ref_spp} spp")
    names = (a.scenes.split(",") if a.scenes
             else list(TEST_SCENES) + list(BUILTIN) + list(GALLERY))
    results = {name: measure(name, rounds, scale, max_rounds) for name in names}
    cost, depth = selection_cost()
    out = Path(a.out)
    figure(results, out.with_suffix(".png"))
    out.write_text(report(results, cost, depth, rounds, max_rounds, folder_note))
    print(out.read_text())


if __name__ == "__main__":
    main()
