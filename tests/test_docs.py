"""The documentation runs as written: every code block of README.md and docs/*.md is run or
checked here, each in a fresh empty folder, so that an example cannot rot.

* `sh` blocks, one command at a time (lines joined at a trailing backslash, `#` comments
  dropped):
  - a `pathlab` command runs with the environment's own `pathlab` and must exit 0 and write
    every `--out` it names; `pathlab serve` runs on a free port instead of the one written (the
    machine's other servers may hold it), until it serves the page, the scene it was given
    first and the lecture it was given, then stops on Ctrl-C;
  - `python -m pytest FILES` and `python SCRIPT` commands of this repository are checked, not
    run (they run the suite itself, or a minute of load): the files exist, `-m` names a
    registered marker and every option the command gives is one that the script's --help lists;
  - the install commands, which need the network (apt and PyPI), are not run: NOT_RUN says
    which, and a test checks that they are the only commands left out.
  Any other command fails the test: a new kind of command needs a rule here.
* `python` blocks run as a notebook runs them, in one interpreter that has no main file
  (`python -c BLOCK`: a process pool's spawned workers then import no file; README.md says what
  a script must add).
* File blocks (`toml`, `json`) are written into the folder of every block of their document,
  under the name their first line gives (`# sweep.toml`) or the fence's `file=NAME`: the
  commands and scripts that use them run them.
* A block without a language (a diagram) is prose.

A fence may say what the test shortens, after `test:`: ```` ```sh test: --spp 64 => --spp 4 ````
replaces the text "--spp 64" by "--spp 4" in that block before it runs (pairs separated by
"; "). Only numbers may change (checked), and each text replaced must be in the block. Code
indented by four spaces is refused: the test would not see it.
"""
from __future__ import annotations

import json
import os
import re
import shlex
import signal
import subprocess
import sys
import time
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from common import ROOT, fetch, free_port

DOCUMENTS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
BIN = Path(sys.executable).parent
TIMEOUT = 600                       # a hang guard, far above any block's time
FILE_LANGUAGES = {"toml", "json"}

# The commands not run, and why: installs that need the network.
NOT_RUN = {
    "apt-get": "installs Debian packages with apt (the network)",
    "pip install": "installs from PyPI (the network)",
    "bash tests/run_all.sh": "installs Chromium and the test extras (the network), then runs this suite",
}


@dataclass
class Block:
    doc: Path
    line: int                       # the fence's line, counted from 1
    lang: str
    text: str                       # as written
    file: str | None = None         # the name of a file block
    shortened: list = field(default_factory=list)      # (old, new) of the fence's test:

    @property
    def id(self) -> str:
        return f"{self.doc.relative_to(ROOT)}:{self.line}:{self.lang or 'text'}"

    def as_run(self) -> str:
        text = self.text
        for old, new in self.shortened:
            text = text.replace(old, new)
        return text


def read_blocks(doc: Path) -> list[Block]:
    blocks, lines, start, prev = [], doc.read_text(encoding="utf-8").split("\n"), None, ""
    for i, line in enumerate(lines, 1):
        if start is None and line.startswith("```"):
            start, info, body = i, line[3:].strip(), []
        elif start is not None and line.startswith("```"):
            lang, _, rest = info.partition(" ")
            rest, _, test = rest.partition("test:")
            name = re.search(r"\bfile=(\S+)", rest)
            text = "\n".join(body) + "\n"
            if name is None and lang in FILE_LANGUAGES and body and (m := re.match(r"#\s*(\S+)$", body[0])):
                name = m
            pairs = [tuple(s.strip() for s in p.split("=>")) for p in test.split(";") if p.strip()]
            blocks.append(Block(doc, start, lang, text, name.group(1) if name else None, pairs))
            start = None
        elif start is not None:
            body.append(line)
        elif line.startswith("    ") and line.strip() and not prev.strip():
            blocks.append(Block(doc, i, "indented", line))
        prev = line if start is None else ""
    assert start is None, f"{doc}: the block of line {start} is never closed"
    return blocks


BLOCKS = [b for doc in DOCUMENTS for b in read_blocks(doc)]
RUN = [b for b in BLOCKS if b.lang in ("sh", "python")]


