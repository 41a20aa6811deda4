"""The mistakes you can switch on (Settings.mistake): each is caught as biased by the same test
that the correct estimator passes.

The test: render the Cornell box at 64×64, 64 spp, seed 1, and z-score the masked image mean
against the Mitsuba 3 reference box-filtered to 64×64 (`metrics.bias_z`, the reference's own
standard error in quadrature). An unbiased estimator's |z| is of order 1; a biased one's grows
like √N. Each image passes when max |z| over the channels stays below Z_MAX: the correct
estimator must pass, every mistake must fail.
"""
from __future__ import annotations

import re

import numpy as np
import pytest

from renderer import MISTAKES, Render, Settings, SettingsError, metrics

from common import REFERENCES, ROOT, builtin_scene

SIZE, SPP, SEED = 64, 64, 1
Z_MAX = 5.0
# the estimator each mistake is shown with: double counting is the rule of NEE
ESTIMATOR = {"double-count": "nee"}


def downsampled_reference():
    """The 256² reference and its standard error box-filtered to SIZE² (exact for box pixels)."""
    k = 256 // SIZE
    ref = np.load(REFERENCES / "cbox.npy").reshape(SIZE, k, SIZE, k, 3)
    se = np.load(REFERENCES / "cbox.stderr.npy").reshape(SIZE, k, SIZE, k, 3)
    return ref.mean(axis=(1, 3)), np.sqrt((se * se).sum(axis=(1, 3))) / (k * k)


def max_abs_z(mistake, estimator=None):
    ref, ref_se = downsampled_reference()
    st = Settings(estimator=estimator or ESTIMATOR.get(mistake, "mis"), mistake=mistake, seed=SEED,
                  width=SIZE, height=SIZE)
    with Render(builtin_scene("cbox"), st) as r:
        r.step(SPP)
        z = metrics.bias_z(r.mean(), r.stderr(), ref, ref_se)
    return float(np.max(np.abs(z)))


@pytest.mark.parametrize("estimator", sorted(set(ESTIMATOR.values()) | {"mis"}))
def test_the_correct_estimator_passes_the_bias_test(estimator):
    assert max_abs_z(None, estimator) < Z_MAX


@pytest.mark.parametrize("mistake", list(MISTAKES))
def test_every_mistake_is_caught_as_biased(mistake):
    z = max_abs_z(mistake)
    assert z >= Z_MAX, f"{mistake}: max |z| = {z:.2f}, not caught"


def test_no_mistake_is_the_default_and_changes_nothing():
    sc = builtin_scene("cbox")
    images = []
    for st in (Settings(seed=3, width=16, height=16), Settings(seed=3, width=16, height=16, mistake=None)):
        with Render(sc, st) as r:
            r.step(2)
            images.append(r.mean())
    assert np.array_equal(*images)


@pytest.mark.parametrize("kw", [
    {"mistake": "double-count", "estimator": "bsdf"},
    {"mistake": "no-selection-pdf", "estimator": "bsdf"},
    {"mistake": "no-mis-weights", "estimator": "nee"},
    {"mistake": "wrong-pdf", "hemisphere": "uniform"},
    {"mistake": "rr-no-compensation", "russian_roulette": False},
    {"mistake": "no-such-mistake"},
])
def test_a_mistake_that_means_nothing_is_refused(kw):
    with pytest.raises(SettingsError):
        Settings(**kw)


def test_every_mistake_sits_beside_the_correct_code_flagged():
    source = (ROOT / "renderer" / "integrator.py").read_text()
    flagged = set()
    for names in re.findall(r"MISTAKE \(([a-z\-, ]+)\)", source):
        flagged.update(n.strip() for n in names.split(","))
    assert flagged == set(MISTAKES)
    for text in MISTAKES.values():
        assert text.count(".") >= 2 and "Look for" in text   # the rule, and what to look for


@pytest.mark.parametrize("flag", ["--mistake", "--bug"])
def test_the_command_line_and_its_sidecar_say_the_image_is_wrong(tmp_path, flag):
    """--mistake NAME, or its older spelling --bug NAME."""
    import json

    from click.testing import CliRunner

    from pathlab.cli import cli
    out = tmp_path / "wrong.npy"
    res = CliRunner().invoke(cli, ["render", "cbox", "--spp", "1", "--resolution", "8x8", "-q",
                                   flag, "no-cosine", "--out", str(out)])
    assert res.exit_code == 0, res.output
    meta = json.loads(out.with_suffix(".json").read_text())
    assert meta["settings"]["mistake"] == "no-cosine" and "bug" not in meta["settings"]
    assert meta["mistake"]["wrong"] and meta["mistake"]["rule"] == MISTAKES["no-cosine"]
    res = CliRunner().invoke(cli, ["render", "cbox", "--estimator", "bsdf", flag,
                                   "double-count", "--out", str(out)])
    assert res.exit_code != 0 and "means nothing" in res.output + str(res.exception)


# the built-in lecture's "spot the mistake" steps, each at its own spp, at an eighth of the
# scenes' size: the wrong pane's relMSE against the reference must stand clear of the correct
# one's (measured at 32²: no-cosine 4·10⁴ times, no-mis-weights 190, rr-no-compensation 9)
LECTURE_SCALE, LECTURE_FACTOR = 8, 4.0


def lecture_mistake_steps():
    from server.lecture import load_lecture
    from server.scenes import SceneCatalog
    catalog = SceneCatalog()
    steps = [s for s in load_lecture(None, catalog.names())["steps"]
             if any(p["settings"].get("mistake") for p in s["panes"])]
    return catalog, steps


def test_every_lecture_mistake_step_shows_its_bias_in_the_error_curve():
    catalog, steps = lecture_mistake_steps()
    assert {p["settings"]["mistake"] for s in steps for p in s["panes"] if p["settings"].get("mistake")} \
        >= {"no-cosine", "no-mis-weights", "rr-no-compensation"}
    for step in steps:
        entry = catalog.get(step["scene"])
        scene = entry.scene()
        w, h = int(scene.sensor.width) // LECTURE_SCALE, int(scene.sensor.height) // LECTURE_SCALE
        ref = entry.reference(w, h)
        errors = {}
        for pane in step["panes"]:
            with Render(scene, Settings(**pane["settings"], width=w, height=h, threads=1)) as r:
                r.step(pane["target_spp"])
                errors[pane["settings"].get("mistake")] = metrics.relmse(r.mean(), ref)
        right = errors.pop(None)
        for bug, wrong in errors.items():
            assert wrong > LECTURE_FACTOR * right, (step["title"], bug, wrong, right)
