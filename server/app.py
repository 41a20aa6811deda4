"""The PathLab viewer's web application: the page, its assets, and the render WebSocket.

    from server.app import create_app
    app = create_app()                    # the built-in scenes
    # uvicorn.run(app, host="127.0.0.1", port=8000, ws_per_message_deflate=False)

Routes: ``/`` the page, ``/static/...`` its files (from ``web/``), ``/api/scenes`` the scene
listing, ``/api/status`` the connected viewers and the renders (the instructor's panel, ``/?instructor=1``,
shows it), ``/api/lecture`` the lecture (server.lecture), ``/api/download/TOKEN`` a pane saved as OpenEXR
(the answer to a ``save`` message, server.downloads), ``/api/class...`` and ``/ws/follow/ID``
a class that follows the instructor's page (server.follow), ``/ws`` the WebSocket (see
server.protocol).

Limits for a server on a LAN (server.config.ServerConfig, their defaults' one home): renders held in total (max_renders, and
max_memory_mib of their films), the largest image side and target spp, messages a second per
connection (pings are free) and connections per client address. Each refusal is an
``error`` message with a code (``render_limit``, ``limit``, ``rate_limit``,
``connection_limit``) and a sentence the page shows.
"""
from __future__ import annotations

import asyncio
import ipaddress
import json
import logging
import threading
from contextlib import asynccontextmanager
from dataclasses import dataclass, field
from urllib.parse import urlsplit

from fastapi import FastAPI, Request, WebSocket
from fastapi.responses import FileResponse, JSONResponse, Response
from starlette.staticfiles import StaticFiles

from pathlab import resources

from . import protocol as P
from .follow import Classroom, FollowError
from .downloads import Downloads
from .hub import Hub
from .scheduler import THREAD_PREFIX, cpu_cores
from .config import UPLOAD_MODES, ServerConfig
from .lecture import load_lecture, with_cameras
from .scenes import SceneCatalog, describe
from .uploads import UploadError, Uploads
from .session import Session
from .warptest import router as warptest_router

log = logging.getLogger("pathlab.server")
WEB_DIR = resources.web_dir()

CONNECTION_LIMIT_CLOSE = 4008      # the close code after a connection_limit error
CSP = ("default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data: blob:; "
       "connect-src 'self'; object-src 'none'; base-uri 'none'; frame-ancestors 'none'; form-action 'none'")


@dataclass
class ServerContext:
    config: ServerConfig
    catalog: SceneCatalog
    hub: Hub
    gen: int = 0
    inspect_lock: asyncio.Lock = field(default_factory=asyncio.Lock)
    sessions: set = field(default_factory=set)
    connections: dict = field(default_factory=dict)     # client address -> open connections
    refused_connections: int = 0
    downloads: Downloads = field(default_factory=Downloads)     # a pane's render saved as EXR

    def welcome(self) -> dict:
        c = self.config
        names = self.catalog.names()
        default = c.default_scene if c.default_scene in names else ("cbox" if "cbox" in names else
                                                                     (names[0] if names else None))
        return {"type": "welcome", "protocol": P.PROTOCOL_VERSION, "scenes": self.catalog.listing(),
                "default_scene": default,
                "limits": {"max_renders": c.max_renders, "max_resolution": c.max_resolution,
                           "max_spp": c.max_spp, "max_panes": P.MAX_PANES,
                           "max_message_bytes": P.MAX_MESSAGE_BYTES,
                           "max_memory_mib": c.max_memory_mib,
                           "max_messages_per_second": c.max_messages_per_second,
                           "max_connections_per_client": c.max_connections_per_client,
                           "max_upload_mib": c.max_upload_mib},
                # what a pane may choose, the page's form: every setting with its default,
                # choices or range and help, the mistakes with their rules and needs
                "settings": P.settings_schema()}

    def may_open(self, address: str) -> bool:
        """Whether a page from `address` may open a scene of its own (ServerConfig.scene_uploads)."""
        mode = self.config.scene_uploads
        if self.config.max_upload_mib <= 0 or mode == "none":
            return False
        return mode == "all" or is_loopback_address(address)

    def open_refusal(self) -> str:
        if self.config.max_upload_mib <= 0 or self.config.scene_uploads == "none":
            return "this server opens no scenes from pages"
        return ("this server opens scenes only from pages on its own machine (the instructor's "
                "can allow every page: pathlab serve --scene-uploads all)")

    def status(self) -> dict:
        """The instructor's view: every connected viewer and every render held."""
        hub = self.hub
        return {"renders": hub.active(), "in_line": len(hub.line), "max_renders": self.config.max_renders,
                "render_threads": alive_render_threads(), "workers": hub.scheduler.workers,
                "most_running": hub.scheduler.most_running,
                "memory_mib": round(hub.memory() / 2**20, 3),
                "max_memory_mib": self.config.max_memory_mib, "freed": hub.evictions,
                "scene_memory_mib": round(self.catalog.cache.bytes / 2**20, 3),
                "scene_loads": self.catalog.cache.loads,
                "refused_connections": self.refused_connections,
                "viewers": [s.describe() for s in list(self.sessions)], "jobs": hub.describe()}


