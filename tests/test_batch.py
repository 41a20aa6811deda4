"""The Python side of batch rendering (pathlab.batch): render, compare, bench and sweep as
a notebook calls them, the chunked seeding of sweeps and their bit-identical merging, on a
local process pool and on a Dask LocalCluster."""
from __future__ import annotations

import _thread
import functools
import json
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from pathlab import batch
from pathlab import sweep as sweep_module
from renderer import Render, Settings, load_scene, metrics
from renderer.imageio import save_image
from pathlab.batch import BatchError

ROOT = Path(__file__).resolve().parent.parent
SCENES = ROOT / "scenes"
REF = SCENES / "references" / "cbox.npy"


@functools.lru_cache(maxsize=None)
def builtin_scene(name: str):
    return load_scene(SCENES / f"{name}.xml")


@pytest.fixture(scope="module")
def ref16():
    r = np.load(REF).astype(np.float64)
    return r.reshape(16, 16, 16, 16, 3).mean(axis=(1, 3)).astype(np.float32)


@pytest.fixture(scope="module")
def ref16_file(ref16, tmp_path_factory):
    p = tmp_path_factory.mktemp("ref") / "ref16.npy"
    np.save(p, ref16)
    return p


def test_relmse_and_the_reference_check_against_hand_computation():
    """The yardstick (renderer.metrics, behind batch.relmse) on arrays with known answers."""
    # relMSE = mean((x - r)^2 / (r^2 + 0.01)): r = 0.3 gives the denominator 0.1, r = 0 gives 0.01
    r = np.array([[[0.3, 0.3, 0.3], [0.0, 0.0, 0.0]]])
    x = np.array([[[0.4, 0.3, 0.2], [0.1, 0.0, 0.0]]])
    assert batch.relmse(x, r) == pytest.approx((0.1 + 0 + 0.1 + 1 + 0 + 0) / 6, rel=1e-12)
    np.testing.assert_allclose(metrics.relmse_map(x, r), [[0.2 / 3, 1 / 3]], rtol=1e-12)
    rng = np.random.default_rng(1)
    x, r = rng.random((5, 7, 3)).astype(np.float32), rng.random((5, 7, 3)).astype(np.float32)
    by_hand = sum((float(a) - float(b)) ** 2 / (float(b) ** 2 + 0.01)
                  for a, b in zip(x.ravel(), r.ravel())) / x.size
    assert batch.relmse(x, r) == pytest.approx(by_hand, rel=1e-12)
    assert batch.relmse(r, r) == 0

    # masked mean and bias z: the third pixel is an emitter (reference > 1) and is left out;
    # the mean of the other two is 0.6 against 0.5, with standard error sqrt(2 * 0.1^2) / 2
    ref = np.array([[[0.5] * 3, [0.5] * 3, [2.0] * 3]])
    img = np.array([[[0.6] * 3, [0.6] * 3, [9.0] * 3]])
    se = np.full(img.shape, 0.1)
    np.testing.assert_array_equal(metrics.mean_mask(ref), [[True, True, False]])
    np.testing.assert_allclose(metrics.mean_difference(img, ref), [0.2] * 3, rtol=1e-12)
    np.testing.assert_allclose(metrics.bias_z(img, se, ref), [np.sqrt(2)] * 3, rtol=1e-12)
    np.testing.assert_allclose(metrics.bias_z(img, se, ref, se), [1.0] * 3, rtol=1e-12)

    # the acceptance rule: means within 0.5 %, relMSE within 1.5x Mitsuba 3's
    ref = np.full((2, 2, 3), 0.5)
    e = 0.002 ** 2 / 0.26                            # relMSE of 1.004 x ref
    assert metrics.check(1.004 * ref, ref).passed
    assert metrics.check(1.004 * ref, ref, mitsuba_relmse=e / 1.4).passed
    late = metrics.check(1.004 * ref, ref, mitsuba_relmse=e / 1.6)
    assert not late.passed and late.ratio == pytest.approx(1.6) and "FAIL" in late.report()
    off = metrics.check(1.006 * ref, ref)
    assert not off.passed and "mean R off by +0.600 %" in off.report()
    bad = ref.copy()
    bad[0, 0, 0] = np.nan
    assert "non-finite values: 1" in metrics.check(bad, ref).problems


