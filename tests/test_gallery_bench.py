"""bench/gallery.py on a folder of small scenes: one that loads and matches Mitsuba 3 (a
glowing ball before a constant sky, seen directly: both renderers only place samples in
the pixels, so the 1 % bar and the relMSE ratio hold at a few spp), one that fails to load (a
missing mesh) and one that must be refused (the stokes integrator)."""
from __future__ import annotations

import contextlib
import io
import json

import pytest

from conftest import ROOT

pytest.importorskip("mitsuba")
pytestmark = pytest.mark.slow          # two renderers and a subprocess: about 10 s (30 s loaded)

BALL = """<scene version="3.0.0">
    <default name="spp" value="4"/>
    <integrator type="path"><integer name="max_depth" value="1"/></integrator>
    <sensor type="perspective"><float name="fov" value="30"/>
        <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        <film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="48"/>
            <rfilter type="box"/></film></sensor>
    <emitter type="constant"><rgb name="radiance" value="0.8"/></emitter>
    <shape type="sphere"><emitter type="area"><rgb name="radiance" value="0.3, 0.5, 0.7"/></emitter></shape>
</scene>"""


def test_gallery_table(tmp_path):
    import sys
    sys.path.insert(0, str(ROOT))
    from bench import gallery
    scenes = tmp_path / "docs" / "scenes"
    scenes.mkdir(parents=True)
    (scenes / "ball.xml").write_text(BALL)
    (scenes / "nomesh.xml").write_text(BALL.replace(
        "</scene>", '<shape type="obj"><string name="filename" value="none.obj"/></shape></scene>'))
    (scenes / "polar.xml").write_text(BALL.replace('<integrator type="path">',
                                                   '<integrator type="stokes">'))
    (tmp_path / "refuse.txt").write_text("polar\n")
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
        gallery.main([str(tmp_path), "ball", "nomesh", "--refused-file", str(tmp_path / "refuse.txt"),
                      "--resolution", "32x24", "--spp", "64", "--ref-spp", "1024", "--passes", "2",
                      "--cache", str(tmp_path / "cache"), "--json", str(tmp_path / "rows.json")])
    table = out.getvalue()
    rows = json.loads((tmp_path / "rows.json").read_text())
    ball, nomesh = rows["rows"]
    assert ball["loads"] and ball["verdict"] == "MATCH", json.dumps(ball)
    assert abs(ball["mean"]) < 0.01 and 0.6 < ball["ratio"] < 1.5
    assert not nomesh["loads"] and "obj file 'none.obj' not found" in nomesh["why"]
    assert rows["refused"] == [{"scene": "polar", "refused": True, "clear": True, "why": rows[
        "refused"][0]["why"]}] and "outside PathLab's domain" in rows["refused"][0]["why"]
    assert "| ball | yes |" in table and "1 scenes to refuse: 1 refused clearly" in table
    assert list((tmp_path / "cache").glob("ball-*.npy"))              # the reference is kept


def test_gallery_efficiency_table(tmp_path):
    """bench/gallery_efficiency.py on the ball: both renderers' relMSE at equal spp, net of
    the reference's floor, their seconds, and the efficiency ratio of the two; the table
    row and the median say what was measured."""
    import sys
    sys.path.insert(0, str(ROOT))
    from bench import gallery_efficiency
    scenes = tmp_path / "docs" / "scenes"
    scenes.mkdir(parents=True)
    (scenes / "ball.xml").write_text(BALL)
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
        gallery_efficiency.main([str(tmp_path), "ball", "--resolution", "32x24", "--spp", "16",
                                 "--ref-spp", "256", "--passes", "4", "--rounds", "2",
                                 "--cache", str(tmp_path / "cache"), "--json", str(tmp_path / "g.json")])
    g = json.loads((tmp_path / "g.json").read_text())
    (row,) = g["rows"]
    P, M = row["PathLab"], row["Mitsuba"]
    assert len(row["runs"]["PathLab"]) == len(row["runs"]["Mitsuba"]) == 2
    assert 0 < row["floor"] < P["relmse"] and P["relmse_net"] == P["relmse"] - row["floor"]
    # the same estimator (camera rays onto an emitter and a sky): the same error, within noise
    assert 0.5 < row["relmse_ratio"] < 2, row
    assert P["seconds"] > 0 and M["seconds"] > 0 and P["cpu_seconds"] > 0
    expected = (M["relmse_net"] * M["seconds"]) / (P["relmse_net"] * P["seconds"])
    assert row["ratio"] == pytest.approx(expected) and g["median"] == pytest.approx(row["ratio"])
    assert "| ball |" in out.getvalue() and "Median efficiency ratio over 1 scenes" in out.getvalue()
    assert list((tmp_path / "cache").glob("ball-*-stderr.npy"))       # the reference's error is kept
