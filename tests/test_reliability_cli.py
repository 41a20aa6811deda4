"""The command line under hostile input, degenerate scenes and interruption, in subprocesses.

* Every file of the hostile corpus (tests/corpus/) through `python -m pathlab.cli render FILE
  --spp 1 --out OUT.png` (a third of them in the default profile, the other two thirds
  under -m slow, and all through the CLI's main() in-process by default): exactly one line on stderr, `pathlab: error: FILE:LINE: ...` with
  what is wrong (the message test_loader.py expects), no traceback, exit status 2, no output
  file, within 20 s, under an address-space limit of 2 GiB (RLIMIT_AS), so that no input can
  blow up memory or time.
* Valid but degenerate scenes (tests/corpus_valid/: no emitters, no shapes, zero-area
  triangles, a tiny very intense light, GGX alpha 1e-4, a camera grazing the floor) render
  a finite, non-negative image with every estimator.
* Outputs are atomic: a render killed with SIGKILL leaves the older image and sidecar of the
  same name intact (only a temporary `.NAME.XXXX.ext` may be left behind); SIGINT writes the
  partial render and leaves no temporary file; a failed render leaves the older files intact.
"""
from __future__ import annotations

import functools
import json
import os
import re
import resource
import signal
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from renderer import Render, Settings, load_scene

from conftest import ROOT
from test_loader import CORPUS, CORPUS_EXPECT

VALID = Path(__file__).resolve().parent / "corpus_valid"
MEMORY_LIMIT = 2 << 30          # bytes of address space for each CLI subprocess
TIMEOUT = 20.0


def run_cli(args, cwd=None, timeout=TIMEOUT, memory=MEMORY_LIMIT):
    """Run `python -m pathlab.cli ARGS` under RLIMIT_AS; returns (returncode, stdout, stderr,
    wall seconds, peak RSS in MiB, as last sampled). Killed (and failed) after `timeout` seconds."""
    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))

    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        t0 = time.monotonic()
        p = subprocess.Popen([sys.executable, "-m", "pathlab.cli", *map(str, args)], cwd=cwd or ROOT,
                             stdin=subprocess.DEVNULL, stdout=out, stderr=err, preexec_fn=limit,
                             env={**os.environ, "PYTHONUNBUFFERED": "1"})
        status, peak = None, 0
        while time.monotonic() - t0 < timeout:
            peak = max(peak, _high_water_kib(p.pid))
            pid, status, _ = os.wait4(p.pid, os.WNOHANG)
            if pid:
                break
            time.sleep(0.02)
        else:
            p.kill()
            p.wait()
            raise AssertionError(f"{args}: still running after {timeout} s")
        wall = time.monotonic() - t0
        p.returncode = os.waitstatus_to_exitcode(status)
        out.seek(0)
        err.seek(0)
        return p.returncode, out.read(), err.read(), wall, peak / 1024


def _high_water_kib(pid: int) -> int:
    """VmHWM of the running process (its own peak since exec; ru_maxrss would include the
    forking parent's resident set, copied before exec)."""
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1])
    except (OSError, ValueError):
        pass
    return 0


# ====================================================================== hostile corpus ==

# Each subprocess spends ~0.5 s importing numpy and the renderer, so the default profile
# runs every file through the CLI's main() in this process and a third of them (and the
# ones that attack the parser or memory) in subprocesses; the slow profile runs the others.
ATTACKS = {"entity_bomb.xml", "external_entity.xml", "film200000.xml", "deep_nesting.xml",
           "garbage.bin.xml", "obj_binary.xml", "not_utf8.xml", "doctype_html.xml"}
SUBPROCESS_SAMPLE = sorted(set(sorted(CORPUS_EXPECT)[::3]) | ATTACKS)


def cli_in_process(args):
    """pathlab.cli.main(ARGS) here: (exit status, stdout, stderr)."""
    import contextlib
    import io

    from pathlab.cli import main
    out, err = io.StringIO(), io.StringIO()
    code = 0
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            main([str(a) for a in args])
        except SystemExit as e:
            code = e.code if isinstance(e.code, int) else 1
    return code, out.getvalue(), err.getvalue()


