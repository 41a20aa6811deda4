"""PathLab's web viewer: a FastAPI app that streams progressive renders to a browser page.

    from server import create_app, serve
    serve(host="127.0.0.1", port=8000, scene="cbox")
"""
from .app import create_app
from .run import serve

__all__ = ["create_app", "serve"]
