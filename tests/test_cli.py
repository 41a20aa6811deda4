"""`pathlab` end to end, through a subprocess, on the built-in scenes at tiny sizes.

EXR files are read back with OpenEXR, PNG files with Pillow. Bad arguments must give one
line `pathlab: error: ...` on stderr and a non-zero exit, never a traceback.
"""
from __future__ import annotations

import csv
import hashlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import OpenEXR
import pytest
from PIL import Image

import renderer
from renderer import Render, Settings, load_scene

ROOT = Path(__file__).resolve().parent.parent
SCENES = ROOT / "scenes"
REF = SCENES / "references" / "cbox.npy"


def pathlab(*args, cwd=None, check=True, timeout=240, env=None):
    p = subprocess.run([sys.executable, "-m", "pathlab.cli", *map(str, args)], cwd=cwd,
                       capture_output=True, text=True, timeout=timeout,
                       env={**os.environ, **(env or {})})
    if check and p.returncode != 0:
        raise AssertionError(f"exit {p.returncode}\n{p.stdout}\n{p.stderr}")
    return p


def png(path):
    """A PNG read back with Pillow: (mode, size, pixels)."""
    with Image.open(path) as im:
        im.load()
        return im.mode, im.size, np.asarray(im)


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def exr_layers(path) -> dict:
    with OpenEXR.File(str(path)) as f:
        return {name: np.array(ch.pixels) for name, ch in f.channels().items()}


@pytest.fixture(scope="module")
def ref32(tmp_path_factory):
    """The Cornell box reference box-filtered to 32x32 (exact for the box pixel filter)."""
    r = np.load(REF).astype(np.float64)
    small = r.reshape(32, 8, 32, 8, 3).mean(axis=(1, 3)).astype(np.float32)
    p = tmp_path_factory.mktemp("ref") / "cbox32.npy"
    np.save(p, small)
    return p


def test_help_lists_the_commands():
    out = pathlab("--help").stdout
    for cmd in ("render", "compare", "bench", "sweep", "serve"):
        assert cmd in out
    assert "--estimators" in pathlab("compare", "--help").stdout
    assert "--port" in pathlab("serve", "--help").stdout


def test_render_all_formats_and_layers(tmp_path):
    exr, png_path, npy = tmp_path / "c.exr", tmp_path / "c.png", tmp_path / "c.npy"
    pathlab("render", "cbox", "--spp", 4, "--resolution", "32x24", "--seed", 5,
            "--estimator", "mis", "--heuristic", "power", "--max-depth", 4,
            "--buffers", "emitted,direct,indirect,strategies,bounces",
            "--out", exr, "--out", png_path, "--out", npy, "--exposure", 1, "-q")
    layers = exr_layers(exr)
    for name in ("RGB", "variance", "stderr", "emitted", "direct", "indirect", "strategy_light",
                 "strategy_bsdf", "mis_weight_light", "mis_weight_bsdf", "bounce0", "bounce3"):
        assert name in layers, name
        assert layers[name].shape == (24, 32, 3)
    assert "bounce4" not in layers           # paths have at most 4 segments
    rgb = layers["RGB"]
    parts = layers["emitted"] + layers["direct"] + layers["indirect"]
    np.testing.assert_allclose(parts, rgb, atol=1e-5)
    bounces = sum(layers[f"bounce{k}"] for k in range(4))
    np.testing.assert_allclose(bounces, rgb, atol=1e-5)
    w = layers["mis_weight_light"]
    assert w.min() >= 0 and w.max() <= 1 and w.max() > 0.5
    np.testing.assert_allclose(np.sqrt(layers["variance"] / 4), layers["stderr"], rtol=1e-5, atol=1e-7)
    # the same render from Python, bit for bit
    r = Render(load_scene(SCENES / "cbox.xml"),
               Settings(estimator="mis", heuristic="power", max_depth=4, seed=5, width=32, height=24))
    r.step(4)
    assert np.array_equal(np.load(npy), r.mean())
    assert np.array_equal(rgb, r.mean())
    assert np.array_equal(np.load(tmp_path / "c.stderr.npy"), r.stderr())
    r.close()
    mode, size, pixels = png(png_path)
    assert size == (32, 24) and mode == "RGB" and pixels.max() > 0
    assert png(tmp_path / "c.direct.png")[1] == (32, 24)
    meta = json.loads((tmp_path / "c.json").read_text())
    assert meta["scene_sha256"] == hashlib.sha256((SCENES / "cbox.xml").read_bytes()).hexdigest()
    assert meta["spp"] == 4 and meta["seed"] == 5 and meta["settings"]["heuristic"] == "power"
    assert meta["version"] == renderer.__version__
    assert meta["counters"]["rays"]["camera"] == 4 * 32 * 24
    assert meta["seconds"] > 0 and meta["interrupted"] is False
    assert str(exr) in meta["files"] and str(png_path) in meta["files"]


