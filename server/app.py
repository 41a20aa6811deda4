"""The PathLab viewer's web application: the page, its assets, and the render WebSocket.

    from server.app import create_app
    app = create_app()                    # the built-in scenes
    # uvicorn.run(app, host="127.0.0.1", port=8000, ws_per_message_deflate=False)

Routes: ``/`` the page, ``/static/...`` its files (from ``web/``), ``/api/scenes`` the scene
listing, ``/api/status`` how many renders (and render threads) run, ``/ws`` the WebSocket (see server.protocol).
"""
from __future__ import annotations

import asyncio
import logging
import threading
from contextlib import asynccontextmanager
from dataclasses import dataclass, field
from urllib.parse import urlsplit

from fastapi import FastAPI, WebSocket
from fastapi.responses import FileResponse, JSONResponse
from starlette.staticfiles import StaticFiles

from pathlab import resources
from renderer import ESTIMATORS, HEMISPHERES, HEURISTICS, LIGHT_SELECTIONS

from . import protocol as P
from .hub import THREAD_PREFIX, Hub
from .scenes import SceneCatalog
from .session import Session

log = logging.getLogger("pathlab.server")
WEB_DIR = resources.web_dir()

CSP = ("default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data: blob:; "
       "connect-src 'self'; object-src 'none'; base-uri 'none'; frame-ancestors 'none'; form-action 'none'")


@dataclass
class ServerConfig:
    max_renders: int = 4
    max_resolution: int = 1024
    max_spp: int = 65536
    render_threads: int | None = None
    default_scene: str | None = None


@dataclass
class ServerContext:
    config: ServerConfig
    catalog: SceneCatalog
    hub: Hub
    gen: int = 0
    inspect_lock: asyncio.Lock = field(default_factory=asyncio.Lock)

    def inspector_available(self) -> bool:
        try:
            import renderer.inspect  # noqa: F401
        except ImportError:
            return False
        return True

    def welcome(self) -> dict:
        c = self.config
        names = self.catalog.names()
        default = c.default_scene if c.default_scene in names else ("cbox" if "cbox" in names else
                                                                     (names[0] if names else None))
        return {"type": "welcome", "protocol": P.PROTOCOL_VERSION, "scenes": self.catalog.listing(),
                "default_scene": default,
                "limits": {"max_renders": c.max_renders, "max_resolution": c.max_resolution,
                           "max_spp": c.max_spp, "max_panes": P.MAX_PANES,
                           "max_message_bytes": P.MAX_MESSAGE_BYTES},
                "options": {"estimators": list(ESTIMATORS), "heuristics": list(HEURISTICS),
                            "light_selections": list(LIGHT_SELECTIONS), "hemispheres": list(HEMISPHERES),
                            "components": list(P.COMPONENT_GROUPS), "heatmaps": list(P.HEATMAPS),
                            "sync_modes": list(P.SYNC_MODES)},
                "inspector": self.inspector_available()}


def create_app(scene_dirs=None, max_renders: int = 4, max_resolution: int = 1024, max_spp: int = 65536,
               *, default_scene: str | None = None, render_threads: int | None = None,
               render_factory=None, preload: bool = False) -> FastAPI:
    """The viewer app. scene_dirs: folders of *.xml scenes (None: the built-in scenes); the
    caps bound concurrent renders, pixels per side and target spp. render_threads is passed
    to each render's Settings.threads; render_factory replaces renderer.Render (for tests)."""
    config = ServerConfig(max_renders, max_resolution, max_spp, render_threads, default_scene)
    catalog = SceneCatalog(scene_dirs)
    ctx = ServerContext(config, catalog, Hub(max_renders, render_factory))

    @asynccontextmanager
    async def lifespan(app):
        if preload:
            entry = catalog.get(ctx.welcome()["default_scene"] or "")
            if entry is not None:
                threading.Thread(target=_preload, args=(entry,), daemon=True,
                                 name="pathlab-preload").start()
        yield
        await asyncio.to_thread(ctx.hub.shutdown)

    app = FastAPI(title="PathLab viewer", lifespan=lifespan, docs_url=None, redoc_url=None,
                  openapi_url=None)
    app.state.ctx = ctx
    app.state.hub = ctx.hub

    @app.middleware("http")
    async def headers(request, call_next):
        response = await call_next(request)
        response.headers["Content-Security-Policy"] = CSP
        response.headers["X-Content-Type-Options"] = "nosniff"
        response.headers["Cache-Control"] = "no-cache"
        return response

    @app.get("/", include_in_schema=False)
    async def index():
        return FileResponse(WEB_DIR / "index.html", media_type="text/html")

    @app.get("/api/scenes")
    async def scenes():
        return {"scenes": catalog.listing(), "default_scene": ctx.welcome()["default_scene"]}

    @app.get("/api/status")
    async def status():
        return {"renders": ctx.hub.active(), "max_renders": config.max_renders,
                "render_threads": alive_render_threads()}

    @app.websocket("/ws")
    async def ws_endpoint(ws: WebSocket):
        if not same_origin(ws.headers.get("origin"), ws.headers.get("host")):
            await ws.close(code=1008)
            return
        await ws.accept()
        await Session(ws, ctx).run()

    @app.exception_handler(404)
    async def not_found(request, exc):
        return JSONResponse({"detail": "not found"}, status_code=404)

    app.mount("/static", StaticFiles(directory=WEB_DIR), name="static")
    return app


def alive_render_threads() -> int:
    """Threads of render jobs still alive (a job leaves the hub's list when it is cancelled,
    its thread a moment later, once the pass under way has stopped)."""
    return sum(1 for t in threading.enumerate() if t.name.startswith(THREAD_PREFIX))


def same_origin(origin: str | None, host: str | None) -> bool:
    """Browsers send Origin on WebSocket upgrades: only pages served by this server may
    connect (other tools send none)."""
    if origin is None:
        return True
    try:
        netloc = urlsplit(origin).netloc
    except ValueError:
        return False
    return bool(host) and netloc.lower() == host.lower()


def _preload(entry):
    try:
        entry.scene()
    except Exception:
        log.exception("preloading scene %s", entry.name)
