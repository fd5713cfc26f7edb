# SPDX-License-Identifier: MIT
"""Writes a paneling design with a known answer (docs/paneling.md): a reference surface F as a
triangle OBJ, a panel layout on F as a quad OBJ, and the design JSON naming both.

The surfaces are analytic, parametrised by (u, v). The layout is the grid of iso-parameter
lines respaced to about the panel size (by arc length); the reference mesh is the same grid
refined --refine times in each direction (each layout quad split bilinearly in parameter
space), so every layout vertex is exactly a reference vertex and lies on the analytic surface.
The perturbed variant (--perturb S) moves interior layout vertices tangentially by up to S
metres (in parameter space, so they stay on the surface) before the refinement.

Cases (thesis chapter 4 and /work/shared/DATA.md):
  hypar     hyperbolic paraboloid roof z = 6 ((x/30)^2 - (y/20)^2) over 60 x 40 m: every panel
            is exactly a paraboloid patch (~650 panels at 2 m, ~2,100 at 1.1 m, ~8,500 at 0.55 m)
  cylinder  facade: a 90 degree sector of a cylinder of radius 20 m, 12 m high; bands of panels
            along the axis, all congruent: one cylinder mold can make every panel
  plane     a flat 20 x 10 m plane: one plane, no mold
  torus     pavilion: the upper half of a torus R = 30 m, r = 12 m; panels in rings, all the
            panels of a ring congruent: molds <= number of rings
  canopy    four Gaussian bumps over 100 x 60 m: generic freeform
  arcs      thesis Fig. 4.5: a strip (one panel high) extruded from a planar curve of
            tangent-continuous circle arcs, one arc per segment, radii 25 down to 5 m
  crease    thesis Fig. 4.18: a tower facade whose plan is a pointed arch, two cylinder wings
            of radius 20 m meeting at a vertical crease of 30 degrees; the design lists the
            crease's layout edges ("creases")
  subd_roof freeform roof over 60 x 40 m with an off-centre courtyard, given as a Catmull-Clark
            control cage (reference = its limit surface, layout = the cage refined --level times,
            the engine evaluates both with OpenSubdiv); no reference or layout OBJ is written.
            608 panels at --panel-size 2, 8,192 at --panel-size 0.54 (--level 2)

usage: make_panel_design.py CASE [--panel-size M] [--perturb S] [--seed N] [--refine K]
                            [--level L] [--out DIR] [--force]
Only Python 3 and numpy.
"""
import argparse
import json
import math
import os
import pathlib
import sys
import tempfile

import numpy as np

CASES = ("hypar", "cylinder", "plane", "torus", "canopy", "arcs", "cone", "subd_roof", "crease")


# ------------------------------------------------------------------------------ the surfaces
# Each surface maps parameter arrays (u, v) of any shape to points (..., 3) in metres.

def hypar_point(u, v):
    """z = 6 ((x/30)^2 - (y/20)^2): 6 m rise along x, 6 m sag along y; (u, v) = (x, y)."""
    return np.stack([u, v, 6.0 * ((u / 30.0) ** 2 - (v / 20.0) ** 2)], axis=-1)


CYLINDER_RADIUS = 20.0


def cylinder_point(u, v):
    """Axis = z; u = angle in [0, pi/2], v = height in [0, 12]."""
    return np.stack([CYLINDER_RADIUS * np.cos(u), CYLINDER_RADIUS * np.sin(u), v], axis=-1)


def plane_point(u, v):
    return np.stack([u, v, np.zeros_like(np.asarray(u, dtype=float) + v)], axis=-1)


TORUS_R, TORUS_r = 30.0, 12.0


def torus_point(u, v):
    """u = angle about the axis z, v = angle about the tube in [0, pi]: z = r sin v >= 0."""
    rho = TORUS_R + TORUS_r * np.cos(v)
    return np.stack([rho * np.cos(u), rho * np.sin(u), TORUS_r * np.sin(v)], axis=-1)


