"""Write a synthetic lat-long sky (OpenEXR) for the environment-map scenes.

    python scenes/tools/make_sky.py scenes/sky.exr --width 256 --height 128
    python scenes/tools/make_sky.py scenes/tests/sky_small.exr --width 64 --height 32 --sun-width 6

A blue gradient from the horizon to the zenith, a darker ground below the horizon and a
bright sun: a Gaussian blob around the sun's direction (--sun-width degrees). Every texel
is the sky's radiance along the direction of its centre in Mitsuba's lat-long convention
(+y up; column i at u = (i + ½)/W, row j at v = j/(H − 1); see renderer/lights/envmap.py).
"""
from __future__ import annotations

import argparse

import numpy as np

from renderer.imageio import save_image

HORIZON = np.array([0.95, 0.97, 1.0])
ZENITH = np.array([0.22, 0.42, 0.9])
GROUND = np.array([0.16, 0.14, 0.11])
SUN = np.array([1.0, 0.9, 0.75])


def sky(width, height, sun_elevation, sun_azimuth, sun_width, sun_radiance):
    u = (np.arange(width) + 0.5) / width
    v = np.arange(height) / (height - 1)
    phi, theta = np.meshgrid(2 * np.pi * u, np.pi * v)
    d = np.stack([np.sin(phi) * np.sin(theta), np.cos(theta), -np.cos(phi) * np.sin(theta)], -1)
    up = d[..., 1:2]
    t = np.sqrt(np.clip(up, 0, 1))
    image = np.where(up >= 0, (1 - t) * HORIZON + t * ZENITH, GROUND)
    el, az = np.radians(sun_elevation), np.radians(sun_azimuth)
    s = np.array([np.sin(az) * np.cos(el), np.sin(el), -np.cos(az) * np.cos(el)])
    angle = np.arccos(np.clip(d @ s, -1, 1))
    image = image + sun_radiance * SUN * np.exp(-(angle / np.radians(sun_width)) ** 2)[..., None]
    return image.astype(np.float32)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out")
    ap.add_argument("--width", type=int, default=256)
    ap.add_argument("--height", type=int, default=128)
    ap.add_argument("--sun-elevation", type=float, default=35.0, help="degrees above the horizon")
    ap.add_argument("--sun-azimuth", type=float, default=60.0,
                    help="degrees from −z towards +x (u = azimuth / 360)")
    ap.add_argument("--sun-width", type=float, default=3.0, help="degrees (the Gaussian's width)")
    ap.add_argument("--sun-radiance", type=float, default=400.0)
    a = ap.parse_args(argv)
    save_image(a.out, sky(a.width, a.height, a.sun_elevation, a.sun_azimuth, a.sun_width,
                          a.sun_radiance))


if __name__ == "__main__":
    main()
