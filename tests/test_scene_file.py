"""The scene file as Mitsuba 3's parser reads it: <path> search folders, $name in any
attribute (type too), references to any top-level object (before or after it, through an
<alias>), objects that nothing uses left unbuilt, and plugins outside PathLab's domain refused
with the plugin, the file, the line and what to do.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from renderer.errors import SceneError
from renderer.scene.loader import load_description

from test_include import scene, write

def triangle(path: Path, size: float) -> Path:
    return write(path, f"v 0 0 0\nv {size} 0 0\nv 0 {size} 0\nf 1 2 3\n")


def mesh_sizes(d):
    return {s.id: float(s.mesh.vertices.max()) for s in d.shapes}


# =========================================================================== <path> ==

def test_path_folders_come_before_the_files_own_folder_the_last_first(tmp_path):
    """As Mitsuba's file resolver: each <path> is put in front of the others, and all of them
    in front of the scene file's own folder."""
    triangle(tmp_path / "p1" / "q.obj", 2)
    triangle(tmp_path / "p2" / "q.obj", 3)
    triangle(tmp_path / "q.obj", 4)
    triangle(tmp_path / "p1" / "only1.obj", 5)
    triangle(tmp_path / "here.obj", 6)
    obj = '<shape type="obj" id="{}"><string name="filename" value="{}"/></shape>'
    main = write(tmp_path / "main.xml", scene(
        '<path value="p1"/><path value="p2"/>' + obj.format("q", "q.obj")
        + obj.format("only1", "only1.obj") + obj.format("here", "here.obj")))
    assert mesh_sizes(load_description(main)) == {"q": 3, "only1": 5, "here": 6}


def test_path_finds_includes_and_is_relative_to_its_file(tmp_path):
    """A gallery scene's layout: docs/scenes/NAME.xml says <path value="../../common"/> and
    includes include/part.xml, whose own <path> and meshes resolve through the same folders."""
    triangle(tmp_path / "common" / "meshes" / "m.obj", 7)
    write(tmp_path / "docs" / "scenes" / "include" / "part.xml",
          '<scene version="3.0.0"><path value="../../common"/><shape type="obj" id="m">'
          '<string name="filename" value="meshes/m.obj"/></shape></scene>')
    main = write(tmp_path / "docs" / "scenes" / "main.xml", scene(
        '<path value="../../common"/><include filename="include/part.xml"/>'))
    assert mesh_sizes(load_description(main)) == {"m": 7}


@pytest.mark.parametrize("body, message", [
    ('<path value="nowhere"/>', "folder 'nowhere' not found"),
    ('<path value=""/>', "empty"),
    ('<path/>', "missing attribute 'value'"),
    ('<shape type="sphere"><path value="."/></shape>', "directly inside the <scene>"),
])
def test_bad_path(tmp_path, body, message):
    with pytest.raises(SceneError, match=message) as e:
        load_description(write(tmp_path / "main.xml", scene(body)))
    assert "main.xml:2" in str(e.value)


def test_mitsuba_resolves_the_same_files(tmp_path):
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    triangle(tmp_path / "a" / "q.obj", 2)
    triangle(tmp_path / "b" / "q.obj", 3)
    triangle(tmp_path / "b" / "r.obj", 5)
    triangle(tmp_path / "r.obj", 4)
    main = write(tmp_path / "main.xml", scene(
        '<path value="a"/><path value="b"/>'
        '<shape type="obj" id="q"><string name="filename" value="q.obj"/></shape>'
        '<shape type="obj" id="r"><string name="filename" value="r.obj"/></shape>'))
    theirs = {s.id(): float(np.max(np.array(s.bbox().max))) for s in mi.load_file(str(main)).shapes()}
    assert mesh_sizes(load_description(main)) == theirs == {"q": 3, "r": 5}


# ======================================================= $name and references ==

def test_a_parameter_may_name_the_plugin_type(tmp_path):
    main = write(tmp_path / "main.xml", scene(
        '<default name="integrator" value="path"/><integrator type="$integrator">'
        '<integer name="max_depth" value="$depth"/></integrator>'))
    d = load_description(main, {"depth": "3"})
    assert d.integrator.max_depth == 3


def test_any_top_level_object_may_be_named_before_or_after_it(tmp_path):
    """A sensor naming its sampler and film declared after it, the film its filter, a shape
    its BSDF and its area emitter after it (the tutorials' and gallery's layouts)."""
    main = write(tmp_path / "main.xml", scene(
        '<shape type="sphere" id="ball"><ref id="white"/><ref id="lamp"/></shape>'
        '<bsdf type="diffuse" id="w"><rgb name="reflectance" value="0.25"/></bsdf>'
        '<alias id="w" as="white"/>'
        '<emitter type="area" id="lamp"><rgb name="radiance" value="2"/></emitter>'
        '<film type="hdrfilm" id="film"><integer name="width" value="8"/>'
        '<integer name="height" value="6"/><ref id="flt"/></film>'
        '<rfilter type="box" id="flt"/>'
        '<sampler type="independent" id="smp"><integer name="sample_count" value="9"/></sampler>',
        sensor='<sensor type="perspective"><ref id="smp"/><ref id="film"/></sensor>'))
    d = load_description(main)
    s = d.sensor
    assert (s.width, s.height, s.spp, s.rfilter) == (8, 6, 9, "box")
    ball = d.shapes[0]
    np.testing.assert_allclose(ball.bsdf.params["reflectance"], 0.25)
    np.testing.assert_allclose(ball.emitter.radiance, 2)
    assert d.warnings == []


