# SPDX-License-Identifier: MIT
"""Closed-form lens models with exact inverses, to make distorted photos whose truth is known.

The model: the input photo is a pinhole image with a horizontal field of view ``hfov_deg``
(focal length ``f_r = w / (2 tan(hfov / 2))`` pixels); the equidistant fisheye of the same size
maps a pinhole radius ``r_u`` (pixels from the image centre) to ``r_d = f_f atan(r_u / f_r)``
with ``f_f = ratio * f_r``; the inverse is ``r_u = f_r tan(r_d / f_f)``. Straight lines of the
photo become known curves of the fisheye, which straighten constraints (Fig. 3.14 of the thesis)
must turn back into straight lines.

Coordinates are pixels with the origin at the top-left corner of the image (pixel (x, y) covers
[x, x + 1) x [y, y + 1)), as in image constraints files.
"""
import math

import numpy as np


class EquidistantFisheye:
    """The pinhole <-> equidistant fisheye mapping of a ``width`` x ``height`` image."""

    def __init__(self, width, height, hfov_deg=60.0, ratio=0.9):
        if width < 1 or height < 1:
            raise ValueError(f"image size {width}x{height} is empty")
        if not 0 < hfov_deg < 180:
            raise ValueError(f"hfov_deg must be in (0, 180), got {hfov_deg}")
        if ratio <= 0:
            raise ValueError(f"ratio must be positive, got {ratio}")
        self.width, self.height = width, height
        self.center = np.array([width / 2.0, height / 2.0])
        self.f_pinhole = width / (2.0 * math.tan(math.radians(hfov_deg) / 2.0))
        self.f_fisheye = ratio * self.f_pinhole

    def distort(self, points):
        """Pinhole points (N, 2) -> fisheye points (N, 2)."""
        d = np.asarray(points, dtype=float) - self.center
        r_u = np.linalg.norm(d, axis=-1, keepdims=True)
        r_d = self.f_fisheye * np.arctan(r_u / self.f_pinhole)
        scale = np.divide(r_d, r_u, out=np.full_like(r_u, self.f_fisheye / self.f_pinhole), where=r_u > 0)
        return self.center + d * scale

    def undistort(self, points):
        """Fisheye points (N, 2) -> pinhole points (N, 2); NaN beyond 90 degrees off axis."""
        d = np.asarray(points, dtype=float) - self.center
        r_d = np.linalg.norm(d, axis=-1, keepdims=True)
        angle = r_d / self.f_fisheye
        with np.errstate(invalid="ignore"):
            r_u = np.where(angle < math.pi / 2, self.f_pinhole * np.tan(np.minimum(angle, math.pi / 2 - 1e-9)), np.nan)
        scale = np.divide(r_u, r_d, out=np.full_like(r_d, self.f_pinhole / self.f_fisheye), where=r_d > 0)
        return self.center + d * scale

    def distort_image(self, image):
        """Resamples a pinhole photo (H, W[, C]) into the fisheye (bilinear). Returns the fisheye
        image (same dtype and shape) and a boolean (H, W) mask of the pixels that show the photo
        (the rest, beyond the photo's border, is black)."""
        image = np.asarray(image)
        h, w = image.shape[:2]
        if (w, h) != (self.width, self.height):
            raise ValueError(f"image is {w}x{h}, the lens was made for {self.width}x{self.height}")
        ys, xs = np.mgrid[0:h, 0:w]
        centres = np.stack([xs + 0.5, ys + 0.5], axis=-1).reshape(-1, 2)
        source = self.undistort(centres)
        values, valid = sample_bilinear(image, source[:, 0], source[:, 1])
        shape = image.shape
        return values.reshape(shape).astype(image.dtype), valid.reshape(h, w)


