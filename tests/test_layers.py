"""Public names only across layers: server/ and pathlab/ use nothing of the engine but the
names in renderer.__all__ (and, of the sub-namespaces listed there, their own __all__), and
pathlab uses the server through server.__all__ alone (server.serve, server.LIMITS). Read from the source (AST):
every import and every attribute taken of an imported engine module."""
from __future__ import annotations

import ast
import importlib
import types

import pytest

import renderer
import server

from common import ROOT

LAYERS = ("server", "pathlab")


def sources():
    for layer in LAYERS:
        for path in sorted((ROOT / layer).rglob("*.py")):
            yield path.relative_to(ROOT), ast.parse(path.read_text(encoding="utf-8"))


def public(module) -> set:
    return set(getattr(module, "__all__", ()))


def namespace(name: str):
    """The sub-namespace renderer.NAME if __all__ lists it as a module, else None."""
    if name in public(renderer) and isinstance(getattr(renderer, name), types.ModuleType):
        return getattr(renderer, name)
    return None


def engine_uses(tree):
    """(line, what is used, whether it is public) for every use of the engine in a module."""
    modules = {}                            # local name -> the engine module it is bound to
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                top, _, rest = a.name.partition(".")
                if top != "renderer":
                    continue
                sub = namespace(rest) if rest else renderer
                yield node.lineno, a.name, sub is not None
                if sub is not None:
                    modules[a.asname or (a.name if rest else "renderer")] = sub
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module and (
                node.module == "renderer" or node.module.startswith("renderer.")):
            rest = node.module.partition(".")[2]
            source = namespace(rest) if rest else renderer
            for a in node.names:
                ok = source is not None and a.name in public(source)
                yield node.lineno, f"{node.module}.{a.name}", ok
                if ok and source is renderer and namespace(a.name) is not None:
                    modules[a.asname or a.name] = namespace(a.name)
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id in modules:
            module = modules[node.value.id]
            yield node.lineno, f"{module.__name__}.{node.attr}", node.attr in public(module)


def test_the_engines_public_names_exist():
    assert public(renderer) and "Settings" in public(renderer)
    for name in public(renderer):
        value = getattr(renderer, name)
        if isinstance(value, types.ModuleType):
            assert public(value), f"renderer.{name} is listed as a namespace but has no __all__"
            for inner in public(value):
                getattr(value, inner)


@pytest.mark.parametrize("path, tree", list(sources()), ids=lambda v: str(v) if not isinstance(v, ast.AST) else "")
def test_server_and_pathlab_use_only_the_engines_public_names(path, tree):
    private = [f"{path}:{line}: {what}" for line, what, ok in engine_uses(tree) if not ok]
    assert not private, "not in renderer.__all__ (or its namespace's __all__):\n" + "\n".join(private)


def test_the_check_sees_a_private_name():
    """The check itself: an internal module, a name outside __all__, an attribute of one."""
    tree = ast.parse("import renderer\nfrom renderer.film import Film\nfrom renderer import metrics\n"
                     "from renderer import rng\nrenderer.integrator\nmetrics.relmse\nmetrics._f64\n"
                     "from renderer.warptest import run_routine\n")
    verdicts = {what: ok for _, what, ok in engine_uses(tree)}
    assert verdicts == {"renderer": True, "renderer.film.Film": False, "renderer.metrics": True,
                        "renderer.rng": False, "renderer.integrator": False,
                        "renderer.metrics.relmse": True, "renderer.metrics._f64": False,
                        "renderer.warptest.run_routine": True}


def test_pathlab_uses_the_server_through_its_public_names():
    """pathlab starts the server by server.serve and reads its limits' defaults (server.LIMITS),
    nothing below the package's __all__."""
    uses = []
    for path, tree in sources():
        if path.parts[0] != "pathlab":
            continue
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module and node.module.split(".")[0] == "server":
                uses.append(f"from {node.module} import ...")
            elif isinstance(node, ast.Import):
                uses += [a.name for a in node.names if a.name.split(".")[0] == "server" and a.name != "server"]
            elif (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)
                  and node.value.id == "server"):
                uses.append(f"server.{node.attr}")
    assert "server.serve" in uses and "server.LIMITS" in uses
    assert all(u.startswith("server.") and u.split(".")[1] in public(server) for u in uses), uses
    assert callable(importlib.import_module("server").serve)


# What bench/ takes from below the engine's and the server's public names, file by file: the
# list and its reasons are in bench/README.md ("What the scripts take from below the public API").
BENCH_INTERNALS = {
    "bare.py": {"renderer.lights.selection.selection_weights", "renderer.vec.dot", "renderer.vec.onb",
                "renderer.wavefront.scatter_add"},
    "gallery.py": {"renderer.scene.loader.load_description"},
    "gen.py": {"renderer.scene.compile.Scene", "renderer.scene.description.EmitterDesc",
               "renderer.scene.description.MeshData", "renderer.scene.description.ShapeDesc",
               "renderer.scene.description.Source", "renderer.scene.loader.load_description",
               "renderer.scene.transform"},
    "heavy.py": {"renderer.scene.Scene", "renderer.scene.compile.Scene", "renderer.scene.load_description",
                 "server.protocol"},
    "light_selection.py": {"renderer.lights.WALK_DEPTH", "renderer.lights.selection.AliasTable",
                           "renderer.lights.tree.LightBounds", "renderer.lights.tree.LightTree"},
    "pathlab_job.py": {"renderer.workers", "renderer.workers.tune_allocator"},
}


def test_bench_goes_below_the_public_names_only_where_its_readme_says():
    found = {}
    for path in sorted((ROOT / "bench").glob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        uses = {what for _, what, ok in engine_uses(tree) if not ok}
        uses |= {node.module for node in ast.walk(tree) if isinstance(node, ast.ImportFrom)
                 and node.level == 0 and node.module and node.module.startswith("server.")}
        if uses:
            found[path.name] = uses
    assert found == BENCH_INTERNALS, "update BENCH_INTERNALS and bench/README.md's list with the reason"
    readme = (ROOT / "bench" / "README.md").read_text(encoding="utf-8")
    assert all(f"- `{name}`:" in readme for name in BENCH_INTERNALS)
