"""<include>, <default>, $name and -D, as Mitsuba 3's parser (src/core/parser.cpp) has them.

* An included <scene>'s children are spliced where the <include> stands (at the top level or
  inside a plugin); a file whose root is one plugin element is that element; the file is
  found relative to the including file; includes nest; what they define is shared.
* Defaults are visible inside included files and after them, the caller's -D values win,
  the first <default> of a name wins when an included file repeats it, `$name` works in any
  attribute (the include's filename too), `\\$` is a literal dollar, an undefined `$name` is
  a clear error.
* A cycle, a chain deeper than 16 files, a bomb of files including each other twice, a
  missing or broken file: one SceneError naming the file and the line.
* The same scene files loaded by Mitsuba 3 give the same shapes (skipped without mitsuba).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from renderer.errors import SceneError
from renderer.scene import xml
from renderer.scene.loader import load_description

SENSOR = """<sensor type="perspective"><film type="hdrfilm"><integer name="width" value="4"/>
    <integer name="height" value="4"/><rfilter type="box"/></film></sensor>"""


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def scene(body: str, sensor: str = SENSOR) -> str:
    return f'<scene version="3.0.0">{sensor}{body}</scene>'


def part(body: str) -> str:
    return f'<scene version="3.0.0">{body}</scene>'


def radii(d):
    return {s.id: s.radius for s in d.shapes}


# ======================================================================== splicing ==

def test_included_scene_is_spliced_in_place(tmp_path):
    write(tmp_path / "parts" / "balls.xml", part(
        '<bsdf type="conductor" id="metal"/>'
        '<shape type="sphere" id="b"><float name="radius" value="2"/><ref id="metal"/></shape>'))
    main = write(tmp_path / "main.xml", scene(
        '<shape type="sphere" id="a"/><include filename="parts/balls.xml"/>'
        '<shape type="sphere" id="c"><ref id="metal"/></shape>'))
    d = load_description(main)
    assert [s.id for s in d.shapes] == ["a", "b", "c"]            # document order
    assert d.shapes[1].radius == 2 and d.shapes[2].bsdf.type == "conductor"
    # errors and records point at the file an element came from
    assert d.shapes[1].source.file.endswith("balls.xml") and d.shapes[1].source.line == 1
    assert d.shapes[0].source.file == str(main)


def test_include_inside_a_plugin_and_a_plugin_root(tmp_path):
    """Mitsuba 3 also includes a file whose root is one plugin element (with a version),
    and an include may stand inside a plugin."""
    write(tmp_path / "gold.xml", '<bsdf version="3.0.0" type="roughconductor">'
                                 '<string name="material" value="Au"/></bsdf>')
    write(tmp_path / "glass.xml", part('<bsdf type="dielectric"/>'))
    main = write(tmp_path / "main.xml", scene(
        '<shape type="sphere" id="a"><include filename="gold.xml"/></shape>'
        '<shape type="sphere" id="b"><include filename="glass.xml"/></shape>'))
    d = load_description(main)
    assert [s.bsdf.type for s in d.shapes] == ["roughconductor", "dielectric"]


def test_nested_includes_resolve_relative_to_the_including_file(tmp_path):
    write(tmp_path / "a" / "b" / "inner.xml", part('<shape type="sphere" id="inner"/>'))
    write(tmp_path / "a" / "middle.xml", part('<include filename="b/inner.xml"/>'
                                              '<shape type="sphere" id="middle"/>'))
    main = write(tmp_path / "main.xml", scene('<include filename="a/middle.xml"/>'))
    assert [s.id for s in load_description(main).shapes] == ["inner", "middle"]


def test_mesh_in_an_included_file_is_found_beside_it(tmp_path):
    write(tmp_path / "meshes" / "tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    write(tmp_path / "meshes" / "meshes.xml", part(
        '<shape type="obj" id="t"><string name="filename" value="tri.obj"/></shape>'))
    main = write(tmp_path / "main.xml", scene('<include filename="meshes/meshes.xml"/>'))
    assert load_description(main).shapes[0].mesh.faces.shape == (1, 3)


def test_a_file_may_be_included_twice_if_its_ids_differ(tmp_path):
    write(tmp_path / "ball.xml", part('<shape type="sphere"><float name="radius" value="$r"/>'
                                      '</shape>'))
    main = write(tmp_path / "main.xml", scene(
        '<default name="r" value="1"/><include filename="ball.xml"/>'
        '<include filename="ball.xml"/>'))
    assert [s.radius for s in load_description(main).shapes] == [1, 1]


def test_duplicate_id_across_files_names_both(tmp_path):
    write(tmp_path / "part.xml", part('<bsdf type="diffuse" id="m"/>'))
    main = write(tmp_path / "main.xml", scene('<bsdf type="diffuse" id="m"/>'
                                              '<include filename="part.xml"/>'))
    with pytest.raises(SceneError, match="duplicate id 'm'") as e:
        load_description(main)
    assert "part.xml:1" in str(e.value) and "main.xml:2" in str(e.value)


# ==================================================================== parameters ==

def test_defaults_are_shared_with_included_files(tmp_path):
    write(tmp_path / "part.xml", part(
        '<default name="inner" value="0.25"/>'
        '<shape type="sphere" id="p"><float name="radius" value="$outer"/></shape>'))
    main = write(tmp_path / "main.xml", scene(
        '<default name="outer" value="0.5"/><include filename="part.xml"/>'
        '<shape type="sphere" id="m"><float name="radius" value="$inner"/></shape>'))
    assert radii(load_description(main)) == {"p": 0.5, "m": 0.25}
    assert radii(load_description(main, {"outer": "3", "inner": "4"})) == {"p": 3, "m": 4}


def test_first_default_wins_over_an_included_files(tmp_path):
    """As in Mitsuba, an included file may declare a default the scene already has; the
    earlier value stays (within one file a repeated default is an error)."""
    write(tmp_path / "part.xml", part('<default name="r" value="9"/>'
                                      '<shape type="sphere" id="p"><float name="radius" '
                                      'value="$r"/></shape>'))
    main = write(tmp_path / "main.xml", scene('<default name="r" value="2"/>'
                                              '<include filename="part.xml"/>'))
    assert radii(load_description(main)) == {"p": 2}


def test_parameter_in_any_attribute_and_in_the_filename(tmp_path):
    write(tmp_path / "variants" / "big.xml", part(
        '<shape type="$kind" id="$name"><float name="$param" value="5"/></shape>'))
    main = write(tmp_path / "main.xml", scene(
        '<default name="variant" value="big"/><default name="kind" value="sphere"/>'
        '<default name="name" value="ball"/><default name="param" value="radius"/>'
        '<include filename="variants/$variant.xml"/>'))
    assert radii(load_description(main)) == {"ball": 5}
    with pytest.raises(SceneError, match="included file 'variants/small.xml' not found"):
        load_description(main, {"variant": "small"})


def test_escaped_dollar_is_literal(tmp_path):
    main = write(tmp_path / "main.xml", scene(
        '<default name="x" value="1"/><shape type="sphere" id="a\\$x"/>'))
    assert [s.id for s in load_description(main).shapes] == ["a$x"]


def test_undefined_parameter_in_an_included_file(tmp_path):
    write(tmp_path / "part.xml", part('\n<shape type="sphere"><float name="radius" '
                                      'value="$nope"/></shape>'))
    main = write(tmp_path / "main.xml", scene('<include filename="part.xml"/>'))
    with pytest.raises(SceneError, match=r"undefined parameter '\$nope'") as e:
        load_description(main)
    assert e.value.file.endswith("part.xml") and e.value.line == 2
    assert "-D nope=" in str(e.value)


# ========================================================================== errors ==

def test_cycle_through_two_files(tmp_path):
    write(tmp_path / "b.xml", part('\n<include filename="a.xml"/>'))
    write(tmp_path / "a.xml", part('<include filename="b.xml"/>'))
    main = write(tmp_path / "main.xml", scene('<include filename="a.xml"/>'))
    with pytest.raises(SceneError, match="include cycle: main.xml -> a.xml -> b.xml -> a.xml") as e:
        load_description(main)
    assert e.value.file.endswith("b.xml") and e.value.line == 2


def test_seventeen_files_deep_is_refused(tmp_path):
    for k in range(1, 18):
        nxt = f'<include filename="f{k + 1}.xml"/>' if k < 17 else ""
        write(tmp_path / f"f{k}.xml", part(f'<shape type="sphere" id="s{k}"/>{nxt}'))
    main = write(tmp_path / "main.xml", scene('<include filename="f1.xml"/>'))
    with pytest.raises(SceneError, match="more than 16 files deep") as e:
        load_description(main)
    assert e.value.file.endswith("f16.xml")
    # sixteen deep is fine
    write(tmp_path / "f16.xml", part('<shape type="sphere" id="s16"/>'))
    assert len(load_description(main).shapes) == 16


def test_include_bomb_is_bounded(tmp_path):
    """Ten files each including the next twice would read 2^10 files: the scene's count of
    included files stops it early, in about the time of a small scene."""
    for k in range(10):
        nxt = f'<include filename="b{k + 1}.xml"/>' * 2 if k < 9 else '<bsdf type="diffuse"/>'
        write(tmp_path / f"b{k}.xml", part(nxt))
    main = write(tmp_path / "main.xml", scene('<include filename="b0.xml"/>' * 4))
    with pytest.raises(SceneError, match=f"more than {xml.MAX_INCLUDED_FILES} files"):
        load_description(main)


def test_nesting_counts_through_includes(tmp_path):
    deep = "".join("<transform name=\"t\">" for _ in range(20)) + "".join(
        "</transform>" for _ in range(20))
    write(tmp_path / "deep.xml", part(f'<shape type="sphere">{deep}</shape>'))
    body = '<include filename="deep.xml"/>'
    for _ in range(12):
        body = f'<shape type="sphere">{body}</shape>'
    main = write(tmp_path / "main.xml", scene(body))
    with pytest.raises(SceneError, match="nested more than 32 levels deep through this include"):
        load_description(main)


@pytest.mark.parametrize("text, message, where", [
    ("<scene version=\"3.0.0\"><shape type=\"sphere\"", "malformed XML", "part.xml:1"),
    ("<scene><shape type=\"sphere\"/></scene>", "needs a version attribute", "part.xml:1"),
    ("<scene version=\"0.5.0\"/>", "version 0.5.0 is not supported", "part.xml:1"),
    ("", "file is empty", "part.xml"),
    ("<scene version=\"3.0.0\"><sensor type=\"perspective\"/></scene>", "only one <sensor>",
     "part.xml:1"),
])
def test_broken_included_file(tmp_path, text, message, where):
    write(tmp_path / "part.xml", text)
    main = write(tmp_path / "main.xml", scene('<include filename="part.xml"/>'))
    with pytest.raises(SceneError, match=message) as e:
        load_description(main)
    assert where in str(e.value)


@pytest.mark.parametrize("element, message", [
    ('<include/>', "missing attribute 'filename'"),
    ('<include filename=""/>', "filename is empty"),
    ('<include filename="x.xml" id="a"/>', "unexpected attribute 'id'"),
    ('<include filename="."/>', "is a directory"),
])
def test_bad_include_element(tmp_path, element, message):
    main = write(tmp_path / "main.xml", scene(element))
    with pytest.raises(SceneError, match=message) as e:
        load_description(main)
    assert "main.xml:2" in str(e.value)


# ================================================================ against Mitsuba 3 ==

def test_mitsuba_reads_the_same_scene(tmp_path):
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    write(tmp_path / "sub" / "part.xml", part(
        '<default name="inner" value="0.25"/>'
        '<shape type="sphere" id="s1"><float name="radius" value="$r"/></shape>'
        '<include filename="deeper.xml"/>'))
    write(tmp_path / "sub" / "deeper.xml", part(
        '<shape type="sphere" id="s3"><float name="radius" value="$inner"/>'
        '<include filename="../mat.xml"/></shape>'))
    write(tmp_path / "mat.xml", '<bsdf version="3.0.0" type="conductor"/>')
    main = write(tmp_path / "main.xml", scene(
        '<default name="r" value="0.5"/><include filename="sub/$part.xml"/>'
        '<shape type="sphere" id="s2"><float name="radius" value="$inner"/></shape>'))
    for params in ({"part": "part"}, {"part": "part", "r": "2"}):
        ours = load_description(main, params)
        theirs = mi.load_file(str(main), **params)
        got = {s.id: s.radius for s in ours.shapes}
        want = {s.id(): float(np.asarray(s.bbox().extents())[0]) / 2 for s in theirs.shapes()}
        assert got.keys() == want.keys()
        for k in got:
            assert got[k] == pytest.approx(want[k], rel=1e-6), (k, params)
        assert [s.bsdf.type for s in ours.shapes if s.id == "s3"] == ["conductor"]


# ============================================================= -D on the command line ==

def cli(args):
    """pathlab.cli.main(ARGS) in this process: (exit status, stderr)."""
    import contextlib
    import io

    from pathlab.cli import main
    err = io.StringIO()
    code = 0
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
        try:
            main([str(a) for a in args])
        except SystemExit as e:
            code = e.code if isinstance(e.code, int) else 1
    return code, err.getvalue()


def test_cli_defines(tmp_path):
    """-D NAME=VALUE as mitsuba's: it overrides the <default> (in an included file too), a
    value may hold '=', an undefined $name or a malformed -D is one clear line."""
    import json
    write(tmp_path / "part.xml", part('<shape type="sphere"><float name="radius" value="$r"/>'
                                      '<bsdf type="diffuse"><string name="$key" value="x"/>'
                                      '</bsdf></shape>'))
    main = write(tmp_path / "main.xml", scene(
        '<default name="r" value="1"/><default name="key" value="unused_name"/>'
        '<include filename="part.xml"/>', SENSOR.replace('value="4"', 'value="$size"')))
    out = tmp_path / "out.npy"
    code, err = cli(["render", main, "--spp", 1, "--out", out, "-D", "size=3", "-D",
                     "key=id"])
    # <string name="id"> is no parameter of diffuse: the -D value reached the included file
    assert code == 2 and "unknown parameter 'id'" in err and "part.xml:1" in err, err
    write(tmp_path / "part.xml", part('<shape type="sphere"><float name="radius" value="$r"/>'
                                      '</shape>'))
    code, err = cli(["render", main, "--spp", 1, "--out", out, "-D", "size=3", "-D", "r=2"])
    assert code == 0, err
    assert np.load(out).shape == (3, 3, 3)
    assert json.loads(out.with_suffix(".json").read_text())["defines"] == {"size": "3", "r": "2"}
    code, err = cli(["render", main, "--spp", 1, "--out", out])
    assert code == 2 and "undefined parameter '$size'" in err and "-D size=" in err
    code, err = cli(["render", main, "--spp", 1, "--out", out, "-D", "size"])
    assert code == 2 and "'size' is not NAME=VALUE" in err
    code, err = cli(["render", main, "--spp", 1, "--out", out, "-D", "=3"])
    assert code == 2 and "invalid default name" in err


def test_unused_define_warns(tmp_path):
    main = write(tmp_path / "main.xml", scene('<default name="r" value="1"/>'
                                              '<shape type="sphere"/>'))
    d = load_description(main, {"r": "2", "typo": "3"})
    assert len(d.warnings) == 2
    assert all("never used" in w for w in d.warnings)
    assert any("typo=3" in w for w in d.warnings) and any("r=2" in w for w in d.warnings)


def test_included_root_must_be_a_scene_or_a_plugin(tmp_path):
    write(tmp_path / "page.xml", '<html version="3.0.0"><body/></html>')
    main = write(tmp_path / "main.xml", scene('<include filename="page.xml"/>'))
    with pytest.raises(SceneError, match="root element of an included file is <html>") as e:
        load_description(main)
    assert "page.xml:1" in str(e.value)


def test_include_name_names_an_included_plugin(tmp_path):
    """<include name=...> gives the included plugin element its parameter name (Mitsuba 3)."""
    write(tmp_path / "front.xml", '<bsdf version="3.0.0" type="conductor"/>')
    main = write(tmp_path / "main.xml", scene(
        '<bsdf type="twosided" id="two"><include filename="front.xml" name="front"/></bsdf>'
        '<shape type="sphere"><ref id="two"/></shape>'))
    d = load_description(main)
    assert d.shapes[0].bsdf.type == "twosided" and d.shapes[0].bsdf.nested[0].type == "conductor"
