"""The `pathlab` command: render, compare, bench, sweep (batch) and serve (the web viewer)."""

__version__ = "0.1.0"