def create_app(scene_dirs=None, max_renders: int = ServerConfig.max_renders,
               max_resolution: int = ServerConfig.max_resolution, max_spp: int = ServerConfig.max_spp,
               *, default_scene: str | None = None, render_threads: int | None = None,
               max_memory_mib: int = ServerConfig.max_memory_mib,
               max_messages_per_second: float = ServerConfig.max_messages_per_second,
               max_connections_per_client: int = ServerConfig.max_connections_per_client,
               render_factory=None, preload: bool = False, lecture=None,
               max_scene_memory_mib: int = ServerConfig.max_scene_memory_mib,
               max_upload_mib: int = ServerConfig.max_upload_mib,
               scene_uploads: str = ServerConfig.scene_uploads) -> FastAPI:
    """The viewer app. scene_dirs: folders of *.xml scenes (None: the built-in scenes); the
    caps bound the renders held (count and MiB), pixels per side, target spp, messages a
    second per connection and connections per client address. render_threads (default 1)
    is each render's Settings.threads; the renders share cores // render_threads worker
    threads. render_factory replaces renderer.Render (for tests). lecture: the path of a
    lecture file (None: the built-in one; server.lecture), checked now: a LectureError if bad.
    max_scene_memory_mib bounds the compiled scenes kept for the next render (server.scenes:
    a scene is parsed once while its files are unchanged). max_upload_mib and scene_uploads:
    the scenes pages may open from their own files (server.uploads: the size, and who may,
    'loopback', 'all' or 'none')."""
    if scene_uploads not in UPLOAD_MODES:
        raise ValueError(f"scene_uploads must be one of {', '.join(UPLOAD_MODES)}, not {scene_uploads!r}")
    threads = render_threads or 1
    config = ServerConfig(max_renders=max_renders, max_memory_mib=max_memory_mib,
                          max_resolution=max_resolution, max_spp=max_spp,
                          max_messages_per_second=max_messages_per_second,
                          max_connections_per_client=max_connections_per_client,
                          max_scene_memory_mib=max_scene_memory_mib, render_threads=threads,
                          default_scene=default_scene, max_upload_mib=max_upload_mib,
                          scene_uploads=scene_uploads)
    catalog = SceneCatalog(scene_dirs, max_scene_memory_mib << 20)
    catalog.opened = uploads = Uploads(catalog, max_upload_mib << 20)
    hub = Hub(max_renders, render_factory, workers=max(1, cpu_cores() // threads),
              max_memory=max_memory_mib << 20)
    ctx = ServerContext(config, catalog, hub)
    lecture_steps = load_lecture(lecture, catalog.names(), max_spp=max_spp,
                                 check_parameters=lambda name, values: catalog.get(name).check_parameters(values))
    lecture_shown = []           # the lecture with its steps' cameras as look_at, made once
    classroom = Classroom()

    @asynccontextmanager
    async def lifespan(app):
        if preload:
            entry = catalog.get(ctx.welcome()["default_scene"] or "")
            if entry is not None:
                threading.Thread(target=_preload, args=(entry,), daemon=True,
                                 name="pathlab-preload").start()
        yield
        await asyncio.to_thread(ctx.hub.shutdown)
        uploads.close()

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

    @app.post("/api/scenes/open")
    async def open_scene(request: Request, filename: str = ""):
        """A scene file (or a zip of one with its files) that a page opens: the listing entry
        of the scene, named for that page only (server.uploads)."""
        address = request.client.host if request.client else "?"
        if not same_origin(request.headers.get("origin"), request.headers.get("host")):
            return JSONResponse({"detail": "only pages of this server may open scenes"}, status_code=403)
        if not ctx.may_open(address):
            return JSONResponse({"detail": ctx.open_refusal()}, status_code=403)
        limit = max_upload_mib << 20
        declared = request.headers.get("content-length", "")
        if declared.isdigit() and int(declared) > limit:
            return JSONResponse({"detail": f"the file is {int(declared) / 2**20:.1f} MiB; this server "
                                           f"opens scenes of at most {max_upload_mib} MiB"}, status_code=413)
        data = bytearray()
        async for chunk in request.stream():
            data += chunk
            if len(data) > limit:
                return JSONResponse({"detail": f"the file is larger than {max_upload_mib} MiB, the most "
                                               f"this server opens"}, status_code=413)
        try:
            entry = await asyncio.to_thread(uploads.open, filename[:200], bytes(data))
        except UploadError as e:
            return JSONResponse({"detail": e.message}, status_code=e.status)
        return describe(entry)

    @app.get("/api/scenes/opened/{name}")
    async def opened_scene(name: str):
        """A scene a page opened, for the class that follows it (who knows its name)."""
        entry = catalog.get_opened(name)
        if entry is None:
            return JSONResponse({"detail": "no such scene: it was not opened here, or was closed"}, status_code=404)
        return describe(entry)

    @app.get("/api/status")
    async def status():
        return ctx.status()

    def scene_view(name, parameters):
        entry = catalog.get(name)
        return entry.scene(entry.check_parameters(parameters)).view()

    @app.get("/api/lecture")
    async def lecture_listing():
        if not lecture_shown:       # a step's camera is moved from its scene's: loaded once
            lecture_shown.append(await asyncio.to_thread(with_cameras, lecture_steps, scene_view))
        return lecture_shown[0]

    @app.get("/api/download/{token}")
    async def download(token: str):
        f = ctx.downloads.get(token)
        if f is None:
            return JSONResponse({"detail": "no such file: save the pane again"}, status_code=404)
        name, media_type, data = f
        return Response(data, media_type=media_type,
                        headers={"Content-Disposition": f'attachment; filename="{name}"'})

    @app.post("/api/class")
    async def new_class():
        c = classroom.create()
        return {"id": c.ident, "key": c.key}

    @app.put("/api/class/{ident}")
    async def publish_class(ident: str, request: Request):
        try:
            classroom.publish(ident, await request.body())
        except FollowError as e:
            return JSONResponse({"detail": e.message}, status_code=e.status)
        return {"ok": True}

    async def counted(ws: WebSocket, run):
        """Accept a same-origin WebSocket and run it, counted against the connections one
        client address may hold (pages and followers alike); past that, refuse it with a
        sentence the page shows."""
        if not same_origin(ws.headers.get("origin"), ws.headers.get("host")):
            await ws.close(code=1008)
            return
        address = ws.client.host if ws.client else "?"
        await ws.accept()
        if ctx.connections.get(address, 0) >= config.max_connections_per_client:
            ctx.refused_connections += 1
            await ws.send_text(json.dumps({
                "type": "error", "code": "connection_limit",
                "message": f"this server allows {config.max_connections_per_client} connections "
                           f"from one address ({address}); close a tab or ask the instructor"}))
            await ws.close(code=CONNECTION_LIMIT_CLOSE)
            return
        ctx.connections[address] = ctx.connections.get(address, 0) + 1
        try:
            await run(address)
        finally:
            ctx.connections[address] -= 1
            if not ctx.connections[address]:
                del ctx.connections[address]

    @app.websocket("/ws/follow/{ident}")
    async def follow_endpoint(ws: WebSocket, ident: str):
        await counted(ws, lambda address: classroom.follow(ws, ident))

    @app.websocket("/ws")
    async def ws_endpoint(ws: WebSocket):
        await counted(ws, lambda address: Session(ws, ctx, address).run())

    @app.exception_handler(404)
    async def not_found(request, exc):
        return JSONResponse({"detail": "not found"}, status_code=404)

    app.include_router(warptest_router(catalog))
    app.mount("/static", StaticFiles(directory=WEB_DIR), name="static")
    return app


def alive_render_threads() -> int:
    """The scheduler's worker threads still alive (at most its `workers`; they end a moment
    after the last render stops)."""
    return sum(1 for t in threading.enumerate() if t.name.startswith(THREAD_PREFIX))


def is_loopback_address(address: str) -> bool:
    """127.0.0.0/8, ::1 and localhost."""
    if address == "localhost":
        return True
    try:
        return ipaddress.ip_address(address).is_loopback
    except ValueError:
        return False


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