# errors of the file as a whole or of its XML syntax: there is no element to name
FILE_LEVEL = {"deep_nesting.xml", "doctype_html.xml", "empty.xml", "entity_bomb.xml",
              "external_entity.xml", "garbage.bin.xml", "mismatched_tag.xml", "not_utf8.xml",
              "truncated.xml", "undefined_entity.xml"}


def corpus_problems(name, out, code, stdout, stderr):
    expected, has_line, *also = CORPUS_EXPECT[name]
    lines = stderr.strip().splitlines()
    problems = []
    if code != 2:
        problems.append(f"exit {code}")
    if len(lines) != 1:
        problems.append(f"{len(lines)} lines on stderr")
    line = lines[0] if lines else ""
    if not line.startswith("pathlab: error: "):
        problems.append("not a 'pathlab: error:' line")
    if "Traceback" in stderr:
        problems.append("a traceback")
    if name not in line:
        problems.append("the file is not named")
    if has_line and not re.search(re.escape(name) + r":\d+", line):
        problems.append("no line number")
    if expected not in line:
        problems.append(f"does not say {expected!r}")
    if name not in FILE_LEVEL and not re.search(r"<[a-z_]+>", line):
        problems.append("names no element")
    for extra in also:
        if extra not in line:
            problems.append(f"does not name {extra!r}")
    if out.exists() or out.with_suffix(".json").exists() or list(out.parent.glob(f".{out.name}.*")):
        problems.append("wrote an output")
    if stdout.strip():
        problems.append("printed on stdout")
    return f"{name}: {', '.join(problems)}: {stderr.strip()[:300]!r}" if problems else None


def _corpus_runs(tmp, names):
    def one(name):
        out = Path(tmp) / f"{Path(name).stem}.png"
        return name, out, run_cli(["render", CORPUS / name, "--spp", 1, "--out", out])

    with ThreadPoolExecutor(4) as pool:
        return list(pool.map(one, names))


@pytest.fixture(scope="module")
def corpus_runs(tmp_path_factory):
    return _corpus_runs(tmp_path_factory.mktemp("corpus"), SUBPROCESS_SAMPLE)


def test_corpus_covers_every_file():
    assert {p.name for p in CORPUS.glob("*.xml")} == set(CORPUS_EXPECT)
    assert len(CORPUS_EXPECT) >= 30


def test_every_corpus_file_is_one_clear_line_from_the_cli_main(tmp_path):
    failures = []
    for name in sorted(CORPUS_EXPECT):
        out = tmp_path / f"{Path(name).stem}.png"
        code, stdout, stderr = cli_in_process(["render", CORPUS / name, "--spp", 1, "--out", out])
        failures.append(corpus_problems(name, out, code, stdout, stderr))
    failures = [f for f in failures if f]
    assert not failures, "\n".join(failures)


def check_corpus_runs(runs):
    failures = [corpus_problems(name, out, code, stdout, stderr)
                for name, out, (code, stdout, stderr, wall, rss) in runs]
    failures = [f for f in failures if f]
    assert not failures, "\n".join(failures)
    walls = {name: r[3] for name, _, r in runs}
    rss = {name: r[4] for name, _, r in runs}
    slowest = max(walls, key=walls.get)
    biggest = max(rss, key=rss.get)
    # generous: four run at once on a shared 2-core machine; a hang is cut at 20 s anyway
    assert walls[slowest] < 15, f"{slowest} took {walls[slowest]:.1f} s"
    assert rss[biggest] < 600, f"{biggest} peaked at {rss[biggest]:.0f} MiB"


def test_corpus_files_are_one_clear_line_through_a_subprocess(corpus_runs):
    check_corpus_runs(corpus_runs)


@pytest.mark.slow
def test_the_rest_of_the_corpus_through_a_subprocess(tmp_path):
    """The files the default profile's sample leaves out (CI runs both profiles, so every
    file goes through a subprocess once)."""
    check_corpus_runs(_corpus_runs(tmp_path, sorted(set(CORPUS_EXPECT) - set(SUBPROCESS_SAMPLE))))


def test_the_entity_bomb_and_huge_films_are_refused_before_any_allocation(tmp_path):
    """With only 600 MiB of address space (less than one 200000-wide film row block), the
    refusals still come as one line: the checks happen before anything is allocated."""
    for name in ("entity_bomb.xml", "film200000.xml", "deep_nesting.xml"):
        code, _, err, _, _ = run_cli(["render", CORPUS / name, "--spp", 1, "--out", tmp_path / "x.png"],
                                     memory=600 << 20)
        assert code == 2 and err.startswith("pathlab: error: ") and err.count("\n") == 1, err