def sample_bilinear(image, x, y):
    """Bilinear samples of ``image`` (H, W[, C]) at pixel coordinates x, y (arrays, pixel
    centres at half-integers). Returns (values (N[, C]) as float, valid (N,) bool): points
    outside the image (or NaN) give 0 and valid False."""
    image = np.asarray(image, dtype=float)
    h, w = image.shape[:2]
    x = np.asarray(x, dtype=float) - 0.5
    y = np.asarray(y, dtype=float) - 0.5
    valid = np.isfinite(x) & np.isfinite(y) & (x >= -0.5) & (x <= w - 0.5) & (y >= -0.5) & (y <= h - 0.5)
    xc = np.clip(np.where(valid, x, 0), 0, w - 1)
    yc = np.clip(np.where(valid, y, 0), 0, h - 1)
    x0 = np.minimum(np.floor(xc).astype(int), w - 2 if w > 1 else 0)
    y0 = np.minimum(np.floor(yc).astype(int), h - 2 if h > 1 else 0)
    x1, y1 = np.minimum(x0 + 1, w - 1), np.minimum(y0 + 1, h - 1)
    fx, fy = xc - x0, yc - y0
    if image.ndim == 3:
        fx, fy = fx[:, None], fy[:, None]
    top = image[y0, x0] * (1 - fx) + image[y0, x1] * fx
    bottom = image[y1, x0] * (1 - fx) + image[y1, x1] * fx
    values = top * (1 - fy) + bottom * fy
    values[~valid] = 0
    return values, valid


def line_grid_curves(lens, rows=10, columns=10, samples=16, margin=0.04):
    """Polylines (fisheye pixel coordinates) that are the images of ``rows`` horizontal and
    ``columns`` vertical straight lines of the pinhole photo, evenly spaced inside the part of
    the photo that the fisheye shows, each sampled at ``samples`` points and kept ``margin``
    (a fraction of the size) inside the fisheye frame. Returns a list of (samples, 2) arrays."""
    w, h = lens.width, lens.height
    # The pinhole region the fisheye frame shows along the axes: the fisheye's half width maps
    # back to this pinhole half width.
    half_w = lens.undistort([[w * (1 - margin), h / 2]])[0, 0] - w / 2
    half_h = lens.undistort([[w / 2, h * (1 - margin)]])[0, 1] - h / 2
    half_w, half_h = min(half_w, w / 2), min(half_h, h / 2)
    curves = []
    for k in range(rows):
        y = h / 2 - half_h + 2 * half_h * (k + 0.5) / rows
        curves.append(_clipped_line(lens, [w / 2 - half_w, y], [w / 2 + half_w, y], samples, margin))
    for k in range(columns):
        x = w / 2 - half_w + 2 * half_w * (k + 0.5) / columns
        curves.append(_clipped_line(lens, [x, h / 2 - half_h], [x, h / 2 + half_h], samples, margin))
    return [c for c in curves if c is not None]


def _clipped_line(lens, a, b, samples, margin):
    """The fisheye image of the pinhole segment ab, cut to the fisheye frame shrunk by margin."""
    t = np.linspace(0.0, 1.0, 4 * samples)
    pinhole = np.outer(1 - t, a) + np.outer(t, b)
    fisheye = lens.distort(pinhole)
    lo = np.array([lens.width, lens.height]) * margin
    hi = np.array([lens.width, lens.height]) * (1 - margin)
    inside = np.all((fisheye >= lo) & (fisheye <= hi), axis=1)
    if inside.sum() < 3:
        return None
    index = np.flatnonzero(inside)
    t_in = np.linspace(t[index[0]], t[index[-1]], samples)
    return lens.distort(np.outer(1 - t_in, a) + np.outer(t_in, b))


def psnr(a, b, mask=None, peak=255.0):
    """Peak signal-to-noise ratio (dB) of two images over ``mask`` (all pixels if None)."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    diff = (a - b) ** 2
    if diff.ndim == 3:
        diff = diff.mean(axis=2)
    if mask is not None:
        diff = diff[mask]
    mse = float(diff.mean())
    return float("inf") if mse == 0 else 10.0 * math.log10(peak * peak / mse)