def test_render_sampler(tmp_path):
    """--sampler chooses the sampler (the image is Python's with it, bit for bit); --sampler
    scene follows the scene file's <sampler>, and the sidecar says which sampler that was."""
    pathlab("render", "cbox", "--spp", 3, "--resolution", "16x12", "--sampler", "sobol",
            "--out", tmp_path / "s.npy", "-q")
    with Render(load_scene(SCENES / "cbox.xml"), Settings(sampler="sobol", width=16, height=12)) as r:
        r.step(3)
        assert np.array_equal(np.load(tmp_path / "s.npy"), r.mean())
    meta = json.loads((tmp_path / "s.json").read_text())
    assert meta["settings"]["sampler"] == meta["sampler"] == "sobol"
    pathlab("render", "cbox", "--spp", 1, "--resolution", "8x8", "--sampler", "scene",
            "--out", tmp_path / "f.npy", "-q")
    meta = json.loads((tmp_path / "f.json").read_text())
    assert meta["settings"]["sampler"] is None and meta["sampler"] == "independent"


def test_render_time_budget_and_reference(tmp_path, ref32):
    out = tmp_path / "t.npy"
    p = pathlab("render", "cbox", "--time", 0.5, "--resolution", "32x32", "--estimator", "nee",
                "--reference", ref32, "--out", out)
    assert "relMSE" in p.stderr
    meta = json.loads(out.with_suffix(".json").read_text())
    assert meta["spp"] >= 1 and meta["time_budget"] == 0.5
    # honoured to within a pass or two, whose time this render measured (seconds / spp)
    assert meta["seconds"] < 2.0 + 2 * meta["seconds"] / meta["spp"], meta
    assert 0 < meta["relmse"] < 10


def one_pass_seconds(folder: Path) -> float:
    """How long `pathlab render` of one pass of the Cornell box at 32x32 takes on this
    machine from start to exit (imports, scene, the pass, writing)."""
    t0 = time.monotonic()
    pathlab("render", "cbox", "--spp", 1, "--resolution", "32x32", "--out", folder / "one.exr")
    return time.monotonic() - t0


