"""A server's set-up and its limits, the one home of their defaults.

ServerConfig's fields that carry a help text are the limits for a server on a LAN; LIMITS
describes them for the command lines, `pathlab serve` and `python -m server`, which make
their --max-* options from it, and create_app takes its defaults from ServerConfig. This
module imports nothing heavy: `pathlab` reads it without loading the web framework.
"""
from __future__ import annotations

from dataclasses import dataclass, field, fields

HOST = "127.0.0.1"          # the loopback: another machine reaches the server only when asked
PORT = 8000
SCENE = "cbox"              # the scene a page opens with
#: who may open a scene of their own from the page (server/uploads.py)
UPLOAD_MODES = ("loopback", "all", "none")


def limit(default, minimum, help_text):
    return field(default=default, metadata={"minimum": minimum, "help": help_text})


@dataclass
class ServerConfig:
    max_renders: int = limit(64, 1, "renders held at once, shared ones counted once")
    max_memory_mib: int = limit(2048, 1, "MiB the held renders may take")
    max_resolution: int = limit(1024, 1, "pixels a side")
    max_spp: int = limit(65536, 1, "the largest target spp")
    max_messages_per_second: float = limit(20.0, 0.1, "messages a page may send a second (pings aside)")
    max_connections_per_client: int = limit(16, 1, "connections from one address")
    max_scene_memory_mib: int = limit(2048, 1, "MiB of compiled scenes kept for the next render")
    max_upload_mib: int = limit(32, 0, "MiB of a scene a page may open from its own files (0: none)")
    #: who may open a scene of their own: pages on the server's machine (loopback), all, none
    scene_uploads: str = "loopback"
    render_threads: int = 1
    default_scene: str | None = None


@dataclass(frozen=True)
class Limit:
    """One of ServerConfig's limits as a command-line option: --max-renders for max_renders
    (a size in MiB drops its _mib: --max-memory)."""
    name: str
    default: int | float
    minimum: int | float
    help: str

    @property
    def flag(self) -> str:
        return "--" + self.name.removesuffix("_mib").replace("_", "-")

    @property
    def type(self) -> type:
        return type(self.default)


LIMITS = tuple(Limit(f.name, f.default, f.metadata["minimum"], f.metadata["help"])
               for f in fields(ServerConfig) if "help" in f.metadata)
