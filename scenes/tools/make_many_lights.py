"""Write scenes/many_lights.xml: a furnished room lit by 400 small lamps of very unequal power.

The many-light problem: with hundreds of emitters, next-event estimation must first choose
which light to sample. The lamps' powers (radiance x area) span three decades, drawn from a
log distribution skewed towards the dim end: many faint lamps and a few bright ones carry
most of the light. Choosing lights uniformly wastes most shadow rays on lamps that
contribute almost nothing; choosing in proportion to power does far better.

    python scenes/tools/make_many_lights.py [output.xml]

Deterministic: a fixed seed, so the output is the same on every run.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

SEED = 20240611
OUT = Path(__file__).resolve().parent.parent / "many_lights.xml"

# room: x in [-W, W], y in [0, H], z in [Z0, Z1]; the camera stands near the front wall
W, H, Z0, Z1 = 2.5, 2.8, -4.0, 1.8

N_CEILING = 300          # small square lamps on the ceiling, facing down
N_WALL = 80              # small wall lamps on the back and side walls, facing into the room
N_SPHERE = 19            # small glowing spheres hanging at various heights
# plus one point light: 400 emitters in all

DECADES = 3.0            # brightest / dimmest lamp power = 10^3
SKEW = 3.0               # log10(power) = DECADES * u^SKEW: many dim lamps, a few bright ones
# radiance x area of the dimmest lamp; sets the exposure of the whole room
P_MIN = 0.0008

# the brushed metal panel on the back wall: centre x, y and half sizes
PANEL_X, PANEL_Y, PANEL_HALF = -1.2, 1.3, (0.8, 0.6)

# lamp colours (relative, luminance 1): neutral, warm, cool
WHITE = (1.0, 0.93, 0.82)
WARM = (1.0, 0.66, 0.34)
COOL = (0.62, 0.80, 1.0)


def luminance_normalised(c):
    c = np.asarray(c, float)
    return c / (0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2])


def fmt(v):
    return ", ".join(f"{x:.6g}" for x in v)


class Writer:
    def __init__(self):
        self.lines: list[str] = []

    def __call__(self, s=""):
        self.lines.append(s)

    def text(self):
        return "\n".join(self.lines) + "\n"


def powers(rng, n):
    """n lamp powers relative to the dimmest: 10^(DECADES u^SKEW), both ends included."""
    u = rng.random(n)
    u[0], u[1] = 0.0, 1.0
    rng.shuffle(u)
    return 10.0 ** (DECADES * u ** SKEW)


def colours(rng, n):
    kind = rng.choice(3, size=n, p=[0.7, 0.18, 0.12])
    table = np.array([luminance_normalised(c) for c in (WHITE, WARM, COOL)])
    return table[kind]


def rectangle(w, name, half, rot, pos, radiance):
    """A square lamp of half-size `half`; rot is a list of (axis, angle) applied in order."""
    w(f'    <shape type="rectangle" id="{name}">')
    w('        <transform name="to_world">')
    w(f'            <scale x="{half:.4g}" y="{half:.4g}" z="1"/>')
    for axis, angle in rot:
        w(f'            <rotate {axis}="1" angle="{angle:g}"/>')
    w(f'            <translate x="{pos[0]:.4f}" y="{pos[1]:.4f}" z="{pos[2]:.4f}"/>')
    w('        </transform>')
    w('        <ref id="lamp"/>')
    w(f'        <emitter type="area"><rgb name="radiance" value="{fmt(radiance)}"/></emitter>')
    w('    </shape>')


def wall(w, name, bsdf, scale, rot, pos):
    w(f'    <shape type="rectangle" id="{name}">')
    w('        <transform name="to_world">')
    w(f'            <scale x="{scale[0]:g}" y="{scale[1]:g}" z="1"/>')
    for axis, angle in rot:
        w(f'            <rotate {axis}="1" angle="{angle:g}"/>')
    w(f'            <translate x="{pos[0]:g}" y="{pos[1]:g}" z="{pos[2]:g}"/>')
    w('        </transform>')
    w(f'        <ref id="{bsdf}"/>')
    w('    </shape>')


def cube(w, name, bsdf, scale, angle, pos):
    w(f'    <shape type="cube" id="{name}">')
    w('        <transform name="to_world">')
    w(f'            <scale x="{scale[0]:g}" y="{scale[1]:g}" z="{scale[2]:g}"/>')
    w(f'            <rotate y="1" angle="{angle:g}"/>')
    w(f'            <translate x="{pos[0]:g}" y="{pos[1]:g}" z="{pos[2]:g}"/>')
    w('        </transform>')
    w(f'        <ref id="{bsdf}"/>')
    w('    </shape>')


def build() -> str:
    rng = np.random.default_rng(SEED)
    n_area = N_CEILING + N_WALL + N_SPHERE
    power = powers(rng, n_area) * P_MIN
    colour = colours(rng, n_area)

    w = Writer()
    w('<?xml version="1.0" encoding="utf-8"?>')
    w("<!-- Many lights: a furnished room lit by 400 small emitters (300 ceiling lamps, 80 wall")
    w("     lamps, 19 hanging glowing spheres, one point light) whose powers span three")
    w("     decades, most of them dim and a few bright. Next-event estimation must pick one")
    w("     light per shading point: picking in proportion to power beats picking uniformly")
    w("     by a wide margin. Written by scenes/tools/make_many_lights.py; do not edit by")
    w("     hand. Linear RGB. -->")
    w('<scene version="3.0.0">')
    w('    <integrator type="path">')
    w('        <integer name="max_depth" value="6"/>')
    w('    </integrator>')
    w()
    w('    <sensor type="perspective">')
    w('        <float name="fov" value="55"/>')
    w('        <string name="fov_axis" value="x"/>')
    w('        <float name="near_clip" value="0.01"/>')
    w('        <float name="far_clip" value="100"/>')
    w('        <transform name="to_world">')
    w(f'            <lookat origin="0, 1.4, {Z1 - 0.3:g}" target="0, 1.0, {Z0:g}" up="0, 1, 0"/>')
    w('        </transform>')
    w('        <sampler type="independent">')
    w('            <integer name="sample_count" value="64"/>')
    w('        </sampler>')
    w('        <film type="hdrfilm">')
    w('            <integer name="width" value="256"/>')
    w('            <integer name="height" value="256"/>')
    w('            <rfilter type="box"/>')
    w('        </film>')
    w('    </sensor>')
    w()
    w('    <bsdf type="diffuse" id="plaster"><rgb name="reflectance" value="0.72, 0.68, 0.62"/></bsdf>')
    w('    <bsdf type="diffuse" id="ceiling-paint"><rgb name="reflectance" value="0.78, 0.78, 0.76"/></bsdf>')
    w('    <bsdf type="diffuse" id="blue-wall"><rgb name="reflectance" value="0.22, 0.33, 0.48"/></bsdf>')
    w('    <bsdf type="diffuse" id="floorboards"><rgb name="reflectance" value="0.42, 0.27, 0.16"/></bsdf>')
    w('    <bsdf type="diffuse" id="wood"><rgb name="reflectance" value="0.55, 0.38, 0.22"/></bsdf>')
    w('    <bsdf type="diffuse" id="green-paint"><rgb name="reflectance" value="0.18, 0.42, 0.36"/></bsdf>')
    w('    <bsdf type="diffuse" id="clay"><rgb name="reflectance" value="0.70, 0.30, 0.20"/></bsdf>')
    w('    <bsdf type="diffuse" id="lamp"><rgb name="reflectance" value="0.8, 0.8, 0.8"/></bsdf>')
    w('    <bsdf type="roughconductor" id="brushed-metal">')
    w('        <string name="material" value="none"/>')
    w('        <string name="distribution" value="ggx"/>')
    w('        <float name="alpha" value="0.2"/>')
    w('        <rgb name="specular_reflectance" value="0.85, 0.85, 0.85"/>')
    w('    </bsdf>')
    w()
    w('    <!-- the room: six walls facing inwards -->')
    cx, cz, hx, hz = 0.0, (Z0 + Z1) / 2, W, (Z1 - Z0) / 2
    wall(w, "floor", "floorboards", (hx, hz), [("x", -90)], (cx, 0, cz))
    wall(w, "ceiling", "ceiling-paint", (hx, hz), [("x", 90)], (cx, H, cz))
    wall(w, "back-wall", "plaster", (hx, H / 2), [], (cx, H / 2, Z0))
    wall(w, "front-wall", "plaster", (hx, H / 2), [("y", 180)], (cx, H / 2, Z1))
    wall(w, "left-wall", "plaster", (hz, H / 2), [("y", 90)], (-W, H / 2, cz))
    wall(w, "right-wall", "blue-wall", (hz, H / 2), [("y", -90)], (W, H / 2, cz))
    w('    <!-- a brushed metal panel on the back wall -->')
    wall(w, "metal-panel", "brushed-metal", PANEL_HALF, [], (PANEL_X, PANEL_Y, Z0 + 0.01))
    w()
    w('    <!-- furniture -->')
    cube(w, "table", "wood", (0.55, 0.36, 0.35), 12, (0.1, 0.36, -2.3))
    cube(w, "cabinet", "green-paint", (0.45, 0.85, 0.35), -8, (1.75, 0.85, -3.4))
    cube(w, "crate", "wood", (0.28, 0.28, 0.28), 35, (1.2, 0.28, -1.0))
    w('    <shape type="sphere" id="ball">')
    w('        <point name="center" value="0.0, 0.98, -2.35"/>')
    w('        <float name="radius" value="0.26"/>')
    w('        <ref id="clay"/>')
    w('    </shape>')
    w('    <shape type="sphere" id="metal-ball">')
    w('        <point name="center" value="-1.15, 0.35, -1.3"/>')
    w('        <float name="radius" value="0.35"/>')
    w('        <ref id="brushed-metal"/>')
    w('    </shape>')
    w()

    k = 0
    w(f'    <!-- {N_CEILING} ceiling lamps, facing down -->')
    # jittered grid over the ceiling, a margin from the walls
    nx, nz = 15, 20
    cells = rng.permutation(nx * nz)[:N_CEILING]
    for i, c in enumerate(cells):
        gx, gz = c % nx, c // nx
        x = -W + 0.2 + (gx + 0.2 + 0.6 * rng.random()) * (2 * W - 0.4) / nx
        z = Z0 + 0.2 + (gz + 0.2 + 0.6 * rng.random()) * (Z1 - Z0 - 0.4) / nz
        half = rng.uniform(0.02, 0.06)
        area = (2 * half) ** 2
        rad = colour[k] * power[k] / area
        rectangle(w, f"ceiling-lamp-{i:03d}", half, [("x", 90)], (x, H - 0.002, z), rad)
        k += 1
    w()
    w(f'    <!-- {N_WALL} wall lamps, facing into the room -->')
    walls = rng.choice(3, size=N_WALL, p=[0.4, 0.3, 0.3])      # back, left, right
    for i, which in enumerate(walls):
        y = rng.uniform(0.9, H - 0.35)
        half = rng.uniform(0.02, 0.05)
        area = (2 * half) ** 2
        rad = colour[k] * power[k] / area
        if which == 0:
            x = rng.uniform(-W + 0.15, W - 0.15)
            if abs(x - PANEL_X) < PANEL_HALF[0] + 0.1 and y < PANEL_Y + PANEL_HALF[1] + 0.1:
                y = rng.uniform(PANEL_Y + PANEL_HALF[1] + 0.15, H - 0.15)   # above the panel
            pos, rot = (x, y, Z0 + 0.002), []
        elif which == 1:
            pos, rot = (-W + 0.002, y, rng.uniform(Z0 + 0.15, Z1 - 0.4)), [("y", 90)]
        else:
            pos, rot = (W - 0.002, y, rng.uniform(Z0 + 0.15, Z1 - 0.4)), [("y", -90)]
        rectangle(w, f"wall-lamp-{i:03d}", half, rot, pos, rad)
        k += 1
    w()
    w(f'    <!-- {N_SPHERE} small glowing spheres hanging at various heights -->')
    for i in range(N_SPHERE):
        r = rng.uniform(0.015, 0.03)
        while True:
            x, z = rng.uniform(-W + 0.3, W - 0.3), rng.uniform(Z0 + 0.3, Z1 - 1.2)
            y = rng.uniform(1.5, H - 0.25)
            # not right above the ball on the table, where the bulb hangs
            if np.hypot(x - 0.0, z + 2.35) > 0.4:
                break
        area = 4 * np.pi * r * r
        rad = colour[k] * power[k] / area
        w(f'    <shape type="sphere" id="hanging-lamp-{i:02d}">')
        w(f'        <point name="center" value="{x:.4f}, {y:.4f}, {z:.4f}"/>')
        w(f'        <float name="radius" value="{r:.4g}"/>')
        w('        <ref id="lamp"/>')
        w(f'        <emitter type="area"><rgb name="radiance" value="{fmt(rad)}"/></emitter>')
        w('    </shape>')
        k += 1
    w()
    # the point light's power on the same scale: an area lamp of power P radiates
    # pi * P * radiance units in all; a point light 4 pi I. So I = P / 4.
    w('    <!-- one point light, a bare warm bulb above the table, as bright as the brightest lamp -->')
    w('    <emitter type="point">')
    w('        <point name="position" value="0.0, 2.1, -2.35"/>')
    bulb = luminance_normalised(WARM) * 10.0 ** DECADES * P_MIN
    w(f'        <rgb name="intensity" value="{fmt(bulb / 4)}"/>')
    w('    </emitter>')
    w('</scene>')
    return w.text()


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    out = Path(argv[0]) if argv else OUT
    out.write_text(build())
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