def test_an_oversized_resolution_option_is_refused(tmp_path):
    code, _, err, _, _ = run_cli(["render", "cbox", "--resolution", "100000x100000", "--spp", 1,
                                  "--out", tmp_path / "x.png"])
    assert code != 0 and "Traceback" not in err and len(err.strip().splitlines()) == 1, err


# ============================================================ valid, degenerate scenes ==

DEGENERATE = sorted(p.name for p in VALID.glob("*.xml"))


def test_degenerate_corpus_is_there():
    assert {"no_emitters.xml", "no_shapes.xml", "only_environment.xml", "zero_area_triangles.xml",
            "tiny_intense_light.xml", "roughness_zero.xml", "grazing_camera.xml"} <= set(DEGENERATE)


@pytest.fixture(scope="module")
def degenerate_runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("degenerate")

    def one(name):
        out = tmp / f"{Path(name).stem}.npy"
        return name, out, run_cli(["render", VALID / name, "--spp", 4, "--out", out, "-q"])

    with ThreadPoolExecutor(4) as pool:
        return list(pool.map(one, DEGENERATE))


def test_degenerate_scenes_render_finite_images_through_the_cli(degenerate_runs):
    for name, out, (code, _, err, _, _) in degenerate_runs:
        assert code == 0, f"{name}: exit {code}: {err}"
        assert "Traceback" not in err
        img = np.load(out)
        assert img.shape == (16, 24, 3), name
        assert np.isfinite(img).all() and (img >= 0).all(), name
        for layer in ("variance", "stderr"):
            a = np.load(out.with_name(f"{out.stem}.{layer}.npy"))
            assert np.isfinite(a).all() and (a >= 0).all(), (name, layer)
        meta = json.loads(out.with_suffix(".json").read_text())
        assert meta["spp"] == 4 and meta["interrupted"] is False


def test_degenerate_images_are_what_they_should_be(degenerate_runs):
    imgs = {name: np.load(out) for name, out, _ in degenerate_runs}
    assert (imgs["no_emitters.xml"] == 0).all()
    assert (imgs["no_shapes.xml"] == 0).all()
    np.testing.assert_allclose(imgs["only_environment.xml"], np.broadcast_to([0.5, 1, 2], (16, 24, 3)))
    for name in ("zero_area_triangles.xml", "tiny_intense_light.xml", "roughness_zero.xml",
                 "grazing_camera.xml"):
        assert imgs[name].max() > 0, f"{name} is black"


@pytest.mark.parametrize("name", DEGENERATE)
def test_degenerate_scenes_with_every_estimator(name):
    scene = load_scene(VALID / name)
    for estimator in ("bsdf", "nee", "mis"):
        for hemisphere in ("cosine", "uniform"):
            r = Render(scene, Settings(estimator=estimator, hemisphere=hemisphere, seed=2, threads=1))
            r.step(3)
            for img in (r.mean(), r.variance(), r.stderr()):
                assert np.isfinite(img).all() and (img >= 0).all(), (name, estimator, hemisphere)
            r.close()


# ================================================================= atomic outputs ==

def _old_outputs(folder: Path):
    """An older out.png (a 5x3 red image) and out.json to be preserved."""
    old_png = folder / "out.png"
    Image.new("RGB", (5, 3), (255, 0, 0)).save(old_png)
    old_json = folder / "out.json"
    old_json.write_text('{"old": true}\n')
    return old_png.read_bytes(), old_json.read_bytes()


def _valid_png(path):
    with Image.open(path) as im:
        im.load()
        return im.size


def _temp_files(folder: Path):
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("."))


TEMP_PATTERN = re.compile(r"^\.out\.(png|json)\.[^.]+\.(png|json)$")


def _start_long_render(folder: Path, *extra):
    _one_pass_seconds()        # calibrated before, not beside, the long render
    return subprocess.Popen([sys.executable, "-m", "pathlab.cli", "render", "cbox", "--time", "120",
                             "--resolution", "48x48", "--out", str(folder / "out.png"), "-q", *extra],
                            stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, cwd=ROOT)


