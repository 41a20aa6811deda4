"""PathLab's web viewer: a FastAPI app that streams progressive renders to a browser page.

    from server import create_app, serve
    serve(host="127.0.0.1", port=8000, scene="cbox")

LIMITS (server.config) describes the server's limits with their defaults, for command lines;
reading it loads no web framework: create_app and serve are imported when first asked for.
"""
from .config import HOST, LIMITS, PORT, SCENE, UPLOAD_MODES, Limit

__all__ = ["create_app", "serve", "LIMITS", "Limit", "HOST", "PORT", "SCENE", "UPLOAD_MODES"]


def __getattr__(name: str):
    if name == "create_app":
        from .app import create_app
        return create_app
    if name == "serve":
        from .run import serve
        return serve
    raise AttributeError(f"module 'server' has no attribute {name!r}")
