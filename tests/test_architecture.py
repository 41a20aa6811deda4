"""docs/ARCHITECTURE.md tells the truth about the tree: every file, module, class, function and
attribute it names exists where it says, and it names every module of the engine, the server,
the application, the page and the benchmarks.

What the document cites is what stands between backticks, and the paths of its diagram:
* a path (`renderer/scene/`, `lights/area.py`, `connection.js`) must be a file or folder of the
  repository, written from the repository's root, or from the folder of a path cited before it
  in the same section, or from one of the top folders (renderer/, server/, web/, ...);
* a dotted name is looked up in the code (read by its syntax tree, nothing imported):
  `renderer.metrics.relmse` from the package down, `metrics.relmse` in a module of that name,
  `Materials.tint_at` among the members of a class of that name (its methods, properties, class
  attributes and the attributes its methods set on self); `name()` is the name;
* a bare name (`direct`, `is_delta`, `PLF1`, `set_pane`) must be defined in the Python code
  (a module, class, function or member of that name) or be a string of it or a name of the page's
  scripts (the messages and the frame's magic are strings);
* a call (`Render.step(n)`, `Render(..., parallel="threads")`) is its callee's name, and each
  keyword it shows must be a parameter of a function of the code;
* an option (`--estimator bsdf`) must be one that a `pathlab` command takes, a command
  (`pathlab serve`) one that it has, `python -m MODULE` a module of the tree, and a scene
  file's element (`<include>`) a string of the code.
Anything else between backticks fails the test, so that the document cites only what can be
checked.
"""
from __future__ import annotations

import ast
import functools
import re
from pathlib import Path

import pytest

from common import ROOT

DOC = ROOT / "docs" / "ARCHITECTURE.md"
PACKAGES = ("renderer", "server", "pathlab", "bench")
TOPS = (*PACKAGES, "web", "scenes", "tests", "docs")
PATH = re.compile(r"^[\w.-]+(/[\w.-]+)*/?$")
NAME = re.compile(r"^[A-Za-z_]\w*(\.[A-Za-z_]\w*)*(\(\))?$")
CALL = re.compile(r"^([A-Za-z_][\w.]*)\((.*)\)$")
FILE_SUFFIXES = (".py", ".js", ".html", ".css", ".json", ".md", ".png", ".toml", ".xml", ".npy")


def is_path(token: str) -> bool:
    return bool(PATH.match(token)) and (token.endswith("/") or token.endswith(FILE_SUFFIXES))


@functools.lru_cache(maxsize=None)
def python_files() -> tuple[Path, ...]:
    return tuple(p for top in PACKAGES for p in sorted((ROOT / top).rglob("*.py")))


@functools.lru_cache(maxsize=None)
def tree_of(path: Path) -> ast.Module:
    return ast.parse(path.read_text(encoding="utf-8"))


def module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def targets(node) -> list[str]:
    if isinstance(node, (ast.Assign, ast.AnnAssign, ast.AugAssign)):
        nodes = node.targets if isinstance(node, ast.Assign) else [node.target]
        return [n.id for t in nodes for n in ast.walk(t) if isinstance(n, ast.Name)]
    return []


def top_names(body: list[ast.stmt]) -> set[str]:
    """What a module defines, imports or lists in __all__ at its top level."""
    names = set()
    for node in body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            names |= {(a.asname or a.name).split(".")[0] for a in node.names}
        elif isinstance(node, (ast.If, ast.Try)):
            names |= top_names(node.body + node.orelse + getattr(node, "finalbody", [])
                               + [s for h in getattr(node, "handlers", []) for s in h.body])
        if "__all__" in targets(node):
            names |= {c.value for c in ast.walk(node.value) if isinstance(c, ast.Constant)}
        names |= set(targets(node))
    return names


def members(cls: ast.ClassDef) -> set[str]:
    """A class's methods, properties, class attributes, fields and the attributes it sets on self."""
    names = set()
    for node in cls.body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            names.add(node.name)
        names |= set(targets(node))
    for node in ast.walk(cls):
        if (isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Store)
                and isinstance(node.value, ast.Name) and node.value.id == "self"):
            names.add(node.attr)
    return names


@functools.lru_cache(maxsize=None)
def index():
    """modules: dotted name -> path; classes: name -> [members]; defined: every name defined;
    strings: every string constant of the Python code and every word of the page's scripts;
    parameters: every parameter name of a function."""
    modules, classes, defined, strings = {}, {}, set(), set()
    for path in python_files():
        tree = tree_of(path)
        modules[module_name(path)] = path
        for node in ast.walk(tree):
            if isinstance(node, ast.ClassDef):
                classes.setdefault(node.name, []).append(members(node))
                defined |= {node.name, *members(node)}
            elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                defined.add(node.name)
                PARAMETERS.update(a.arg for a in node.args.args + node.args.kwonlyargs)
            elif isinstance(node, ast.Constant) and isinstance(node.value, str):
                strings |= set(re.findall(r"[\w-]+", node.value))
            defined |= set(targets(node))
    for path in (ROOT / "web").iterdir():
        if path.suffix in (".js", ".html", ".json"):
            strings |= set(re.findall(r"[\w-]+", path.read_text(encoding="utf-8")))
    return modules, classes, defined, strings


def member_of_module(module: str, rest: list[str]) -> bool:
    modules, classes, _, _ = index()
    if not rest:
        return True
    sub = f"{module}.{rest[0]}"
    if sub in modules:
        return member_of_module(sub, rest[1:])
    tree = tree_of(modules[module])
    if rest[0] not in top_names(tree.body):
        return False
    if len(rest) == 1:
        return True
    cls = [n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == rest[0]]
    if cls:
        return len(rest) == 2 and rest[1] in members(cls[0])
    return any(rest[1] in m for m in classes.get(rest[0], []))      # a class the module imports


