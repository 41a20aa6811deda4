"""The perspective camera (Mitsuba's `perspective` sensor).

Local frame: the camera looks along +z, the image's top is +y and its right is −x. `fov` is
the full angle along fov_axis. A sample at film position (x, y) ∈ [0, W) × [0, H) (row 0 at
the top) becomes the ray through the near plane; near_clip and far_clip bound it. The film's
reconstruction filter (filters.py) places each sample of a pixel on the film.
"""
from __future__ import annotations

import numpy as np

from .filters import make_filter
from .scene.description import SensorDesc


class Camera:
    def __init__(self, sensor: SensorDesc, width: int | None = None, height: int | None = None):
        self.width = int(width or sensor.width)
        self.height = int(height or sensor.height)
        m = np.asarray(sensor.to_world, np.float64)
        self.origin = m[:3, 3].copy()
        # rigid by contract; normalise columns against round-off
        self.axes = m[:3, :3] / np.linalg.norm(m[:3, :3], axis=0, keepdims=True)
        aspect = self.width / self.height
        fov = sensor.fov
        axis = sensor.fov_axis
        if axis == "smaller":
            axis = "x" if aspect <= 1 else "y"
        elif axis == "larger":
            axis = "x" if aspect >= 1 else "y"
        t = np.tan(np.radians(fov) / 2)
        if axis == "x":
            self.tan_x, self.tan_y = t, t / aspect
        elif axis == "y":
            self.tan_x, self.tan_y = t * aspect, t
        else:  # diagonal
            diag = np.sqrt(aspect * aspect + 1)
            self.tan_x, self.tan_y = t * aspect / diag, t / diag
        self.near = sensor.near_clip
        self.far = sensor.far_clip
        self.filter = make_filter(sensor.rfilter, sensor.rfilter_stddev)
        self.sample_border = sensor.sample_border

    def generate_rays(self, pixel, jx, jy):
        """Rays for pixel indices (row-major, row 0 at the top), placed on the film by the
        filter from (jx, jy) ∈ [0,1)² (the box filter: the jitter inside the pixel).
        Returns origins (3, N) float32, unit directions (3, N) float32, tfar (N,) float32."""
        px = self.filter.positions(pixel % self.width, jx, self.width, self.sample_border)
        py = self.filter.positions(pixel // self.width, jy, self.height, self.sample_border)
        # local direction on the plane z = 1: right is −x, top is +y
        x = -(2 * px / self.width - 1) * self.tan_x
        y = -(2 * py / self.height - 1) * self.tan_y
        inv = 1 / np.sqrt(x * x + y * y + 1)
        local = np.stack((x * inv, y * inv, inv))
        d = self.axes @ local
        # start on the near plane, end on the far plane (both measured along +z)
        o = self.origin[:, None] + d * (self.near / inv)
        tfar = (self.far - self.near) / inv
        return o.astype(np.float32), d.astype(np.float32), tfar.astype(np.float32)

    def project(self, points):
        """World points (3, N) → film positions (x, y) and whether they lie in front."""
        local = self.axes.T @ (points - self.origin[:, None])
        z = local[2]
        with np.errstate(divide="ignore", invalid="ignore"):
            x = (-(local[0] / z) / self.tan_x + 1) * self.width / 2
            y = (-(local[1] / z) / self.tan_y + 1) * self.height / 2
        return x, y, z > 0