# (x0, y0, height, sigma) in metres
CANOPY_BUMPS = ((-26.0, -12.0, 12.0, 12.0), (22.0, -11.0, 9.0, 10.0),
                (-17.0, 14.0, 8.0, 9.0), (27.0, 15.0, 10.0, 11.0))


CONE_HALF_ANGLE = math.radians(60.0)
CONE_SLANT = (6.0, 12.0)    # distances from the apex along the slope, metres
CONE_SECTOR = math.pi / 3   # 60 degrees around the axis


def cone_point(u, v):
    """Axis = z, apex at (0, 0, 12 cos(alpha)) so the eaves (v = 12) sit at z = 0; u = angle
    around the axis in [0, pi/3], v = distance from the apex along the slope."""
    sa, ca = math.sin(CONE_HALF_ANGLE), math.cos(CONE_HALF_ANGLE)
    return np.stack([v * sa * np.cos(u), v * sa * np.sin(u), CONE_SLANT[1] * ca - v * ca], axis=-1)


CREASE_RADIUS = 20.0
CREASE_ANGLE = math.radians(30.0)  # between the wings' normals at the crease
CREASE_WING = 10.0                 # arc length of each wing, metres
CREASE_HEIGHT = 12.0


def crease_point(u, v):
    """Plan: two circle arcs of radius 20 m, mirror images, meeting at the origin where their
    tangents (and so the facade's normals) differ by 30 degrees; u = signed arc length from the
    crease in [-10, 10], v = height. Each wing turns away from the other, so the plan is a
    pointed arch and the crease a vertical ridge."""
    u = np.asarray(u, dtype=float)
    s = np.abs(u)
    h0 = -0.5 * CREASE_ANGLE
    heading = h0 - s / CREASE_RADIUS
    x = CREASE_RADIUS * (np.sin(h0) - np.sin(heading))
    y = CREASE_RADIUS * (np.cos(heading) - np.cos(h0))
    return np.stack([np.where(u < 0, -x, x), y, np.asarray(v, dtype=float) + 0 * u], axis=-1)


# Design keys a case sets beyond the defaults of make_design.
CASE_DESIGN_KEYS = {
    # The cone is exact and made from one configurable mold; cylinders need one mold per ring
    # and still miss the cone's varying curvature, planes do not fit 2 m panels at all. The
    # costs (relative, glass-like, per m2 as the shipped sets) make panel.cone the cheapest
    # curved type; the plane stays cheaper per m2 but cannot meet the thresholds.
    "cone": {
        "panel_types": ["panel.plane", "panel.cylinder", "panel.paraboloid", "panel.cone"],
        "costs": {
            "panel.plane": {"mold": 0, "panel": 1.0, "per": "m2", "assumptions": "flat stock, no mold"},
            "panel.cylinder": {"mold": 20, "panel": 1.5, "per": "m2", "assumptions": "bending machine set-up"},
            "panel.paraboloid": {"mold": 200, "panel": 12, "per": "panel", "assumptions": "custom slumping mold"},
            "panel.cone": {"mold": 10, "panel": 1.2, "per": "m2",
                           "assumptions": "configurable conical mold, one per opening angle"},
        },
    },
}


def canopy_height(x, y):
    z = np.zeros_like(np.asarray(x, dtype=float) + y)
    for x0, y0, height, sigma in CANOPY_BUMPS:
        z = z + height * np.exp(-((x - x0) ** 2 + (y - y0) ** 2) / (2.0 * sigma ** 2))
    return z


def canopy_point(u, v):
    return np.stack([u, v, canopy_height(u, v)], axis=-1)


ARCS_LENGTH = 40.0  # metres of curve
ARCS_RADII = (25.0, 5.0)


