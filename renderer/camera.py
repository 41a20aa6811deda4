"""The cameras (Mitsuba's sensors): `perspective` (a pinhole), `thinlens` (depth of field)
and `orthographic`.

Local frame: the camera looks along +z, the image's top is +y and its right is −x. A sample
at film position (x, y) ∈ [0, W) × [0, H) (row 0 at the top) becomes a ray; near_clip and
far_clip bound it (measured along +z). The film's reconstruction filter (filters.py) places
each sample of a pixel on the film. `make_camera` picks the class of a sensor's type.

  perspective   fov is the full angle along fov_axis; the ray through the film point
                leaves the pinhole at the origin: d ∝ (x_n·tan_x, y_n·tan_y, 1).
  thinlens      a lens of radius `aperture_radius` focused at `focus_distance`: the point
                F = d·(focus / d_z) on the plane of focus is where the pinhole ray meets it;
                the ray leaves a point A uniform on the lens disk (sampling.
                square_to_concentric_disk of the lens pair of random numbers, rng.LENS)
                towards F: points on the plane of focus are sharp, the others blur.
  orthographic  parallel rays along +z from the film point (x_n, y_n/aspect) of the square
                [−1, 1] across the width, mapped by to_world (whose scale sets the extent).
"""
from __future__ import annotations

import dataclasses

import numpy as np

from .filters import make_filter
from .sampling import square_to_concentric_disk
from .scene.description import SensorDesc
from .scene.transform import lookat


