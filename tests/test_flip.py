"""HDR-FLIP (renderer.metrics.flip): zero for identical images, growing with the noise."""
import numpy as np
import pytest

from renderer.metrics import flip, flip_map


def scene_like(rng, h=48, w=64):
    """A smooth linear HDR image with a bright patch (an emitter seen directly)."""
    y, x = np.mgrid[0:h, 0:w] / max(h, w)
    img = np.stack([0.2 + 0.6 * x, 0.3 + 0.4 * y, 0.5 * x * y + 0.1], axis=-1)
    img[4:10, 20:30] = 12.0
    return img.astype(np.float32)


def test_flip_of_identical_images_is_zero():
    ref = scene_like(np.random.default_rng(0))
    assert flip(ref, ref) == 0.0
    assert flip_map(ref, ref).shape == ref.shape[:2]
    assert not flip_map(ref, ref).any()


def test_flip_grows_with_added_noise():
    rng = np.random.default_rng(1)
    ref = scene_like(rng)
    noise = rng.standard_normal(ref.shape).astype(np.float32)
    errors = [flip(np.clip(ref * (1 + s * noise), 0, None), ref) for s in (0.02, 0.1, 0.5)]
    assert 0 < errors[0] < errors[1] < errors[2] <= 1
    m = flip_map(np.clip(ref * (1 + 0.5 * noise), 0, None), ref)
    assert m.min() >= 0 and m.max() <= 1 and m.mean() == pytest.approx(errors[2], rel=1e-5)


def test_flip_rejects_mismatched_shapes():
    ref = scene_like(np.random.default_rng(2))
    with pytest.raises(ValueError, match="shape"):
        flip(ref[:10], ref)


# -- pathlab compare: FLIP under each cell, and the error maps beside the grid --------------

@pytest.fixture(scope="module")
def ref16_file(tmp_path_factory):
    """A 16x16 Cornell box reference, box-filtered from the stored 256x256 one."""
    from pathlab import batch
    from pathlab.resources import reference
    path = tmp_path_factory.mktemp("ref") / "cbox16.npy"
    np.save(path, batch.load_reference(reference("cbox"), (16, 16), True))
    return path


def test_compare_writes_flip_numbers_and_maps(tmp_path, ref16_file):
    import json

    from click.testing import CliRunner
    from PIL import Image

    from pathlab.cli import cli
    from renderer.metrics import relmse
    out = tmp_path / "g.png"
    run = CliRunner().invoke(cli, ["compare", "cbox", "--estimators", "bsdf,mis", "--spp", "1,8",
                                   "--resolution", "16x16", "--reference", str(ref16_file),
                                   "--flip-maps", "--quiet", "--out", str(out)])
    assert run.exit_code == 0, run.output
    assert "FLIP" in run.output
    meta = json.loads(out.with_suffix(".json").read_text())
    cells = {(c["estimator"], c["column"]): c for c in meta["cells"]}
    assert meta["flip"]["mode"] == "HDR" and meta["flip"]["tonemapper"].lower() == "aces"
    assert meta["flip"]["startExposure"] <= meta["flip"]["stopExposure"]
    assert all(0 < c["flip"] < 1 for c in cells.values())
    assert cells[("mis", 8)]["flip"] < cells[("mis", 1)]["flip"]
    ref = np.load(ref16_file)
    for (est, col), c in cells.items():
        maps = Image.open(c["flip_map"])
        assert maps.size == (16, 16) and maps.mode == "RGB" and c["flip_map"] in meta["files"]
    # the numbers are the metrics' own
    from pathlab import batch
    res = batch.compare("cbox", ("mis",), (8,), reference=ref16_file, resolution="16x16", progress=False)
    assert res.cells[0]["flip"] == pytest.approx(flip(res.cells[0]["image"], ref))
    assert res.cells[0]["relmse"] == pytest.approx(relmse(res.cells[0]["image"], ref))
    assert res.cells[0]["flip"] == pytest.approx(cells[("mis", 8)]["flip"])


def test_compare_flip_maps_need_a_reference(tmp_path):
    from click.testing import CliRunner

    from pathlab.cli import cli
    run = CliRunner().invoke(cli, ["compare", "cbox", "--spp", "1", "--resolution", "8x8",
                                   "--flip-maps", "--quiet", "--out", str(tmp_path / "g.png")])
    assert run.exit_code != 0 and "--flip-maps needs --reference" in run.output
