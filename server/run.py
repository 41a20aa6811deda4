"""Run the viewer with uvicorn: ``serve()``, or ``python -m server --port 8000 --scene cbox``.
The command line's defaults and limits come from server.config, as `pathlab serve`'s do."""
from __future__ import annotations

import argparse
import ipaddress
import logging
import sys
from pathlib import Path

from .app import create_app
from .config import HOST, LIMITS, PORT, SCENE, UPLOAD_MODES
from .lecture import LectureError


def serve(host: str = HOST, port: int = PORT, scene: str = SCENE, scene_dirs=None,
          lecture=None, **app_options) -> None:
    """Serve the viewer until interrupted. scene: the scene the page opens with, a name from
    the scene folders or the path of an XML file (its folder is then served too). lecture:
    a lecture file (server.lecture) instead of the built-in one."""
    import uvicorn

    dirs = list(scene_dirs) if scene_dirs is not None else None
    path = Path(scene) if scene else None
    if path is not None and path.suffix == ".xml" and path.is_file():
        from .scenes import BUILTIN_SCENES
        dirs = [path.resolve().parent] + (dirs if dirs is not None else [BUILTIN_SCENES])
        scene = path.stem
    try:
        app = create_app(dirs, default_scene=scene, preload=True, lecture=lecture, **app_options)
    except LectureError as e:
        raise SystemExit(f"error: {e}") from None
    names = app.state.ctx.catalog.names()
    if scene and scene not in names:
        raise SystemExit(f"no scene named {scene!r}; the scene folders hold: {', '.join(names) or 'nothing'}")
    logging.basicConfig(level=logging.INFO, format="%(levelname)s %(name)s: %(message)s")
    if not is_loopback(host):
        c = app.state.ctx.config
        print(f"warning: {host} is reachable from other machines: anyone on the network can open "
              f"the viewer and start renders (limits: {c.max_renders} renders, {c.max_memory_mib} MiB "
              f"of them, {c.max_resolution} px a side, {c.max_spp} spp, {c.max_messages_per_second:g} "
              f"messages/s a page, {c.max_connections_per_client} connections an address)",
              file=sys.stderr, flush=True)
    shown = f"[{host}]" if ":" in host else host
    print(f"PathLab viewer on http://{shown}:{port}/  (scene {scene}; Ctrl+C stops)", flush=True)
    uvicorn.run(app, host=host, port=port, ws_per_message_deflate=False, ws_max_size=1 << 20,
                log_level="warning")


def is_loopback(host: str) -> bool:
    """127.0.0.0/8, ::1 and localhost; any other address (0.0.0.0, a LAN address) is not."""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def add_limit_options(ap: argparse.ArgumentParser) -> None:
    """The server's limits as options (`pathlab serve` has the same, from the same LIMITS)."""
    for limit in LIMITS:
        ap.add_argument(limit.flag, type=_at_least(limit), default=limit.default, dest=limit.name,
                        help=f"{limit.help} (default {limit.default:g})")


def _at_least(limit):
    def parse(text: str):
        try:
            value = limit.type(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
        if not value >= limit.minimum:
            raise argparse.ArgumentTypeError(f"{value:g} is below {limit.minimum:g}")
        return value
    return parse


def limit_options(a: argparse.Namespace) -> dict:
    return {limit.name: getattr(a, limit.name) for limit in LIMITS}


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(prog="python -m server", description="PathLab's web viewer")
    ap.add_argument("--host", default=HOST, help=f"address to bind (default {HOST})")
    ap.add_argument("--port", type=int, default=PORT, help=f"(default {PORT})")
    ap.add_argument("--scene", default=SCENE, help=f"scene to open: a built-in name or an XML path (default {SCENE})")
    ap.add_argument("--scene-dir", action="append", dest="scene_dirs",
                    help="a folder of scenes to offer (repeatable; default: the built-in scenes)")
    ap.add_argument("--lecture", help="a lecture file (JSON) instead of the built-in lecture")
    ap.add_argument("--scene-uploads", choices=UPLOAD_MODES, default="loopback",
                    help="who may open a scene of their own from the page (default: pages on this machine)")
    add_limit_options(ap)
    a = ap.parse_args(argv)
    serve(a.host, a.port, a.scene, a.scene_dirs, lecture=a.lecture, scene_uploads=a.scene_uploads,
          **limit_options(a))