def test_render_returns_arrays_and_layers(tmp_path):
    res = batch.render("cbox", spp=3, resolution=(16, 12), estimator="nee", seed=2,
                       buffers=("direct", "indirect", "emitted"), out=tmp_path / "a.exr")
    assert res.image.shape == res.stderr.shape == (12, 16, 3) and res.spp == 3
    assert set(res.layers) == {"emitted", "direct", "indirect"}
    r = Render(builtin_scene("cbox"), Settings(estimator="nee", seed=2, width=16, height=12))
    r.step(3)
    assert np.array_equal(res.image, r.mean()) and np.array_equal(res.variance, r.variance())
    r.close()
    meta = json.loads((tmp_path / "a.json").read_text())
    assert meta["integrator"]["max_depth"] == 8 and meta["settings"]["estimator"] == "nee"
    assert res.files[-1].endswith("a.json")


def test_render_interrupted_keeps_finished_passes():
    # Ctrl-C once a first pass has surely finished: after twice what a whole one-pass
    # render (scene loading included) takes on this machine
    t0 = time.perf_counter()
    batch.render("cbox", spp=1, resolution="16x16", progress=False)
    timer = threading.Timer(0.5 + 2 * (time.perf_counter() - t0), _thread.interrupt_main)
    timer.start()
    try:
        res = batch.render("cbox", time=60, resolution="16x16", progress=False)
    finally:
        timer.cancel()
    assert res.interrupted and res.spp >= 1 and res.seconds < 30
    # what was kept is exactly the first res.spp passes
    r = Render(builtin_scene("cbox"), Settings(width=16, height=16))
    r.step(res.spp)
    assert np.array_equal(res.image, r.mean())
    r.close()


def test_render_argument_errors(tmp_path):
    with pytest.raises(BatchError, match="spp or time"):
        batch.render("cbox", spp=2, time=1)
    with pytest.raises(BatchError, match="spp"):
        batch.render("cbox", spp=0)
    with pytest.raises(BatchError, match="unknown setting"):
        batch.render("cbox", spp=1, colour="red")
    with pytest.raises(BatchError, match="no scene file"):
        batch.render(tmp_path / "nope.xml", spp=1)
    with pytest.raises(BatchError, match="does not exist"):
        batch.render("cbox", spp=1, out=tmp_path / "no" / "x.png")


def test_reference_size_checks(tmp_path, ref16):
    big = np.load(REF)
    assert np.array_equal(batch.load_reference(REF, (256, 256)), big)
    with pytest.raises(BatchError, match="256x256 but the render is 16x16"):
        batch.load_reference(REF, (16, 16))
    small = batch.load_reference(REF, (16, 16), downsample=True)
    np.testing.assert_allclose(small, ref16, rtol=1e-6)
    with pytest.raises(BatchError, match="256x256 but the render is 30x30"):
        batch.load_reference(REF, (30, 30), downsample=True)
    np.save(tmp_path / "flat.npy", np.zeros((4, 4)))
    with pytest.raises(BatchError, match="shape"):
        batch.load_reference(tmp_path / "flat.npy")
    exr = tmp_path / "cbox.exr"                      # an EXR reference, as Mitsuba writes them
    save_image(exr, big)
    assert np.array_equal(batch.load_reference(exr), big)


def test_a_builtin_scenes_name_is_its_reference(tmp_path, monkeypatch):
    """From any folder: --reference cbox is the reference the package carries; a file of that
    name in the folder comes first; a name without a reference is refused with the ones there are."""
    monkeypatch.chdir(tmp_path)
    assert np.array_equal(batch.load_reference("cbox", (256, 256)), np.load(REF))
    res = batch.render("cbox", spp=1, resolution="16x16", reference="cbox", downsample_reference=True)
    assert res.relmse == batch.render("cbox", spp=1, resolution="16x16", reference=REF,
                                      downsample_reference=True).relmse
    (tmp_path / "cbox").write_text("not an image")         # a file of that name is that file
    with pytest.raises(BatchError, match="reference cbox: use a .npy or .exr file"):
        batch.load_reference("cbox")
    for name in ("textured_room_nope", "../cbox", "scenes/references/cbox.npy"):
        with pytest.raises(BatchError, match="no reference file .*those with one: .*cbox"):
            batch.load_reference(name)