class ArcCurve:
    """A planar curve of n tangent-continuous circle arcs of equal length, radii linear from
    25 to 5 m, all turning left, starting at the origin heading along +x. The curvature grows
    along the curve, so it spirals inwards and never crosses itself."""

    def __init__(self, count, length=ARCS_LENGTH):
        self.count = count
        self.arc_length = length / count
        self.radii = np.linspace(ARCS_RADII[0], ARCS_RADII[1], count)
        self.starts, self.headings = [np.zeros(2)], [0.0]
        for r in self.radii:
            p, h = self.starts[-1], self.headings[-1]
            centre = p + r * np.array([-math.sin(h), math.cos(h)])
            h2 = h + self.arc_length / r
            self.starts.append(centre + r * np.array([math.sin(h2), -math.cos(h2)]))
            self.headings.append(h2)

    def point(self, s):
        """Points (..., 2) at arc lengths s in [0, count * arc_length]; a join belongs to the
        arc it starts (the last point to the last arc)."""
        s = np.asarray(s, dtype=float)
        arc = np.clip(np.floor(s / self.arc_length + 1e-9).astype(int), 0, self.count - 1)
        out = np.empty(s.shape + (2,))
        for k in np.unique(arc):
            mask = arc == k
            r, h, p = self.radii[k], self.headings[k], self.starts[k]
            centre = p + r * np.array([-math.sin(h), math.cos(h)])
            angle = h + (s[mask] - k * self.arc_length) / r
            out[mask, 0] = centre[0] + r * np.sin(angle)
            out[mask, 1] = centre[1] - r * np.cos(angle)
        return out


def arcs_point_function(curve):
    def point(u, v):
        xy = curve.point(u)
        return np.concatenate([xy, np.asarray(v, dtype=float)[..., None] + 0.0 * xy[..., :1]], axis=-1)
    return point


# ------------------------------------------------------------------------------ the grids

def respaced(point, fixed, lo, hi, count, along_u, lines=9, samples=2001):
    """`count` + 1 parameter values from lo to hi at equal arc length along iso-lines, the
    cumulative arc length averaged over `lines` iso-lines of the other parameter (`fixed` is
    its (lo, hi)): iso-parameter lines respaced to the panel size."""
    t = np.linspace(lo, hi, samples)
    total = np.zeros(samples)
    for w in np.linspace(fixed[0], fixed[1], lines):
        other = np.full_like(t, w)
        p = point(t, other) if along_u else point(other, t)
        total[1:] += np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))
    total /= lines
    values = np.interp(np.linspace(0.0, total[-1], count + 1), total, t)
    values[0], values[-1] = lo, hi
    return values


def arc_length(point, fixed_value, lo, hi, along_u, samples=2001):
    t = np.linspace(lo, hi, samples)
    other = np.full_like(t, fixed_value)
    p = point(t, other) if along_u else point(other, t)
    return float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum())


def panels_for(length, size):
    return max(1, int(round(length / size)))


