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