def test_objects_nothing_uses_are_not_built_and_only_warned_about(tmp_path):
    """An unused BSDF of a type PathLab lacks, a texture whose image does not exist, a
    volume and a medium: the scene still loads, with one warning each."""
    main = write(tmp_path / "main.xml", scene(
        '<bsdf type="principled" id="fancy"/>'
        '<texture type="bitmap" id="img"><string name="filename" value="missing.png"/></texture>'
        '<volume type="gridvolume" id="vol"/><medium type="homogeneous" id="fog"/>'
        '<bsdf type="diffuse"/><shape type="sphere"/>'))
    d = load_description(main)
    assert len(d.shapes) == 1
    assert len(d.warnings) == 5, d.warnings
    anonymous, fancy, img, vol, fog = d.warnings
    assert "main.xml:2" in fancy and "never used" in fancy and "'principled'" in fancy
    assert "not built" in img and "<volume" in vol and "<medium" in fog
    assert "without an id" in anonymous


@pytest.mark.parametrize("body, message", [
    ('<bsdf type="twosided" id="a"><ref id="b"/></bsdf><bsdf type="twosided" id="b">'
     '<ref id="a"/></bsdf><shape type="sphere"><ref id="a"/></shape>',
     "circular reference: a -> b -> a"),
    ('<emitter type="area" id="e"/><shape type="sphere"><ref id="e"/></shape>'
     '<shape type="sphere"><ref id="e"/></shape>', "already belongs to the shape at line 2"),
    ('<emitter type="area" id="e"/>', "not used by any shape"),
    ('<shape type="sphere"><ref id="inner"/></shape><shape type="sphere">'
     '<bsdf type="diffuse" id="inner"/></shape>', "which is read after this reference"),
    ('<sampler type="independent" id="s"/><shape type="sphere"><ref id="s"/></shape>',
     "cannot contain 's', a <sampler>"),
    ('<alias id="nobody" as="x"/>', "alias of unknown id 'nobody'"),
    ('<medium type="homogeneous" id="fog"/><shape type="sphere"><ref name="interior" '
     'id="fog"/></shape>', "<medium> is outside PathLab's domain: it needs participating media"),
])
def test_reference_errors(tmp_path, body, message):
    with pytest.raises(SceneError, match=message) as e:
        load_description(write(tmp_path / "main.xml", scene(body)))
    assert "main.xml:2" in str(e.value)


# ============================================================= outside the domain ==

@pytest.mark.parametrize("body, plugin", [
    ('<integrator type="stokes"><integrator type="path"/></integrator>', 'integrator type="stokes"'),
    ('<integrator type="aov"/>', 'integrator type="aov"'),
    ('<integrator type="volpath"/>', 'integrator type="volpath"'),
    ('<shape type="sphere"><bsdf type="pplastic"/></shape>', 'bsdf type="pplastic"'),
    ('<shape type="sphere"><bsdf type="polarizer"/></shape>', 'bsdf type="polarizer"'),
    ('<shape type="sphere"><bsdf type="measured_polarized"/></shape>',
     'bsdf type="measured_polarized"'),
    ('<shape type="sphere"><bsdf type="hair"/></shape>', 'bsdf type="hair"'),
    ('<shape type="linearcurve"/>', 'shape type="linearcurve"'),
    ('<shape type="bsplinecurve"/>', 'shape type="bsplinecurve"'),
    ('<shape type="sdfgrid"/>', 'shape type="sdfgrid"'),
    ('<shape type="instance"/>', 'shape type="instance"'),
    ('<shape type="sphere"><medium type="homogeneous" name="interior"/></shape>', "medium"),
])
def test_out_of_domain_plugins_are_refused_with_what_to_do(tmp_path, body, plugin):
    with pytest.raises(SceneError) as e:
        load_description(write(tmp_path / "main.xml", scene(body)))
    message = str(e.value)
    assert "main.xml:2" in message and plugin in message, message
    assert "outside PathLab's domain: it needs" in message and "; " in message.split("needs")[1]


# ====================================================== the README's plugin list ==

def test_the_readmes_plugin_list_is_current():
    from renderer.scene import readme as specs
    readme = (Path(__file__).resolve().parent.parent / "README.md").read_text(encoding="utf-8")
    assert specs.readme_section() in readme, \
        "the README's list of plugins is stale: run python -m renderer.scene.readme README.md"
    assert "`serialized`" in specs.plugin_list() and "`thinlens`" in specs.plugin_list()


def test_a_missing_mesh_says_where_it_was_looked_for(tmp_path):
    (tmp_path / "extra").mkdir()
    main = write(tmp_path / "main.xml", scene(
        '<path value="extra"/><shape type="serialized"><string name="filename" '
        'value="meshes/m.serialized"/></shape>'))
    with pytest.raises(SceneError, match=r"serialized file 'meshes/m.serialized' not found "
                                         r"\(looked in .*extra, .*\)") as e:
        load_description(main)
    assert "main.xml:2" in str(e.value)