def build_case(name, size):
    """Returns (point function, u values, v values, u periodic, description, known answer)."""
    if name == "hypar":
        nu = panels_for(arc_length(hypar_point, 0.0, -30, 30, True), size)
        nv = panels_for(arc_length(hypar_point, 0.0, -20, 20, False), size)
        u = respaced(hypar_point, (-20, 20), -30, 30, nu, True)
        v = respaced(hypar_point, (-30, 30), -20, 20, nv, False)
        return (hypar_point, u, v, False,
                "hyperbolic paraboloid roof z = 6 ((x/30)^2 - (y/20)^2), 60 x 40 m, 6 m sag",
                "every panel is exactly a paraboloid patch: panel.paraboloid reaches zero "
                "divergence and zero kink")
    if name == "cylinder":
        nu = panels_for(CYLINDER_RADIUS * math.pi / 2, size)
        nv = panels_for(12.0, size)
        return (cylinder_point, np.linspace(0, math.pi / 2, nu + 1), np.linspace(0, 12, nv + 1), False,
                f"cylindrical facade, radius {CYLINDER_RADIUS:g} m, 90 degree sector, 12 m high, "
                f"{nu} bands along the axis",
                "all panels are congruent patches of one cylinder of radius 20 m: one "
                "panel.cylinder mold (at most one per band) makes every panel exactly")
    if name == "plane":
        nu, nv = panels_for(20.0, size), panels_for(10.0, size)
        return (plane_point, np.linspace(0, 20, nu + 1), np.linspace(0, 10, nv + 1), False,
                "flat 20 x 10 m plane z = 0", "one panel.plane covers everything: no mold")
    if name == "torus":
        nu = panels_for(2 * math.pi * TORUS_R, size)
        nv = panels_for(math.pi * TORUS_r, size)
        return (torus_point, np.linspace(0, 2 * math.pi, nu + 1), np.linspace(0, math.pi, nv + 1), True,
                f"torus pavilion R = {TORUS_R:g} m, r = {TORUS_r:g} m, upper half, {nv} rings of {nu} panels",
                f"rotational symmetry: the {nu} panels of a ring are congruent, so at most {nv} "
                "molds (one per ring) give zero divergence (panel.torus fits each exactly)")
    if name == "canopy":
        nu = panels_for(arc_length(canopy_point, 0.0, -50, 50, True), size)
        nv = panels_for(arc_length(canopy_point, 0.0, -30, 30, False), size)
        u = respaced(canopy_point, (-30, 30), -50, 50, nu, True)
        v = respaced(canopy_point, (-50, 50), -30, 30, nv, False)
        return (canopy_point, u, v, False,
                "canopy of four Gaussian bumps over 100 x 60 m",
                "generic freeform: no exact answer; mixed panel types expected")
    if name == "arcs":
        count = panels_for(ARCS_LENGTH, size)
        curve = ArcCurve(count)
        height = ARCS_LENGTH / count
        radii = ", ".join(f"{r:.4g}" for r in curve.radii)
        return (arcs_point_function(curve), np.arange(count + 1) * curve.arc_length,
                np.array([0.0, height]), False,
                f"thesis Fig. 4.5: strip {height:.4g} m high along {count} tangent-continuous circle "
                f"arcs of {curve.arc_length:.4g} m, radii {radii} m",
                f"segment i is exactly a cylinder of radius r_i: {count} cylinder molds give zero "
                "kink; fewer molds trade kinks for mold reuse (set cover, 4.3.2)")
    if name == "cone":
        lo, hi = CONE_SLANT
        nu = panels_for(hi * math.sin(CONE_HALF_ANGLE) * CONE_SECTOR, size)
        nv = panels_for(hi - lo, size)
        return (cone_point, np.linspace(0, CONE_SECTOR, nu + 1), np.linspace(lo, hi, nv + 1), False,
                f"conical roof, half opening angle {math.degrees(CONE_HALF_ANGLE):g} degrees, "
                f"{lo:g} to {hi:g} m from the apex, 60 degree sector, {nv} rings of {nu} panels",
                "every panel is a patch of one right circular cone: one panel.cone mold (alpha = "
                "60 degrees, each panel at its own distance from the apex) makes every panel exactly")
    if name == "crease":
        wing = panels_for(CREASE_WING, size)
        nv = panels_for(CREASE_HEIGHT, size)
        return (crease_point, np.linspace(-CREASE_WING, CREASE_WING, 2 * wing + 1), np.linspace(0, CREASE_HEIGHT, nv + 1),
                False,
                f"tower facade with a sharp crease: two cylinder wings of radius {CREASE_RADIUS:g} m, "
                f"{CREASE_WING:g} m wide each, {CREASE_HEIGHT:g} m high, meeting at a vertical crease of "
                f"{math.degrees(CREASE_ANGLE):g} degrees, {wing} panel columns per wing",
                f"every panel is a patch of one cylinder of radius {CREASE_RADIUS:g} m: one panel.cylinder "
                f"mold makes every panel; across the crease the panels kink by "
                f"{math.degrees(CREASE_ANGLE):g} degrees, elsewhere by 0")
    raise ValueError(name)


