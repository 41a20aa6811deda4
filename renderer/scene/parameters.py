"""A scene's parameters: the `<default name="..." value="..."/>` values of its file, which
`$name` substitutes wherever it is used (document.py) and a caller may override (load_scene's
defaults, like mitsuba -D). A file may declare, in a comment, which of them are worth
dragging and over what range:

    <!-- parameter alpha0: 0.001 to 1 log: roughness of the nearest plate -->
    <!-- parameter radius3: 0.05 to 2: radius of the largest light -->
    <!-- parameter wall: colour: the left wall's reflectance -->

A declared number is a slider (`log`: dragged along the logarithm); a colour is three
numbers in [0, 1]; any other default is text, checked by the loader when the scene is read
with it. `Parameter.check` turns what a page sends into the text substituted, or says why
not (SettingsError): a value outside its range, not a number, or text that could reach
beyond its attribute.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass

from ..errors import SceneError, SettingsError
from .xml import parse_xml, read_scene_bytes

#: a declaration in a comment: name, then "MIN to MAX [log]" or "colour", then a label
DECLARATION = re.compile(r"<!--\s*parameter\s+([A-Za-z_]\w{0,31})\s*:\s*(?:(colou?r)|"
                         r"([-+0-9.eE]+)\s+to\s+([-+0-9.eE]+)(\s+log)?)\s*:\s*([^<>]{0,80}?)\s*-->")
MAX_TEXT = 64          # the longest text a page may give a parameter
#: text a parameter may take: no quotes, markup, '$' or control characters
TEXT = re.compile(r"^[^\"'<>&$\x00-\x1f]{0,%d}$" % MAX_TEXT)
NUMBER = re.compile(r"^\s*[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?\s*$")


@dataclass(frozen=True)
class Parameter:
    name: str
    value: str                      # the file's default, as written
    kind: str                       # "number", "colour" or "text"
    minimum: float | None = None
    maximum: float | None = None
    log: bool = False
    label: str = ""

    def check(self, value) -> str:
        """The text that `value` substitutes for $name, or SettingsError."""
        if self.kind == "number":
            x = _number(self.name, value)
            if not self.minimum <= x <= self.maximum:
                raise SettingsError(f"parameter {self.name} = {x:g} is outside its range "
                                    f"[{self.minimum:g}, {self.maximum:g}]")
            return repr(float(x))
        if self.kind == "colour":
            parts = value if isinstance(value, (list, tuple)) else str(value).replace(",", " ").split()
            if len(parts) != 3:
                raise SettingsError(f"parameter {self.name} is a colour: three numbers in [0, 1]")
            xs = [_number(self.name, p) for p in parts]
            if not all(0 <= x <= 1 for x in xs):
                raise SettingsError(f"parameter {self.name}: a colour's numbers lie in [0, 1]")
            return ", ".join(repr(float(x)) for x in xs)
        if not isinstance(value, str) or not TEXT.match(value):
            raise SettingsError(f"parameter {self.name}: at most {MAX_TEXT} characters, without "
                                f"quotes, '<', '>', '&' or '$'")
        return value

    def to_json(self) -> dict:
        d = {"name": self.name, "value": self.value, "kind": self.kind, "label": self.label}
        if self.kind == "number":
            d.update(minimum=self.minimum, maximum=self.maximum, log=self.log)
        return d


def _number(name, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise SettingsError(f"parameter {name} is a number")
    if isinstance(value, str) and not NUMBER.match(value):
        raise SettingsError(f"parameter {name} is a number, not {value[:20]!r}")
    x = float(value)
    if not math.isfinite(x):
        raise SettingsError(f"parameter {name} must be finite")
    return x


def scene_parameters(path) -> list[Parameter]:
    """The <default>s at the top of the scene file at `path`, in the file's order, with the
    ranges its comments declare (SceneError for a file that is not a scene)."""
    path = str(path)
    text = read_scene_bytes(path).decode("utf-8")
    declared = {}
    for m in DECLARATION.finditer(text):
        name, colour, lo, hi, log, label = m.groups()
        declared[name] = (colour, lo, hi, bool(log), label)
    out = []
    for node in parse_xml(path).children:
        if node.tag != "default" or "name" not in node.attrs or "value" not in node.attrs:
            continue
        name, value = node.attrs["name"], node.attrs["value"]
        if name in (p.name for p in out):
            continue
        d = declared.get(name)
        if d and d[0]:
            out.append(Parameter(name, value, "colour", label=d[4]))
        elif d:
            try:
                lo, hi = float(d[1]), float(d[2])
            except ValueError:
                raise SceneError(f"parameter {name}: the range '{d[1]} to {d[2]}' is not two "
                                 f"numbers", path) from None
            if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi) or (d[3] and lo <= 0):
                raise SceneError(f"parameter {name}: the range [{lo:g}, {hi:g}] is empty (or "
                                 f"not positive, for a logarithmic one)", path)
            out.append(Parameter(name, value, "number", lo, hi, d[3], d[4]))
        else:
            out.append(Parameter(name, value, "text"))
    return out
