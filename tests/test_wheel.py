"""The wheel is the product: built from this checkout and installed into a fresh virtual
environment, then used from a folder outside the repository, it renders and compares the
built-in scenes and serves the page, all from the files it carries (the page and the scenes
with their references inside the pathlab package, see pathlab/resources.py).

The new environment sees the test environment's site-packages folders (listed in a .pth file,
after its own) so that the heavy dependencies need not be downloaded again; .pth files in those
folders are not run, so an editable install of this checkout there stays invisible. The wheel
itself goes in with --no-deps, and the checks assert that the installed copy is the one that runs.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import tarfile
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from common import ROOT, WEB, fetch, free_port

def run(cmd, cwd, env, timeout=120):
    out = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    assert out.returncode == 0, f"{cmd} exited {out.returncode}\n{out.stdout}\n{out.stderr}"
    return out.stdout


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(venv folder, a working folder outside the repository, the environment to run in, the wheel)."""
    base = tmp_path_factory.mktemp("wheel")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env["PYTHONNOUSERSITE"] = "1"
    run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation",
         "--disable-pip-version-check", "-q", "-w", str(base / "dist"), str(ROOT)], base, env, 300)
    (wheel,) = (base / "dist").glob("pathlab-*.whl")
    venv = base / "venv"
    run([sys.executable, "-m", "venv", str(venv)], base, env)
    site = run([str(venv / "bin" / "python"), "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"],
               base, env).strip()
    ours = [p for p in sys.path if Path(p).name in ("site-packages", "dist-packages")]
    (Path(site) / "test-environment.pth").write_text("".join(p + "\n" for p in ours))
    run([str(venv / "bin" / "python"), "-m", "pip", "install", "--no-deps", "--disable-pip-version-check",
         "-q", str(wheel)], base, env, 300)
    work = base / "work"
    work.mkdir()
    return venv, work, env, wheel


def test_the_wheel_carries_the_page_the_scenes_and_the_licence(installed):
    *_, wheel = installed
    names = set(zipfile.ZipFile(wheel).namelist())
    for f in sorted(WEB.iterdir()):
        assert f"pathlab/web/{f.name}" in names
    for name in ("cbox.xml", "veach_mis.xml", "many_lights.xml", "references/cbox.npy",
                 "references/cbox.json", "references/many_lights.stderr.npy"):
        assert f"pathlab/scenes/{name}" in names
    assert {"renderer/__init__.py", "renderer/metrics.py", "server/app.py", "pathlab/cli.py"} <= names
    assert any(n.endswith(".dist-info/licenses/LICENSE") for n in names)
    assert not any(n.startswith(("tests/", "bench/", "web/", "scenes/")) for n in names)


def test_the_installed_package_is_the_one_that_runs(installed):
    venv, work, env, _ = installed
    out = run([str(venv / "bin" / "python"), "-c",
               "import json, pathlab, renderer, server; from pathlab import resources; "
               "print(json.dumps({'pathlab': pathlab.__file__, 'renderer': renderer.__file__, "
               "'server': server.__file__, 'web': str(resources.web_dir()), "
               "'scenes': str(resources.scenes_dir()), 'version': pathlab.__version__, "
               "'renderer_version': renderer.__version__}))"], work, env)
    where = json.loads(out)
    site = (venv / "lib").resolve()
    for key in ("pathlab", "renderer", "server", "web", "scenes"):
        assert Path(where[key]).resolve().is_relative_to(site), (key, where[key])
    assert where["renderer_version"] == where["version"]


def test_render_and_compare_from_outside_the_checkout(installed):
    venv, work, env, _ = installed
    pathlab = str(venv / "bin" / "pathlab")
    run([pathlab, "render", "cbox", "--spp", "1", "--resolution", "32x32", "--out", "x.png", "-q"], work, env)
    assert Image.open(work / "x.png").size == (32, 32)
    meta = json.loads((work / "x.json").read_text())
    assert meta["spp"] == 1 and meta["version"]
    assert Path(meta["scene"]).resolve().is_relative_to((venv / "lib").resolve())
    ref = run([str(venv / "bin" / "python"), "-c",
               "from pathlab import resources; print(resources.reference('cbox'))"], work, env).strip()
    assert Path(ref).resolve().is_relative_to((venv / "lib").resolve())
    run([pathlab, "compare", "cbox", "--estimators", "nee,mis", "--spp", "1,2", "--resolution", "32x32",
         "--reference", ref, "--downsample-reference", "--out", "grid.png", "-q"], work, env)
    grid = json.loads((work / "grid.json").read_text())
    assert grid["rows"] == ["nee", "mis"] and len(grid["cells"]) == 4
    assert all(np.isfinite(c["relmse"]) and c["relmse"] > 0 for c in grid["cells"])
    assert Image.open(work / "grid.png").size[0] > 2 * 32


def test_serve_from_outside_the_checkout(installed):
    venv, work, env, _ = installed
    port = free_port()
    log = open(work / "serve.log", "w+")
    proc = subprocess.Popen([str(venv / "bin" / "pathlab"), "serve", "--port", str(port)], cwd=work, env=env,
                            stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT)
    try:
        deadline = time.monotonic() + 60
        while True:
            assert proc.poll() is None, (work / "serve.log").read_text()
            try:
                status, body = fetch(f"http://127.0.0.1:{port}/")
                break
            except OSError:
                assert time.monotonic() < deadline, (work / "serve.log").read_text()
                time.sleep(0.2)
        assert status == 200 and body == (WEB / "index.html").read_bytes()
        assert fetch(f"http://127.0.0.1:{port}/static/app.js") == (200, (WEB / "app.js").read_bytes())
        status, body = fetch(f"http://127.0.0.1:{port}/api/scenes")
        listing = {s["name"]: s["has_reference"] for s in json.loads(body)["scenes"]}
        assert listing["cbox"] and listing["veach_mis"] and "many_lights" in listing
    finally:
        proc.terminate()
        proc.wait(timeout=30)
        log.close()


def test_the_sdist_holds_what_a_build_needs(tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    run([sys.executable, "-m", "hatchling", "build", "-t", "sdist", "-d", str(tmp_path)], ROOT, env)
    (sdist,) = tmp_path.glob("pathlab-*.tar.gz")
    with tarfile.open(sdist) as t:
        names = {n.split("/", 1)[1] for n in t.getnames() if "/" in n}
    for name in ("pyproject.toml", "LICENSE", "README.md", "web/index.html", "scenes/cbox.xml",
                 "scenes/references/cbox.npy", "renderer/metrics.py", "server/app.py", "pathlab/resources.py",
                 "tests/run_all.sh", "tests/test_wheel.py"):
        assert name in names, name
    assert not any(n.startswith((".venv/", "dist/")) or "__pycache__" in n for n in names)