def test_compare_cells_are_renders_with_one_seed(tmp_path, ref16, ref16_file):
    res = batch.compare("cbox", ("bsdf", "mis"), (1, 3), reference=ref16_file,
                        resolution="16x16", seed=9, out=tmp_path / "g.png", progress=False)
    assert [(c["estimator"], c["column"]) for c in res.cells] == [("bsdf", 1), ("bsdf", 3),
                                                                   ("mis", 1), ("mis", 3)]
    for c in res.cells:
        r = Render(builtin_scene("cbox"), Settings(estimator=c["estimator"], seed=9, width=16, height=16))
        r.step(c["column"])
        assert np.array_equal(c["image"], r.mean())
        assert c["relmse"] == pytest.approx(batch.relmse(r.mean(), ref16))
        r.close()
    assert res.figure.size[0] > 16 * 3 and (tmp_path / "g.png").exists()
    assert json.loads((tmp_path / "g.json").read_text())["rows"] == ["bsdf", "mis"]


def test_bench_records_and_figure(ref16_file):
    res = batch.bench("cbox", ref16_file, ("nee",), budget=0.4, max_spp=4,
                      resolution="16x16", progress=False)
    spp = [r["spp"] for r in res.records]
    assert spp[0] == 1 and spp == sorted(spp) and spp[-1] <= 4
    secs = [r["seconds"] for r in res.records]
    assert secs == sorted(secs)
    assert res.summary[0]["efficiency"] == pytest.approx(1 / (res.summary[0]["relmse"] * secs[-1]))
    from matplotlib.figure import Figure
    assert isinstance(res.figure, Figure)


def test_mitsuba_xml_follows_the_settings():
    sc = builtin_scene("cbox")
    xml = batch.mitsuba_xml(SCENES / "cbox.xml", sc, Settings(width=20, height=10, max_depth=3))
    assert '<integer name="width" value="20"' in xml and '<integer name="height" value="10"' in xml
    assert '<integer name="max_depth" value="3"' in xml


def test_chunk_plan():
    assert batch.chunk_plan(10, 4) == [(0, 4), (1, 4), (2, 2)]
    assert batch.chunk_plan(4, 4) == [(0, 4)]


def test_a_chunk_is_the_passes_of_a_render_from_its_first_pass():
    """Chunk j of a sweep renders the passes j·chunk … of the sweep's seed: a chunk from
    pass 5 is the passes 5, 6, 7 of one render (its film: that render's minus the first 5)."""
    settings = Settings(estimator="mis", width=12, height=8, seed=1, sampler="sobol")
    task = {"key": (0, 0, 1, 3), "scene": str(SCENES / "cbox.xml"),
            "sha256": batch.file_sha256(SCENES / "cbox.xml"), "defines": {},
            "settings": settings.to_dict(), "seed": 1, "first_pass": 5, "passes": 3, "threads": 1}
    chunk = batch.render_chunk(task)
    with Render(builtin_scene("cbox"), settings.replace(threads=1)) as r:
        r.step(5)
        s5, q5 = (np.array(x) for x in r.sums()[:2])
        r.step(3)
        s8, q8 = r.sums()[:2]
    assert chunk["spp"] == 3
    assert np.allclose(chunk["sum"], s8 - s5, rtol=1e-12, atol=1e-12)
    assert np.allclose(chunk["sumsq"], q8 - q5, rtol=1e-12, atol=1e-12)
    with Render(builtin_scene("cbox"), settings.replace(threads=1), first_pass=5) as r:
        r.step(3)
        assert np.array_equal(r.sums()[0], chunk["sum"])
    with pytest.raises(ValueError, match="first_pass"):
        Render(builtin_scene("cbox"), settings, first_pass=-1)
    r.close()