def test_ctrl_c_writes_what_was_rendered(tmp_path):
    out = tmp_path / "i.exr"
    wait = 2 * one_pass_seconds(tmp_path) + 0.5     # by then it has surely rendered a pass
    p = subprocess.Popen([sys.executable, "-m", "pathlab.cli", "render", "cbox", "--time", "120",
                          "--resolution", "32x32", "--out", str(out)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(wait)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 130, err
    assert "interrupted" in err and "Traceback" not in err
    meta = json.loads(out.with_suffix(".json").read_text())
    assert meta["interrupted"] is True and meta["spp"] >= 1
    assert exr_layers(out)["RGB"].shape == (32, 32, 3)


def _one_line_error(p):
    assert p.returncode != 0
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1, p.stderr
    assert lines[0].startswith("pathlab: error: "), p.stderr
    assert "Traceback" not in p.stderr
    return lines[0]


@pytest.mark.parametrize("args, words", [
    (["render", "cbox", "--estimator", "foo", "--out", "{tmp}/x.png"], "estimator"),
    (["render", "cbox", "--spp", "0", "--out", "{tmp}/x.png"], "spp"),
    (["render", "cbox", "--out", "/proc/x.png"], "not writable"),
    (["render", "cbox", "--out", "{tmp}/file.txt/x.png"], "does not exist"),
    (["render", "cbox", "--out", "{tmp}/nofolder/x.png"], "does not exist"),
    (["render", "cbox", "--out", "{tmp}/x.jpg"], ".png"),
    (["render", "no_such_scene", "--out", "{tmp}/x.png"], "no scene file"),
    (["render", "{tmp}/missing.xml", "--out", "{tmp}/x.png"], "no scene file"),
    (["render", "cbox", "--resolution", "32", "--out", "{tmp}/x.png"], "WxH"),
    (["render", "cbox", "--buffers", "foo", "--out", "{tmp}/x.exr"], "buffer"),
    (["render", "cbox", "--spp", "2", "--time", "1", "--out", "{tmp}/x.png"], "not both"),
    (["render", "cbox", "--max-depth", "0", "--out", "{tmp}/x.png"], "max_depth"),
    (["render", "cbox", "--sampler", "halton", "--out", "{tmp}/x.png"], "sampler"),
    (["compare", "cbox", "--estimators", "bsdf,foo", "--out", "{tmp}/g.png"], "unknown estimator"),
    (["compare", "cbox", "--spp", "1,0", "--out", "{tmp}/g.png"], "spp"),
    (["compare", "cbox", "--out", "{tmp}/g.exr"], ".png"),
    (["compare", "cbox", "--resolution", "30x30", "--reference", str(REF), "--out", "{tmp}/g.png"],
     "256x256"),
    (["bench", "cbox", "--reference", "{tmp}/nope.npy", "--out", "{tmp}/b"], "reference"),
    (["bench", "cbox", "--reference", str(REF), "--budget", "0", "--out", "{tmp}/b"], "budget"),
    (["sweep", "{tmp}/missing.toml", "--out", "{tmp}/s"], "no sweep file"),
])
def test_bad_arguments_give_one_line(tmp_path, args, words):
    (tmp_path / "file.txt").write_text("x")
    p = pathlab(*[a.replace("{tmp}", str(tmp_path)) for a in args], check=False)
    assert words in _one_line_error(p)
    assert not list(tmp_path.glob("x.*")) and not (tmp_path / "g.png").exists()


def test_bad_scene_file_is_one_line(tmp_path):
    bad = tmp_path / "bad.xml"
    bad.write_text("<scene version='3.0.0'><shape type='nonsense'/></scene>")
    assert "bad.xml" in _one_line_error(pathlab("render", bad, "--out", tmp_path / "x.png", check=False))


def test_peer_mitsuba_missing_is_a_clear_error(tmp_path, ref32):
    code = ("import sys; sys.modules['mitsuba'] = None; from pathlab.cli import main; "
            f"main(['bench', 'cbox', '--reference', {str(ref32)!r}, '--resolution', '32x32', "
            f"'--peer', 'mitsuba', '--out', {str(tmp_path / 'b')!r}])")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert "Mitsuba 3" in _one_line_error(p)
    assert not (tmp_path / "b").exists()


def test_compare_grid_with_reference(tmp_path, ref32):
    out = tmp_path / "grid.png"
    p = pathlab("compare", "cbox", "--estimators", "bsdf,nee", "--spp", "1,4", "--resolution", "32x32",
                "--reference", ref32, "--seed", 3, "--out", out)
    assert "relMSE" in p.stdout
    mode, size, _ = png(out)
    assert mode == "RGB" and size[0] > 3 * 32 and size[1] > 2 * 32
    meta = json.loads(out.with_suffix(".json").read_text())
    cells = {(c["estimator"], c["column"]): c for c in meta["cells"]}
    assert set(cells) == {("bsdf", 1), ("bsdf", 4), ("nee", 1), ("nee", 4)}
    assert all(c["relmse"] > 0 for c in cells.values())
    assert cells[("nee", 4)]["relmse"] < cells[("bsdf", 4)]["relmse"]
    assert cells[("nee", 4)]["relmse"] < cells[("nee", 1)]["relmse"]
    assert meta["seed"] == 3 and meta["mode"] == "spp"
    # the reference may also be box-filtered down explicitly
    pathlab("compare", "cbox", "--estimators", "nee", "--spp", "1", "--resolution", "32x32",
            "--reference", REF, "--downsample-reference", "--out", tmp_path / "g2.png")
    m2 = json.loads((tmp_path / "g2.json").read_text())
    assert m2["cells"][0]["relmse"] == pytest.approx(cells[("nee", 1)]["relmse"], rel=0.5)


def test_compare_equal_time(tmp_path):
    out = tmp_path / "t.png"
    pathlab("compare", "cbox", "--estimators", "nee,mis", "--equal-time", "0.3", "--resolution", "16x16",
            "--out", out)
    meta = json.loads(out.with_suffix(".json").read_text())
    assert meta["mode"] == "time" and len(meta["cells"]) == 2
    assert all(c["spp"] >= 1 and c["relmse"] is None for c in meta["cells"])
    assert png(out)[1][0] > 0


def first_pass_seconds(estimator: str, size: int) -> float:
    """This machine's time for the first pass of the Cornell box at size x size."""
    r = Render(load_scene(SCENES / "cbox.xml"), Settings(estimator=estimator, width=size, height=size))
    t0 = time.perf_counter()
    r.step(1)
    r.close()
    return time.perf_counter() - t0


def test_bench_outputs(tmp_path, ref32):
    out = tmp_path / "bench"
    # room for the points at 1 and 2 spp however fast the machine: 0.6 s, or 20 passes
    budget = max(0.6, 20 * first_pass_seconds("mis", 32))
    p = pathlab("bench", "cbox", "--reference", ref32, "--resolution", "32x32", "--estimators", "nee,mis",
                "--budget", budget, "--max-spp", 8, "--out", out)
    assert "efficiency" in p.stdout
    rows = read_csv(out / "bench.csv")
    assert {r["estimator"] for r in rows} == {"nee", "mis"}
    for r in rows:
        e, s = float(r["relmse"]), float(r["seconds"])
        assert float(r["efficiency"]) == pytest.approx(1 / (e * s))
    nee = [r for r in rows if r["estimator"] == "nee"]
    assert [int(r["spp"]) for r in nee][:2] == [1, 2]
    assert all(int(r["spp"]) <= 8 for r in rows)
    meta = json.loads((out / "bench.json").read_text())
    assert len(meta["summary"]) == 2 and meta["budget"] == budget
    assert png(out / "bench.png")[1][0] > 400


@pytest.mark.skipif(not __import__("pathlab.batch").batch.mitsuba_available(),
                    reason="Mitsuba 3 is not installed")
def test_bench_peer_mitsuba(tmp_path, ref32):
    out = tmp_path / "bench"
    pathlab("bench", "cbox", "--reference", ref32, "--resolution", "32x32", "--estimators", "nee",
            "--budget", 0.5, "--max-spp", 4, "--peer", "mitsuba", "--out", out)
    meta = json.loads((out / "bench.json").read_text())
    peer = [r for r in meta["records"] if r["renderer"] == "mitsuba"]
    assert [r["spp"] for r in peer][:1] == [1] and all(r["spp"] <= 4 for r in peer)
    ours = {r["spp"]: r["relmse"] for r in meta["records"] if r["renderer"] == "pathlab"}
    # the same scene, the same size: errors of the same order at the same spp
    for r in peer:
        if r["spp"] in ours:
            assert 0.2 < r["relmse"] / ours[r["spp"]] < 5
    assert meta["peer"]["variant"] in ("llvm_ad_rgb", "scalar_rgb")


def test_sweep_workers_agree(tmp_path):
    spec = tmp_path / "s.toml"
    spec.write_text('scenes = ["cbox"]\nspp = [3, 5]\nseed = 11\nchunk = 2\nresolution = "16x16"\n'
                    'formats = ["exr", "png"]\n[settings]\nestimator = ["nee", "mis"]\n'
                    'sampler = "sobol"\n')     # a sampler whose strata span the chunks
    pathlab("sweep", spec, "--out", tmp_path / "a", "--workers", 1)
    pathlab("sweep", spec, "--out", tmp_path / "b", "--workers", 2)
    ia = json.loads((tmp_path / "a" / "index.json").read_text())
    assert ia["complete"] and len(ia["jobs"]) == 4
    names = [j["name"] for j in ia["jobs"]]
    assert names == ["cbox_estimator-nee_3spp", "cbox_estimator-nee_5spp",
                     "cbox_estimator-mis_3spp", "cbox_estimator-mis_5spp"]
    for n in names:
        a, b = exr_layers(tmp_path / "a" / f"{n}.exr"), exr_layers(tmp_path / "b" / f"{n}.exr")
        assert np.array_equal(a["RGB"], b["RGB"]) and np.array_equal(a["variance"], b["variance"])
        assert png(tmp_path / "a" / f"{n}.png")[1] == (16, 16)
    rows = read_csv(tmp_path / "b" / "index.csv")
    assert [r["name"] for r in rows] == names


def test_sweep_bad_spec(tmp_path):
    spec = tmp_path / "s.toml"
    spec.write_text('scenes = ["cbox"]\nspp = [4]\n[settings]\nestimator = ["nee", "foo"]\n')
    assert "foo" in _one_line_error(pathlab("sweep", spec, "--out", tmp_path / "o", check=False))
    spec.write_text('scenes = ["cbox"]\nspp = [4]\ncolour = 1\n')
    assert "colour" in _one_line_error(pathlab("sweep", spec, "--out", tmp_path / "o", check=False))
    spec.write_text('scenes = ["cbox"\n')
    assert "s.toml" in _one_line_error(pathlab("sweep", spec, "--out", tmp_path / "o", check=False))