class Camera:
    """The perspective (pinhole) camera; the base of the others."""
    #: whether rays need the lens pair of random numbers (generate_rays' `lens`)
    needs_lens = False

    def __init__(self, sensor: SensorDesc, width: int | None = None, height: int | None = None):
        self.width = int(width or sensor.width)
        self.height = int(height or sensor.height)
        m = np.asarray(sensor.to_world, np.float64)
        self.origin = m[:3, 3].copy()
        # rigid by contract; normalise columns against round-off
        self.axes = m[:3, :3] / np.linalg.norm(m[:3, :3], axis=0, keepdims=True)
        self.aspect = self.width / self.height
        self.tan_x, self.tan_y = self.tangents(sensor.fov, sensor.fov_axis, self.aspect)
        self.near = sensor.near_clip
        self.far = sensor.far_clip
        self.filter = make_filter(sensor.rfilter, sensor.rfilter_stddev, **sensor.rfilter_params)
        self.sample_border = sensor.sample_border

    @staticmethod
    def tangents(fov, axis, aspect):
        """tan of the half angles along x and y for `fov` degrees along `axis`."""
        if fov is None:
            return 1.0, 1.0 / aspect
        if axis == "smaller":
            axis = "x" if aspect <= 1 else "y"
        elif axis == "larger":
            axis = "x" if aspect >= 1 else "y"
        t = np.tan(np.radians(fov) / 2)
        if axis == "x":
            return t, t / aspect
        if axis == "y":
            return t * aspect, t
        diag = np.sqrt(aspect * aspect + 1)                    # diagonal
        return t * aspect / diag, t / diag

    def generate_rays(self, pixel, jx, jy, lens=None):
        """Rays for pixel indices (row-major, row 0 at the top), placed on the film by the
        filter from (jx, jy) ∈ [0,1)² (the box filter: the jitter inside the pixel), and
        for a thin lens the lens pair (u1, u2) ∈ [0,1)².
        Returns origins (3, N) float32, unit directions (3, N) float32, tfar (N,) float32."""
        px = self.filter.positions(pixel % self.width, jx, self.width, self.sample_border)
        py = self.filter.positions(pixel // self.width, jy, self.height, self.sample_border)
        # normalised film coordinates: right is −x, top is +y
        xn = -(2 * px / self.width - 1)
        yn = -(2 * py / self.height - 1)
        a, local = self.local_rays(xn, yn, lens)
        d = self.axes @ local
        # start on the near plane, end on the far plane (both measured along +z)
        o = self.origin[:, None] + d * (self.near / local[2])
        if a is not None:
            o += self.axes @ a
        tfar = (self.far - self.near) / local[2]
        return o.astype(np.float32), d.astype(np.float32), tfar.astype(np.float32)

    def local_rays(self, xn, yn, lens):
        """Camera-space origins on the plane z = 0 (None: all at the pinhole) and unit
        directions of the rays through the normalised film points (xn, yn) ∈ [−1, 1]²."""
        x, y = xn * self.tan_x, yn * self.tan_y
        inv = 1 / np.sqrt(x * x + y * y + 1)
        return None, np.stack((x * inv, y * inv, inv))

    def project(self, points):
        """World points (3, N) → film positions (x, y) and whether they lie in front."""
        local = self.axes.T @ (points - self.origin[:, None])
        z = local[2]
        with np.errstate(divide="ignore", invalid="ignore"):
            x = (-(local[0] / z) / self.tan_x + 1) * self.width / 2
            y = (-(local[1] / z) / self.tan_y + 1) * self.height / 2
        return x, y, z > 0


class ThinLensCamera(Camera):
    """A thin lens of radius `aperture_radius`, in focus at `focus_distance` (along +z)."""
    needs_lens = True

    def __init__(self, sensor: SensorDesc, width: int | None = None, height: int | None = None):
        super().__init__(sensor, width, height)
        self.aperture_radius = sensor.aperture_radius
        self.focus_distance = sensor.focus_distance

    def local_rays(self, xn, yn, lens):
        _, d = super().local_rays(xn, yn, None)
        focus = d * (self.focus_distance / d[2])              # F: on the plane of focus
        ax, ay = square_to_concentric_disk(*lens)             # A: uniform on the lens
        a = np.stack((self.aperture_radius * np.asarray(ax, np.float64),
                      self.aperture_radius * np.asarray(ay, np.float64), np.zeros(len(xn))))
        d = focus - a
        return a, d / np.linalg.norm(d, axis=0)


class OrthographicCamera(Camera):
    """Parallel rays along +z from the film's square [−1, 1] × [−1/aspect, 1/aspect] in the
    camera's xy plane; to_world (which may scale) places it."""

    def __init__(self, sensor: SensorDesc, width: int | None = None, height: int | None = None):
        super().__init__(sensor, width, height)
        m = np.asarray(sensor.to_world, np.float64)
        self.linear = m[:3, :3]
        self.axes = m[:3, :3]                # the plane's extent and the ray's length scale
        self.forward = m[:3, 2] / np.linalg.norm(m[:3, 2])

    def generate_rays(self, pixel, jx, jy, lens=None):
        px = self.filter.positions(pixel % self.width, jx, self.width, self.sample_border)
        py = self.filter.positions(pixel // self.width, jy, self.height, self.sample_border)
        local = np.stack((-(2 * px / self.width - 1), -(2 * py / self.height - 1) / self.aspect,
                          np.full(len(px), self.near)))
        o = self.origin[:, None] + self.linear @ local
        d = np.repeat(self.forward[:, None], len(px), axis=1)
        tfar = np.full(len(px), self.far - self.near)
        return o.astype(np.float32), d.astype(np.float32), tfar.astype(np.float32)

    def project(self, points):
        local = np.linalg.solve(self.linear, points - self.origin[:, None])
        x = (-local[0] + 1) * self.width / 2
        y = (-local[1] * self.aspect + 1) * self.height / 2
        return x, y, local[2] > 0


CAMERAS = {"perspective": Camera, "thinlens": ThinLensCamera,
           "orthographic": OrthographicCamera}


def make_camera(sensor: SensorDesc, width: int | None = None, height: int | None = None,
                look_at=None):
    """The camera of `sensor`, at width × height, and where `look_at` (origin, target, up:
    9 numbers) is given, moved there (an orthographic camera keeps its extent)."""
    if look_at is not None:
        sensor = moved(sensor, look_at)
    return CAMERAS[sensor.type](sensor, width, height)


def moved(sensor: SensorDesc, look_at) -> SensorDesc:
    """The sensor with its to_world replaced by Mitsuba's lookat(origin, target, up), the
    scale of the old one's axes kept (an orthographic camera's extent)."""
    o, t, up = (np.asarray(look_at[i:i + 3], np.float64) for i in (0, 3, 6))
    m = lookat(o, t, up)
    scale = np.linalg.norm(np.asarray(sensor.to_world, np.float64)[:3, :3], axis=0)
    m[:3, :3] *= scale
    return dataclasses.replace(sensor, to_world=m)


def view_of(sensor: SensorDesc, bbox) -> dict:
    """The sensor's camera as a viewer moves it: origin, a target on its view axis (the
    point nearest the middle of the scene's bounding box `bbox`, at least a tenth of the
    box's size ahead) and up, with its vertical field of view in degrees (None: orthographic)."""
    m = np.asarray(sensor.to_world, np.float64)
    origin, up, forward = m[:3, 3], m[:3, 1], m[:3, 2]
    up, forward = up / np.linalg.norm(up), forward / np.linalg.norm(forward)
    lo, hi = (np.asarray(b, np.float64) for b in bbox)
    size = float(np.linalg.norm(hi - lo)) or 1.0
    ahead = max(float(np.dot((lo + hi) / 2 - origin, forward)), 0.1 * size)
    w, h = sensor.width, sensor.height
    fov_y = None
    if sensor.fov is not None:
        fov_y = float(np.degrees(2 * np.arctan(Camera.tangents(sensor.fov, sensor.fov_axis, w / h)[1])))
    return {"origin": origin.tolist(), "target": (origin + ahead * forward).tolist(),
            "up": up.tolist(), "fov_y": fov_y, "size": size}