@functools.lru_cache(maxsize=None)
def _one_pass_seconds() -> float:
    """How long `pathlab render` takes on this machine from start to exit for one pass of
    the long render's scene and size (imports, scene, one pass, writing): measured once."""
    with tempfile.TemporaryDirectory() as d:
        t0 = time.monotonic()
        code, _, err, _, _ = run_cli(["render", "cbox", "--spp", 1, "--resolution", "48x48",
                                      "--out", Path(d) / "x.png", "-q"])
        assert code == 0, err
        return time.monotonic() - t0


def _wait_rendering(p):
    """Wait until the process has surely rendered a pass: twice the time a whole one-pass
    render takes on this machine (it must still be running)."""
    time.sleep(2 * _one_pass_seconds() + 0.5)
    assert p.poll() is None, p.communicate()


def test_sigkill_mid_render_leaves_the_older_files_intact(tmp_path):
    old_png, old_json = _old_outputs(tmp_path)
    p = _start_long_render(tmp_path)
    _wait_rendering(p)
    p.send_signal(signal.SIGKILL)
    p.communicate(timeout=30)
    assert p.returncode == -signal.SIGKILL
    assert (tmp_path / "out.png").read_bytes() == old_png
    assert (tmp_path / "out.json").read_bytes() == old_json
    assert _valid_png(tmp_path / "out.png") == (5, 3)
    assert all(TEMP_PATTERN.match(n) for n in _temp_files(tmp_path)), _temp_files(tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir() if not p.name.startswith(".")) == ["out.json", "out.png"]


def test_sigint_mid_render_writes_the_partial_render_and_no_temporary_file(tmp_path):
    old_png, _ = _old_outputs(tmp_path)
    p = _start_long_render(tmp_path)
    _wait_rendering(p)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 130, err
    assert "interrupted" in err and "Traceback" not in err
    assert _valid_png(tmp_path / "out.png") == (48, 48)
    assert (tmp_path / "out.png").read_bytes() != old_png
    meta = json.loads((tmp_path / "out.json").read_text())
    assert meta["interrupted"] is True and meta["spp"] >= 1
    assert _temp_files(tmp_path) == []


def test_a_failed_render_leaves_the_older_files_intact(tmp_path):
    old_png, old_json = _old_outputs(tmp_path)
    for bad in ("truncated.xml", "obj_bad_index.xml", "film200000.xml"):
        code, _, err, _, _ = run_cli(["render", CORPUS / bad, "--out", tmp_path / "out.png"])
        assert code == 2, err
    # a scene that loads but a second output that cannot be written: nothing is replaced
    code, _, err, _, _ = run_cli(["render", "cbox", "--spp", 1, "--resolution", "8x8", "--out",
                                  tmp_path / "out.png", "--out", tmp_path / "missing" / "x.png"])
    assert code == 2 and "does not exist" in err, err
    assert (tmp_path / "out.png").read_bytes() == old_png
    assert (tmp_path / "out.json").read_bytes() == old_json
    assert _temp_files(tmp_path) == []


def test_outputs_get_the_usual_file_mode(tmp_path):
    old = os.umask(0o022)
    try:
        code, _, err, _, _ = run_cli(["render", "cbox", "--spp", 1, "--resolution", "8x8",
                                      "--out", tmp_path / "m.png"])
    finally:
        os.umask(old)
    assert code == 0, err
    modes = {p.name: p.stat().st_mode & 0o777 for p in tmp_path.iterdir()}
    assert modes == {"m.png": 0o644, "m.json": 0o644}, {k: oct(v) for k, v in modes.items()}


def test_sigint_during_startup_is_one_line(tmp_path):
    # the interpreter compiles the module it runs before any of its code can catch a Ctrl-C:
    # compile it first, so that the signal lands where a user's would, in the imports
    import py_compile
    py_compile.compile(str(ROOT / "pathlab" / "cli.py"), doraise=True)
    # a long render, so that even a machine fast enough to be past the imports is still busy
    p = subprocess.Popen([sys.executable, "-m", "pathlab.cli", "render", "cbox", "--time", "120",
                          "--out", str(tmp_path / "x.png")], stdin=subprocess.DEVNULL,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)
    # not a fixed delay (on a slow machine 0.2 s is still inside the interpreter's own start,
    # where no Python code can catch a signal): once numpy's extension is mapped, the
    # process is in the CLI's imports; the 60 s only turns a hang into a failure
    maps = Path(f"/proc/{p.pid}/maps")
    deadline = time.monotonic() + 60
    while "_multiarray_umath" not in maps.read_text():
        assert time.monotonic() < deadline and p.poll() is None, p.communicate()
        time.sleep(0.005)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert "Traceback" not in err, err
    assert p.returncode == 130, err