def commands(text: str) -> list[str]:
    """The commands of a shell block: continuation lines joined, comments and blank lines dropped."""
    out = []
    for line in text.replace("\\\n", " ").splitlines():
        line = re.sub(r"(^|\s)#.*$", "", line).strip()
        if line:
            out.append(" ".join(line.split()))
    return out


def not_run(command: str) -> str | None:
    return next((why for key, why in NOT_RUN.items() if key in command), None)


def files_of(doc: Path) -> list[Block]:
    return [b for b in BLOCKS if b.doc == doc and b.file]


def folder_for(block: Block, tmp_path: Path) -> Path:
    for f in files_of(block.doc):
        (tmp_path / f.file).write_text(f.as_run(), encoding="utf-8")
    return tmp_path


def environment() -> dict:
    return {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ.get('PATH', '')}"}


def run(argv, cwd):
    p = subprocess.run(argv, cwd=cwd, capture_output=True, text=True, timeout=TIMEOUT, env=environment(),
                       stdin=subprocess.DEVNULL)
    assert p.returncode == 0, f"{shlex.join(argv)}: exit {p.returncode}\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}"
    return p


def option(argv, name, default=None):
    return argv[argv.index(name) + 1] if name in argv else default


def serve(argv, cwd):
    """`pathlab serve ...` on a free port: it must serve the page, open on the scene it was
    given and hold the lecture it was given, and stop on Ctrl-C with exit status 0."""
    port = free_port()
    if "--port" in argv:
        argv[argv.index("--port") + 1] = str(port)
    else:
        argv += ["--port", str(port)]
    log = cwd / "serve.log"
    with open(log, "w+") as out:
        proc = subprocess.Popen(argv, cwd=cwd, env=environment(), stdin=subprocess.DEVNULL, stdout=out,
                                stderr=subprocess.STDOUT)
        try:
            deadline = time.monotonic() + TIMEOUT
            while True:
                assert proc.poll() is None, f"{shlex.join(argv)} stopped:\n{log.read_text()}"
                try:
                    status, _ = fetch(f"http://127.0.0.1:{port}/")
                    break
                except OSError:
                    assert time.monotonic() < deadline, log.read_text()
                    time.sleep(0.2)
            assert status == 200
            listing = json.loads(fetch(f"http://127.0.0.1:{port}/api/scenes")[1])
            assert listing["default_scene"] == option(argv, "--scene", "cbox")
            steps = json.loads(fetch(f"http://127.0.0.1:{port}/api/lecture")[1])
            if "--lecture" in argv:
                written = json.loads((cwd / option(argv, "--lecture")).read_text())
                assert [s["title"] for s in steps["steps"]] == [s["title"] for s in written["steps"]]
            proc.send_signal(signal.SIGINT)
            assert proc.wait(timeout=60) == 0, log.read_text()
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()


def check_repository_command(argv):
    """`python -m pytest FILES [-m MARK]` or `python SCRIPT [OPTIONS]`, checked without running."""
    assert argv[0] in ("python", "python3"), argv
    if argv[1:3] == ["-m", "pytest"]:
        args = argv[3:]
        paths = [a for a in args if not a.startswith("-") and args[args.index(a) - 1] != "-m"]
        assert paths and all((ROOT / p).exists() for p in paths), paths
        if "-m" in args:
            markers = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["pytest"]["ini_options"]["markers"]
            assert any(m.split(":")[0] == option(args, "-m") for m in markers), option(args, "-m")
        return
    script = ROOT / argv[1]
    assert script.is_file(), f"{argv[1]} is not in the repository"
    given = {a.split("=")[0] for a in argv[2:] if a.startswith("--")}
    listed = set(re.findall(r"--[\w-]+", run([sys.executable, str(script), "--help"], ROOT).stdout))
    assert given <= listed, f"{argv[1]} has no option {sorted(given - listed)}"


def run_command(command: str, cwd: Path):
    argv = shlex.split(command)
    if argv[0] != "pathlab":
        return check_repository_command(argv)
    if argv[1] == "serve":
        return serve(argv, cwd)
    run(argv, cwd)
    outs = [argv[i + 1] for i, a in enumerate(argv) if a == "--out"]
    assert outs, command
    for out in outs:
        assert (cwd / out).exists(), f"{command}: wrote no {out}"