def name_exists(token: str) -> bool:
    modules, classes, defined, strings = index()
    parts = token.removesuffix("()").split(".")
    if len(parts) == 1:
        return parts[0] in defined or parts[0] in strings or any(m.split(".")[-1] == parts[0] for m in modules)
    if parts[0] in PACKAGES:
        head = next((".".join(parts[:k]) for k in range(len(parts), 0, -1) if ".".join(parts[:k]) in modules), None)
        return head is not None and member_of_module(head, parts[len(head.split(".")):])
    short = [m for m in modules if m.split(".")[-1] == parts[0]]
    if any(member_of_module(m, parts[1:]) for m in short):
        return True
    return len(parts) == 2 and any(parts[1] in m for m in classes.get(parts[0], []))


PARAMETERS: set[str] = set()


@functools.lru_cache(maxsize=None)
def cli():
    from pathlab.cli import cli
    return cli


@functools.lru_cache(maxsize=None)
def cli_options() -> set[str]:
    return {o for command in cli().commands.values() for p in command.params
            for o in (*p.opts, *p.secondary_opts)}


def call_exists(token: str) -> bool:
    callee, args = CALL.match(token).groups()
    index()
    keywords = re.findall(r"(\w+)=", args)
    return name_exists(callee) and all(k in PARAMETERS for k in keywords)


def sections() -> list[tuple[str, list[str], list[str]]]:
    """(heading, the tokens between backticks in order, the paths of its diagrams) per section."""
    out, heading, body, fenced = [], "", [], False
    text = DOC.read_text(encoding="utf-8")
    for line in text.split("\n"):
        if line.startswith("```"):
            fenced = not fenced
            continue
        if not fenced and line.startswith("#"):
            out.append((heading, body))
            heading, body = line.lstrip("# "), []
        body.append(("fence" if fenced else "text", line))
    out.append((heading, body))
    result = []
    for heading, lines in out:
        tokens = [t for kind, line in lines if kind == "text" for t in re.findall(r"`([^`]+)`", line)]
        diagram = [w.rstrip(",;:") for kind, line in lines if kind == "fence" for w in line.split()
                   if is_path(w.rstrip(",;:")) and "/" in w]
        result.append((heading, tokens, diagram))
    return result


def resolve(token: str, context: list[Path]) -> Path | None:
    for base in [ROOT, *reversed(context), *(ROOT / t for t in TOPS)]:
        candidate = base / token
        if candidate.exists():
            return candidate
    return None


def citations():
    """(section, token, verdict) for every citation; verdict: the resolved path, True, or a reason."""
    for heading, tokens, diagram in sections():
        context: list[Path] = []
        for token in diagram + tokens:
            token = token.strip()
            if is_path(token):
                found = resolve(token, context)
                if found is not None:
                    context.append(found if found.is_dir() else found.parent)
                yield heading, token, found or "no such file or folder"
            elif token.startswith("--"):
                flags = set(re.findall(r"--[\w-]+", token))
                yield heading, token, flags <= cli_options() or f"pathlab takes no {sorted(flags - cli_options())}"
            elif token.startswith("python -m "):
                module = token.split()[2]
                yield heading, token, module in index()[0] or f"no module {module}"
            elif re.fullmatch(r"<(\w+)[^<>]*>", token):
                tag = re.fullmatch(r"<(\w+)[^<>]*>", token).group(1)
                yield heading, token, tag in index()[3] or f"the code has no element {tag}"
            elif token.startswith("pathlab "):
                yield heading, token, token.split()[1] in cli().commands or "pathlab has no such command"
            elif NAME.match(token):
                yield heading, token, name_exists(token) or "not defined in the code"
            elif CALL.match(token):
                yield heading, token, call_exists(token) or "no such function or parameter"
            else:
                yield heading, token, "neither a path, a name nor an option"


def test_every_name_the_document_cites_exists():
    wrong = [f"{heading}: `{token}`: {verdict}" for heading, token, verdict in citations()
             if isinstance(verdict, str)]
    assert not wrong, "docs/ARCHITECTURE.md cites:\n" + "\n".join(wrong)


def modules_of_the_tree() -> set[Path]:
    files = {p for top in ("renderer", "server", "pathlab", "bench") for p in (ROOT / top).rglob("*.py")
             if p.name not in ("__init__.py", "__main__.py") and "__pycache__" not in p.parts}
    files |= {p for p in (ROOT / "web").iterdir() if p.suffix in (".js", ".html")}
    return files


def test_the_document_names_every_module():
    cited = {v.resolve() for _, _, v in citations() if isinstance(v, Path)}
    missing = sorted(str(p.relative_to(ROOT)) for p in modules_of_the_tree() if p.resolve() not in cited)
    assert not missing, "docs/ARCHITECTURE.md does not name:\n" + "\n".join(missing)


@pytest.mark.parametrize("token, ok", [
    ("renderer.metrics.relmse", True), ("metrics.relmse", True), ("Materials.tint_at", True),
    ("PathTracer.trace", True), ("renderer.Settings.resolved", True), ("Settings.options()", True),
    ("set_pane", True), ("renderer.metrics.no_such_name", False), ("Materials.no_such_member", False),
    ("NoSuchClass.trace", False), ("no_such_function_anywhere", False), ("server.serve", True),
    ('Render(..., parallel="threads")', True), ("Render.step(n)", True), ('Render(no_such_keyword=1)', False),
])
def test_the_lookup_tells_names_that_exist_from_names_that_do_not(token, ok):
    assert (call_exists(token) if "(" in token and not token.endswith("()") else name_exists(token)) is ok