# the files one render writes, in the order it writes them (image, its layers, the sidecar)
KILL_OUTPUTS = ["out.png", "out.direct.png", "out.indirect.png", "out.json"]


def _short_render(folder: Path, env=None):
    return subprocess.Popen([sys.executable, "-m", "pathlab.cli", "render", "cbox", "--spp", "16",
                             "--resolution", "96x96", "--buffers", "direct,indirect", "--out",
                             str(folder / "out.png"), "-q"], stdin=subprocess.DEVNULL,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=ROOT,
                            env={**os.environ, **(env or {})})


def _outputs_are_old_or_complete(folder: Path, old: dict) -> dict:
    """Every output is byte-for-byte the older file (or absent, if there was none) or a
    complete new one; returns name → 'old' | 'new'. Removes the temporary files left."""
    seen = {}
    for name in KILL_OUTPUTS:
        path = folder / name
        if not path.exists() or (name in old and path.read_bytes() == old[name]):
            assert path.exists() == (name in old), name
            seen[name] = "old"
        elif name.endswith(".json"):
            assert json.loads(path.read_text())["spp"] == 16
            seen[name] = "new"
        else:
            assert _valid_png(path) == (96, 96)
            seen[name] = "new"
    temps = _temp_files(folder)
    assert all(re.match(r"^\.out\.[a-z.]*[^.]+\.(png|json)$", n) for n in temps), temps
    for t in temps:
        (folder / t).unlink()
    return seen


def _reset_outputs(folder: Path) -> dict:
    for name in KILL_OUTPUTS:
        (folder / name).unlink(missing_ok=True)
    _old_outputs(folder)
    return {n: (folder / n).read_bytes() for n in ("out.png", "out.json")}


@pytest.mark.slow
def test_sigkill_between_write_and_rename_never_leaves_a_broken_file(tmp_path):
    """Killed at the worst moment of each write in turn (its temporary file complete, not yet
    renamed, a pause point the writer offers to tests): the files written before are complete
    new ones, that file and the later ones are the older ones. Then the same render left
    alone: every file is new. Both outcomes are seen on every run, whatever the machine."""
    marker = tmp_path / "paused"
    out = tmp_path / "out"
    out.mkdir()
    for k, name in enumerate(KILL_OUTPUTS, 1):
        old = _reset_outputs(out)
        marker.unlink(missing_ok=True)
        p = _short_render(out, {"PATHLAB_TEST_PAUSE_BEFORE_RENAME": f"{k}:{marker}"})
        deadline = time.monotonic() + 240
        while not marker.exists() and p.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
        assert marker.exists() and p.poll() is None, f"write {k} never reached its pause point"
        assert marker.read_text().strip() == name
        p.kill()
        p.wait(timeout=30)
        seen = _outputs_are_old_or_complete(out, old)
        assert [seen[n] for n in KILL_OUTPUTS] == ["new"] * (k - 1) + ["old"] * (len(KILL_OUTPUTS) - k + 1)
    old = _reset_outputs(out)
    p = _short_render(out)
    assert p.wait(timeout=240) == 0
    assert set(_outputs_are_old_or_complete(out, old).values()) == {"new"}


@pytest.mark.slow
def test_sigkill_at_random_moments_never_leaves_a_broken_file(tmp_path):
    """Short renders killed at random moments, spread over the time one such render takes on
    this machine (measured first): the outputs are always the older files or complete new
    ones."""
    old = _reset_outputs(tmp_path)
    t0 = time.monotonic()
    assert _short_render(tmp_path).wait(timeout=240) == 0
    seconds = time.monotonic() - t0
    _outputs_are_old_or_complete(tmp_path, old)
    rng = np.random.default_rng(7)
    for _ in range(12):
        old = _reset_outputs(tmp_path)
        p = _short_render(tmp_path)
        time.sleep(rng.uniform(0.3, 1.1) * seconds)
        p.kill()
        p.wait(timeout=30)
        _outputs_are_old_or_complete(tmp_path, old)