@pytest.mark.parametrize("block", RUN, ids=lambda b: b.id)
def test_the_block_runs_as_written(block, tmp_path):
    cwd = folder_for(block, tmp_path)
    if block.lang == "python":
        run([sys.executable, "-c", block.as_run()], cwd)
        return
    todo = [c for c in commands(block.as_run()) if not not_run(c)]
    assert todo or all(not_run(c) for c in commands(block.text)), block.id
    for command in todo:
        run_command(command, cwd)


def test_every_block_is_run_or_used():
    """No block escapes: each is run, a file that a run block uses, or a diagram without a
    language; nothing is indented as code outside a fence."""
    for b in BLOCKS:
        assert b.lang in ("sh", "python", "") or b.file, f"{b.id}: a block the test neither runs nor uses"
        if b.file:
            users = [r for r in RUN if r.doc == b.doc and b.file in r.text]
            assert users, f"{b.id}: no block of {b.doc.name} uses the file {b.file}"
        if b.lang == "toml":
            tomllib.loads(b.text)
        if b.lang == "json":
            json.loads(b.text)


def test_the_commands_not_run_are_the_network_installs():
    left_out = [(b.id, c) for b in RUN if b.lang == "sh" for c in commands(b.text) if not_run(c)]
    assert [c for _, c in left_out] and all(b.startswith("README.md") for b, _ in left_out), left_out
    for _, c in left_out:
        assert re.search(r"apt-get|pip install|tests/run_all\.sh", c), c


def skeleton(text: str) -> str:
    """The text with every number, and every list of numbers (1,4,16; 128x128), one '#'."""
    s = re.sub(r"\d+(\.\d+)?", "#", text)
    while re.search(r"#\s*[,x]\s*#", s):
        s = re.sub(r"#\s*[,x]\s*#", "#", s)
    return s


def test_what_a_fence_shortens_is_numbers_in_the_block():
    marked = [b for b in BLOCKS if b.shortened]
    assert marked
    for b in marked:
        for old, new in b.shortened:
            assert old and old in b.text, f"{b.id}: {old!r} is not in the block"
            assert skeleton(old) == skeleton(new) and old != new, f"{b.id}: {old!r} => {new!r} changes more than numbers"


def test_the_reader_sees_the_blocks_the_test_sees(tmp_path):
    """The parser itself, on a document of each kind of block."""
    text = ("Intro\n\n```sh test: --spp 64 => --spp 2\npathlab render cbox --spp 64 \\\n    --out a.png  # a note\n"
            "```\n\n```toml\n# s.toml\nspp = [1]\n```\n\n```json file=l.json\n{}\n```\n\n    indented\n")
    doc = tmp_path / "doc.md"
    doc.write_text(text, encoding="utf-8")
    blocks = read_blocks(doc)
    assert [(b.lang, b.file, b.shortened) for b in blocks] == [
        ("sh", None, [("--spp 64", "--spp 2")]), ("toml", "s.toml", []), ("json", "l.json", []),
        ("indented", None, [])]
    assert commands(blocks[0].as_run()) == ["pathlab render cbox --spp 2 --out a.png"]
    assert skeleton("--spp 1,4,16") == skeleton("--spp 2") and skeleton("--spp 4") != skeleton("--budget 4")


def test_a_command_that_rotted_fails(tmp_path):
    """The checks can fail: an option the command no longer has, a script option that its
    --help does not list, a test file that is gone."""
    with pytest.raises(AssertionError, match="exit 2"):
        run_command("pathlab render cbox --spp 1 --resolution 8x8 --no-such-option 1 --out a.png", tmp_path)
    with pytest.raises(AssertionError):
        check_repository_command(["python", "-m", "pytest", "tests/test_no_such_file.py", "-q"])
    with pytest.raises(AssertionError, match="has no option"):
        check_repository_command(["python", "tests/load/run.py", "--viewers", "1", "--no-such-option"])


def test_the_servers_limits_are_written_with_their_defaults():
    """The limits README.md gives (`--max-renders 64`, ...) are the server's (server.LIMITS)."""
    import server
    text = " ".join((ROOT / "README.md").read_text(encoding="utf-8").split())
    written = dict(re.findall(r"`(--max-[\w-]+) ([\d.]+)`", text))
    assert written == {limit.flag: f"{limit.default:g}" for limit in server.LIMITS}