def parameter_grid(u, v, periodic):
    """(NU, NV, 2) parameters of the layout vertices; periodic u drops the repeated column."""
    columns = u[:-1] if periodic else u
    uu, vv = np.meshgrid(columns, v, indexing="ij")
    return np.stack([uu, vv], axis=-1)


def perturb(grid, point, u, v, periodic, amount, rng):
    """Moves interior vertices by up to `amount` metres in a random tangent direction, in
    parameter space (so they stay on the surface), clamped to 0.35 of the local grid step so
    no quad folds."""
    if amount <= 0:
        return grid
    out = grid.copy()
    nu, nv = grid.shape[:2]
    i_range = range(nu) if periodic else range(1, nu - 1)
    du_all = np.diff(u)
    dv_all = np.diff(v)
    eps = 1e-6
    for i in i_range:
        for j in range(1, nv - 1):
            pu, pv = grid[i, j]
            su = (point(np.array(pu + eps), np.array(pv)) - point(np.array(pu - eps), np.array(pv))) / (2 * eps)
            sv = (point(np.array(pu), np.array(pv + eps)) - point(np.array(pu), np.array(pv - eps))) / (2 * eps)
            radius = amount * math.sqrt(rng.uniform())
            angle = rng.uniform(0, 2 * math.pi)
            step_u = min(du_all[i - 1] if i > 0 else du_all[-1], du_all[min(i, len(du_all) - 1)])
            step_v = min(dv_all[j - 1], dv_all[j])
            delta_u = np.clip(radius * math.cos(angle) / np.linalg.norm(su), -0.35 * step_u, 0.35 * step_u)
            delta_v = np.clip(radius * math.sin(angle) / np.linalg.norm(sv), -0.35 * step_v, 0.35 * step_v)
            out[i, j] = (pu + delta_u, pv + delta_v)
    return out


