"""The `pathlab` command: render, compare, bench, sweep (batch) and serve (the web viewer)."""