SPEC = {"scenes": ["cbox", "veach_mis"], "spp": [2, 5], "seed": 4, "chunk": 2,
        "resolution": "12x8", "buffers": ["direct", "strategies"], "formats": ["npy"],
        "settings": {"estimator": ["nee", "mis"], "max_depth": 3}}


@pytest.fixture(scope="module")
def serial_sweep(tmp_path_factory):
    return batch.sweep(SPEC, tmp_path_factory.mktemp("serial"), workers=1, progress=False)


def test_sweep_serial_index(serial_sweep):
    s = serial_sweep
    assert len(s.jobs) == 8 and s.index["complete"] and not s.interrupted
    job = s.jobs[1]
    assert job["name"] == "cbox_estimator-nee_5spp" and job["spp"] == 5
    # a 5-spp job is chunks 0, 1 (2 passes) and 2 (1 pass): passes 0-1, 2-3 and 4 of the seed
    m = batch.merge_chunks([batch.render_chunk({
        "key": 0, "scene": str(SCENES / "cbox.xml"), "sha256": batch.file_sha256(SCENES / "cbox.xml"),
        "defines": {}, "seed": 4, "first_pass": 2 * j, "passes": n, "threads": None,
        "settings": Settings(estimator="nee", max_depth=3, width=12, height=8,
                             buffers=("direct", "strategies")).to_dict()}) for j, n in [(0, 2), (1, 2), (2, 1)]])
    assert np.array_equal(job["image"], m["mean"])
    assert (s.out / "cbox_estimator-nee_5spp.direct.npy").exists()
    assert "mis_weight_light" in s.jobs[2]["layers"] and "mis_weight_light" not in job["layers"]
    meta = json.loads((s.out / "cbox_estimator-nee_5spp.json").read_text())
    assert [c["passes"] for c in meta["chunks"]] == [2, 2, 1]
    assert (s.out / "index.csv").read_text().count("\n") == 9


def _same(a, b):
    assert [j["name"] for j in a.jobs] == [j["name"] for j in b.jobs]
    for x, y in zip(a.jobs, b.jobs):
        assert np.array_equal(x["image"], y["image"]), x["name"]
        assert np.array_equal(x["variance"], y["variance"]), x["name"]
        for k in x["layers"]:
            assert np.array_equal(x["layers"][k], y["layers"][k]), (x["name"], k)


def test_sweep_process_pool_bit_identical(serial_sweep, tmp_path):
    _same(serial_sweep, batch.sweep(SPEC, tmp_path / "pool", workers=2, progress=False))


def test_sweep_dask_local_cluster_bit_identical(serial_sweep, tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        res = batch.sweep(SPEC, tmp_path / "dask", scheduler=cluster.scheduler_address, progress=False)
    assert res.index["scheduler"] == cluster.scheduler_address
    _same(serial_sweep, res)


@pytest.mark.parametrize("change, words", [
    ({"colour": 1}, "unknown key"),
    ({"settings": {"estimator": ["nee", "foo"]}}, "foo"),
    ({"settings": {"seed": 3}}, "unknown setting"),
    ({"spp": [0]}, "spp"),
    ({"chunk": 0}, "chunk"),
    ({"formats": ["jpg"]}, "format"),
    ({"scenes": ["nope"]}, "no scene file"),
    ({"references": {"cbox": str(REF)}}, "256x256 but the render is 12x8"),
    ({"references": {"other": str(REF)}}, "not one of the scenes"),
])
def test_sweep_spec_errors(tmp_path, change, words):
    with pytest.raises(BatchError, match=words):
        batch.sweep({**SPEC, **change}, tmp_path / "o", workers=1, progress=False)


def test_sweep_bad_scheduler(tmp_path, monkeypatch):
    pytest.importorskip("distributed")
    monkeypatch.setattr(sweep_module, "DASK_CONNECT_TIMEOUT", 2)
    with pytest.raises(BatchError, match="Dask scheduler"):
        batch.sweep(SPEC, tmp_path / "o", scheduler="tcp://127.0.0.1:1", progress=False)