def refine(grid, u, periodic, k):
    """Fine parameter grid: every layout quad split k x k bilinearly in parameter space. Layout
    vertex (i, j) is fine vertex (k i, k j) exactly."""
    nu, nv = grid.shape[:2]
    quads_u = nu if periodic else nu - 1
    corners = grid
    if periodic:  # unwrap: the column after the last is the first, one period on
        period = u[-1] - u[0]
        wrap = grid[:1].copy()
        wrap[..., 0] += period
        corners = np.concatenate([grid, wrap], axis=0)
    fu = quads_u * k + (0 if periodic else 1)
    fv = (nv - 1) * k + 1
    fine = np.empty((fu, fv, 2))
    for a in range(fu):
        i, s = min(a // k, quads_u - 1), (a - min(a // k, quads_u - 1) * k) / k
        for b in range(fv):
            j, t = min(b // k, nv - 2), (b - min(b // k, nv - 2) * k) / k
            if s == 0 and t == 0:
                fine[a, b] = corners[i, j]
                continue
            fine[a, b] = ((1 - s) * (1 - t) * corners[i, j] + s * (1 - t) * corners[i + 1, j]
                          + (1 - s) * t * corners[i, j + 1] + s * t * corners[i + 1, j + 1])
    return fine


def quads(nu, nv, periodic):
    """Vertex index loops (0-based) of the grid's quads, counter-clockwise in (u, v)."""
    index = lambda i, j: (i % nu) * nv + j
    columns = nu if periodic else nu - 1
    return [(index(i, j), index(i + 1, j), index(i + 1, j + 1), index(i, j + 1))
            for i in range(columns) for j in range(nv - 1)]


# ------------------------------------------------------------------------------ writing

def obj_text(points, faces, header):
    lines = [f"# {line}" for line in header]
    lines += ["v %.17g %.17g %.17g" % tuple(p) for p in points]
    lines += ["f " + " ".join(str(i + 1) for i in face) for face in faces]
    return "\n".join(lines) + "\n"


def write_atomically(path, text, force):
    """Writes to a temporary file in the same folder, then renames; refuses to replace an
    existing file unless `force` (os.link fails if the name exists, so no race)."""
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(handle, "w") as stream:
            stream.write(text)
        if force:
            os.replace(temporary, path)
        else:
            os.link(temporary, path)
            os.unlink(temporary)
    except BaseException:
        if os.path.exists(temporary):
            os.unlink(temporary)
        raise


def edge_lengths(points, faces):
    lengths = []
    for face in faces:
        for a, b in zip(face, face[1:] + face[:1]):
            lengths.append(np.linalg.norm(points[a] - points[b]))
    return np.array(lengths)


def quad_areas(points, faces):
    f = np.array(faces)
    p0, p1, p2, p3 = (points[f[:, k]] for k in range(4))
    return 0.5 * (np.linalg.norm(np.cross(p1 - p0, p2 - p0), axis=1)
                  + np.linalg.norm(np.cross(p2 - p0, p3 - p0), axis=1))


# ------------------------------------------------------------------------------ subd_roof

SUBD_ROOF_SIZE = (60.0, 40.0)          # footprint, metres, centred at the origin
SUBD_ROOF_COURTYARD = (-20.0, -10.0, -5.0, 5.0)  # x0, x1, y0, y1 of the hole, metres
SUBD_ROOF_REFERENCE_LEVEL = 4          # limit-surface tessellation of the AABB tree (1..6 in a design)


def subd_roof_height(x, y):
    """Control heights of the cage: a saddle with a raised crown and a sloping eave, so the
    limit surface has curvature of both signs and no symmetry."""
    return (6.0 + 2.5 * ((x / 30.0) ** 2 - (y / 20.0) ** 2)
            + 5.0 * np.exp(-((x - 12.0) ** 2 + (y + 4.0) ** 2) / 250.0) + 0.04 * x - 0.03 * y)


def subd_roof_cage(panel_size, level):
    """Cage vertices (#V x 3) and quads (vertex loops, counter-clockwise seen from above) whose
    faces refined `level` times are about `panel_size` wide: cage cells of panel_size 2^level.
    Cells whose centre lies in the courtyard are left out, which gives an inner boundary whose
    corners are irregular (three faces at a boundary vertex)."""
    width, depth = SUBD_ROOF_SIZE
    cell = panel_size * 2 ** level
    nx, ny = max(3, int(round(width / cell))), max(3, int(round(depth / cell)))
    xs, ys = np.linspace(-width / 2, width / 2, nx + 1), np.linspace(-depth / 2, depth / 2, ny + 1)
    x0, x1, y0, y1 = SUBD_ROOF_COURTYARD
    cells = []
    for i in range(nx):
        for j in range(ny):
            cx, cy = 0.5 * (xs[i] + xs[i + 1]), 0.5 * (ys[j] + ys[j + 1])
            inside = x0 <= cx <= x1 and y0 <= cy <= y1
            # The hole must not reach the outer boundary (a vertex there would be non-manifold).
            if inside and 0 < i < nx - 1 and 0 < j < ny - 1:
                continue
            cells.append((i, j))
    index = {}
    points = []
    faces = []
    for i, j in cells:
        loop = []
        for a, b in ((i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)):
            if (a, b) not in index:
                index[(a, b)] = len(points)
                points.append((xs[a], ys[b], float(subd_roof_height(xs[a], ys[b]))))
            loop.append(index[(a, b)])
        faces.append(loop)
    return np.array(points), faces, (nx, ny)


def make_subd_roof(out, panel_size=2.0, level=2, force=False):
    """Writes subd_roof_cage.obj and subd_roof.json; returns what was written."""
    if not panel_size > 0:
        raise ValueError(f"--panel-size must be > 0, got {panel_size}")
    if not 0 <= level <= 6:
        raise ValueError(f"--level must be in [0, 6], got {level}")
    points, faces, grid = subd_roof_cage(panel_size, level)
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = {"cage": out / "subd_roof_cage.obj", "design": out / "subd_roof.json"}
    existing = [str(p) for p in paths.values() if p.exists()]
    if existing and not force:
        raise FileExistsError(f"refusing to overwrite {', '.join(existing)} (use --force)")
    panels = len(faces) * 4 ** level
    description = (f"freeform roof over {SUBD_ROOF_SIZE[0]:g} x {SUBD_ROOF_SIZE[1]:g} m with a courtyard, "
                   f"Catmull-Clark cage of {grid[0]} x {grid[1]} cells ({len(faces)} quads), layout = the "
                   f"cage refined {level} times ({panels} panels)")
    answer = "generic freeform: no exact answer; the reference is the limit surface of the cage"
    design = {
        "description": f"{description}. {answer}.",
        "reference": {"cage": paths["cage"].name, "scheme": "catmull-clark",
                      "level": min(6, max(SUBD_ROOF_REFERENCE_LEVEL, level + 1))},
        "layout": {"subdivision_level": level},
        "units": "m",
        "thresholds": {"divergence_mm": 6, "kink_deg": 3},
        "costs": "glass",
    }
    header = [f"make_panel_design.py subd_roof: {description}", "Catmull-Clark control cage"]
    write_atomically(paths["cage"], obj_text(points, faces, header), force)
    write_atomically(paths["design"], json.dumps(design, indent=2) + "\n", force)
    lengths = edge_lengths(points, faces) / 2 ** level
    return {"case": "subd_roof", "paths": {k: str(p) for k, p in paths.items()}, "panels": panels,
            "cage_vertices": len(points), "cage_faces": len(faces), "grid": list(grid), "level": level,
            "edge_m": [float(lengths.min()), float(lengths.mean()), float(lengths.max())]}


def make_design(case, out, panel_size=2.0, perturb_amount=0.0, seed=1, refine_by=4, force=False):
    """Writes the design; returns a dict of what was written (paths, counts, sizes)."""
    if case not in CASES:
        raise ValueError(f"unknown case '{case}' (expected one of: {', '.join(CASES)})")
    if not panel_size > 0:
        raise ValueError(f"--panel-size must be > 0, got {panel_size}")
    if perturb_amount < 0:
        raise ValueError(f"--perturb must be >= 0, got {perturb_amount}")
    if refine_by < 1:
        raise ValueError(f"--refine must be >= 1, got {refine_by}")
    point, u, v, periodic, description, answer = build_case(case, panel_size)
    grid = parameter_grid(u, v, periodic)
    rng = np.random.default_rng(seed)
    grid = perturb(grid, point, u, v, periodic, perturb_amount, rng)
    nu, nv = grid.shape[:2]

    fine = refine(grid, u, periodic, refine_by)
    fu, fv = fine.shape[:2]
    reference_points = point(fine[..., 0], fine[..., 1]).reshape(-1, 3)
    triangles = []
    for a, b, c, d in quads(fu, fv, periodic):
        triangles += [(a, b, c), (a, c, d)]
    # Layout vertex (i, j) is fine vertex (k i, k j): copy, so the two files agree to the bit.
    layout_index = [(refine_by * i) * fv + refine_by * j for i in range(nu) for j in range(nv)]
    layout_points = reference_points[layout_index]
    layout_faces = quads(nu, nv, periodic)

    stem = case if perturb_amount == 0 else f"{case}_perturbed"
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = {"reference": out / f"{stem}_reference.obj", "layout": out / f"{stem}_layout.obj",
             "design": out / f"{stem}.json"}
    existing = [str(p) for p in paths.values() if p.exists()]
    if existing and not force:
        raise FileExistsError(f"refusing to overwrite {', '.join(existing)} (use --force)")

    variant = f", interior vertices jittered by up to {perturb_amount:g} m (seed {seed})" if perturb_amount else ""
    header = [f"make_panel_design.py {case}: {description}{variant}", f"known answer: {answer}"]
    design = {
        "description": f"{description}{variant}. Known answer: {answer}.",
        "reference": paths["reference"].name,
        "layout": paths["layout"].name,
        "units": "m",
        "thresholds": {"divergence_mm": 6, "kink_deg": 3},
        "costs": "glass",
    }
    design.update(CASE_DESIGN_KEYS.get(case, {}))
    if case == "crease":
        # The middle column of layout vertices (u = 0) is the crease; quads() numbers vertex
        # (i, j) as i nv + j.
        middle = (nu - 1) // 2
        design["creases"] = {"edges": [[middle * nv + j, middle * nv + j + 1] for j in range(nv - 1)]}
    lengths = edge_lengths(layout_points, layout_faces)
    areas = quad_areas(layout_points, layout_faces)
    write_atomically(paths["reference"], obj_text(reference_points, triangles, header + [
        f"reference: the layout grid refined {refine_by} x {refine_by}"]), force)
    write_atomically(paths["layout"], obj_text(layout_points, layout_faces, header), force)
    write_atomically(paths["design"], json.dumps(design, indent=2) + "\n", force)
    return {
        "case": case, "paths": {k: str(p) for k, p in paths.items()},
        "panels": len(layout_faces), "layout_vertices": len(layout_points),
        "reference_vertices": len(reference_points), "reference_triangles": len(triangles),
        "grid": [nu if periodic else nu - 1, nv - 1],
        "edge_m": [float(lengths.min()), float(lengths.mean()), float(lengths.max())],
        "panel_area_m2": [float(areas.min()), float(areas.mean()), float(areas.max())],
        "area_m2": float(areas.sum()),
    }


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("case", choices=CASES)
    parser.add_argument("--panel-size", type=float, default=2.0, help="target panel edge in metres (2)")
    parser.add_argument("--perturb", type=float, default=0.0,
                        help="tangential jitter of interior layout vertices, metres (0)")
    parser.add_argument("--seed", type=int, default=1, help="random seed of --perturb (1)")
    parser.add_argument("--refine", type=int, default=4, help="reference mesh = layout grid refined K x K (4)")
    parser.add_argument("--level", type=int, default=2,
                        help="subd_roof: refinement level of the cage that gives the layout (2)")
    parser.add_argument("--out", default=".", help="folder to write into (.)")
    parser.add_argument("--force", action="store_true", help="overwrite existing files")
    args = parser.parse_args(argv)
    if args.case == "subd_roof":
        try:
            info = make_subd_roof(args.out, args.panel_size, args.level, args.force)
        except (ValueError, FileExistsError) as error:
            print(f"make_panel_design.py: {error}", file=sys.stderr)
            return 1
        e = info["edge_m"]
        print(f"subd_roof: {info['panels']} panels (cage {info['grid'][0]} x {info['grid'][1]} cells, "
              f"{info['cage_faces']} quads, refined {info['level']} times); panel edges about "
              f"{e[0]:.3f} / {e[1]:.3f} / {e[2]:.3f} m (cage edges / 2^level, min / mean / max)")
        print(f"  wrote {info['paths']['design']}")
        print(f"  wrote {info['paths']['cage']} ({info['cage_vertices']} vertices, {info['cage_faces']} quads)")
        return 0
    try:
        info = make_design(args.case, args.out, args.panel_size, args.perturb, args.seed, args.refine, args.force)
    except (ValueError, FileExistsError) as error:
        print(f"make_panel_design.py: {error}", file=sys.stderr)
        return 1
    e, a = info["edge_m"], info["panel_area_m2"]
    print(f"{info['case']}: {info['panels']} panels ({info['grid'][0]} x {info['grid'][1]}), "
          f"{info['layout_vertices']} layout vertices; panel edges {e[0]:.3f} / {e[1]:.3f} / {e[2]:.3f} m "
          f"(min / mean / max), panel areas {a[0]:.3f} / {a[1]:.3f} / {a[2]:.3f} m2, "
          f"total {info['area_m2']:.1f} m2")
    print(f"  wrote {info['paths']['design']}")
    print(f"  wrote {info['paths']['layout']} ({info['panels']} quads)")
    print(f"  wrote {info['paths']['reference']} ({info['reference_vertices']} vertices, "
          f"{info['reference_triangles']} triangles)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
