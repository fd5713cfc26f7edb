# SPDX-License-Identifier: MIT
"""scripts/make_panel_design.py: for every case, at small sizes, the panel counts, the layout
vertices on the analytic surface, the reference mesh containing them exactly, the design file,
the perturbed variant, and the refusal to overwrite. Needs only numpy (not the formwork module)."""
import importlib.util
import json
import math
import pathlib
import subprocess
import sys

import numpy as np
import pytest

SCRIPT = pathlib.Path(__file__).resolve().parents[2] / "scripts" / "make_panel_design.py"


def load_script():
    spec = importlib.util.spec_from_file_location("make_panel_design", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def run(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True,
                          text=True, check=False, timeout=120)


def read_obj(path):
    points, faces = [], []
    for line in pathlib.Path(path).read_text().splitlines():
        tokens = line.split()
        if not tokens or tokens[0].startswith("#"):
            continue
        if tokens[0] == "v":
            points.append([float(t) for t in tokens[1:4]])
        elif tokens[0] == "f":
            faces.append([int(t) - 1 for t in tokens[1:]])
    return np.array(points), faces


def generate(tmp_path, case, *options):
    result = run(case, "--out", tmp_path, *options)
    assert result.returncode == 0, result.stderr
    stem = case + ("_perturbed" if "--perturb" in options else "")
    design = json.loads((tmp_path / f"{stem}.json").read_text())
    layout = read_obj(tmp_path / design["layout"])
    reference = read_obj(tmp_path / design["reference"])
    return result.stdout, design, layout, reference


def on_hypar(p):
    return np.abs(p[:, 2] - 6.0 * ((p[:, 0] / 30.0) ** 2 - (p[:, 1] / 20.0) ** 2))


def on_cylinder(p):
    return np.abs(np.hypot(p[:, 0], p[:, 1]) - 20.0)


def on_plane(p):
    return np.abs(p[:, 2])


def on_torus(p):
    return np.abs(np.hypot(np.hypot(p[:, 0], p[:, 1]) - 30.0, p[:, 2]) - 12.0)


# case, options, panels, distance to the analytic surface (None: checked separately)
CASES = [
    ("hypar", ["--panel-size", "6"], 70, on_hypar),
    ("cylinder", ["--panel-size", "4"], 24, on_cylinder),
    ("plane", ["--panel-size", "2.5"], 32, on_plane),
    ("torus", ["--panel-size", "6"], 31 * 6, on_torus),
    ("canopy", ["--panel-size", "10"], None, None),
    ("arcs", ["--panel-size", "5"], 8, None),
]


@pytest.mark.parametrize("case,options,panels,distance", CASES, ids=[c[0] for c in CASES])
def test_case_counts_and_vertices_on_the_surface(tmp_path, case, options, panels, distance):
    stdout, design, (layout_points, layout_faces), (reference_points, triangles) = generate(
        tmp_path, case, *options)
    if panels is not None:
        assert len(layout_faces) == panels
    assert f"{len(layout_faces)} panels" in stdout and "wrote" in stdout
    assert all(len(face) == 4 for face in layout_faces)
    # The reference is the layout grid refined 4 x 4, split into triangles.
    assert len(triangles) == 2 * 16 * len(layout_faces)
    assert all(len(face) == 3 for face in triangles)
    # Every layout vertex is a reference vertex, to the last bit of the printed digits.
    reference_set = {tuple(p) for p in reference_points}
    assert all(tuple(p) in reference_set for p in layout_points)
    # Every vertex is used, by the layout and the reference.
    assert {i for face in layout_faces for i in face} == set(range(len(layout_points)))
    assert {i for face in triangles for i in face} == set(range(len(reference_points)))
    if distance is not None:
        assert distance(layout_points).max() < 1e-9
        assert distance(reference_points).max() < 1e-9
    assert design["reference"] == f"{case}_reference.obj"
    assert design["layout"] == f"{case}_layout.obj"
    assert design["units"] == "m" and design["costs"] == "glass"
    assert design["thresholds"] == {"divergence_mm": 6, "kink_deg": 3}
    assert "Known answer" in design["description"]


def test_hypar_panel_sizes_scale_the_count(tmp_path):
    _, _, (points, faces), _ = generate(tmp_path, "hypar")
    assert 600 <= len(faces) <= 700  # ~650 panels of ~2 m
    edges = [np.linalg.norm(points[f[k]] - points[f[(k + 1) % 4]]) for f in faces for k in range(4)]
    assert 1.9 < min(edges) and max(edges) < 2.1
    assert np.abs(points[:, 0]).max() == 30.0 and np.abs(points[:, 1]).max() == 20.0


def test_canopy_is_the_four_bump_height_field(tmp_path):
    module = load_script()
    _, _, (points, faces), (reference, _) = generate(tmp_path, "canopy", "--panel-size", "10")
    assert len(faces) == 11 * 6  # 100 x 60 m plus the bumps' slopes, at 10 m
    for p in (points, reference):
        assert np.abs(p[:, 2] - module.canopy_height(p[:, 0], p[:, 1])).max() < 1e-9
    assert np.abs(points[:, 0]).max() == 50.0 and np.abs(points[:, 1]).max() == 30.0
    assert points[:, 2].max() > 8.0  # the bumps are there


def circle_through(a, b, c):
    """Centre and radius of the circle through three points of the plane."""
    d = 2 * (a[0] * (b[1] - c[1]) + b[0] * (c[1] - a[1]) + c[0] * (a[1] - b[1]))
    ux = ((a @ a) * (b[1] - c[1]) + (b @ b) * (c[1] - a[1]) + (c @ c) * (a[1] - b[1])) / d
    uy = ((a @ a) * (c[0] - b[0]) + (b @ b) * (a[0] - c[0]) + (c @ c) * (b[0] - a[0])) / d
    centre = np.array([ux, uy])
    return centre, np.linalg.norm(a - centre)


def test_arcs_segments_are_tangent_continuous_circle_arcs(tmp_path):
    _, _, (points, faces), (reference, _) = generate(tmp_path, "arcs", "--panel-size", "5")
    count = len(faces)
    radii = np.linspace(25.0, 5.0, count)
    height = 40.0 / count
    assert sorted(set(np.round(points[:, 2], 12))) == [0.0, height]
    bottom = reference[np.abs(reference[:, 2]) < 1e-12][:, :2]
    # The reference rows run along the curve: 4 fine points per segment and the end.
    assert len(bottom) == 4 * count + 1
    centres = []
    for i in range(count):
        arc = bottom[4 * i: 4 * i + 5]
        centre, radius = circle_through(arc[0], arc[2], arc[4])
        assert radius == pytest.approx(radii[i], rel=1e-9)
        assert np.abs(np.linalg.norm(arc - centre, axis=1) - radius).max() < 1e-9
        centres.append(centre)
    for i in range(1, count):
        # Tangent continuity at a join: the join lies on the line through both centres.
        join = bottom[4 * i]
        u, w = centres[i - 1] - join, centres[i] - join
        assert abs(u[0] * w[1] - u[1] * w[0]) < 1e-9 * np.linalg.norm(u) * np.linalg.norm(w)
        assert u @ w > 0  # same side: the curve keeps turning the same way


def test_perturbed_variant_moves_interior_vertices_along_the_surface(tmp_path):
    _, _, (plain, faces), _ = generate(tmp_path, "hypar", "--panel-size", "6")
    _, design, (moved, moved_faces), (reference, _) = generate(
        tmp_path, "hypar", "--panel-size", "6", "--perturb", "1.0", "--seed", "7")
    assert design["layout"] == "hypar_perturbed_layout.obj"
    assert moved_faces == faces
    assert on_hypar(moved).max() < 1e-9 and on_hypar(reference).max() < 1e-9
    reference_set = {tuple(p) for p in reference}
    assert all(tuple(p) in reference_set for p in moved)
    boundary = (np.abs(np.abs(plain[:, 0]) - 30) < 1e-12) | (np.abs(np.abs(plain[:, 1]) - 20) < 1e-12)
    shift = np.linalg.norm(moved - plain, axis=1)
    assert shift[boundary].max() == 0.0
    assert (shift[~boundary] > 1e-3).all() and shift[~boundary].max() < 1.6
    # The same seed gives the same layout.
    again = tmp_path / "again"
    _, _, (repeat, _), _ = generate(again, "hypar", "--panel-size", "6", "--perturb", "1.0", "--seed", "7")
    assert np.array_equal(repeat, moved)


def test_torus_perturbation_keeps_the_rings_boundary_and_surface(tmp_path):
    _, _, (points, faces), (reference, _) = generate(tmp_path, "torus", "--panel-size", "8", "--perturb", "1")
    assert on_torus(points).max() < 1e-9 and on_torus(reference).max() < 1e-9
    assert points[:, 2].min() == pytest.approx(0.0, abs=1e-9)
    # The two boundary circles (z = 0, outer and inner equator) stay in place.
    rim = np.abs(points[:, 2]) < 1e-9
    assert set(np.round(np.hypot(points[rim, 0], points[rim, 1]), 9)) == {18.0, 42.0}


def test_refuses_to_overwrite_unless_forced(tmp_path):
    assert run("plane", "--out", tmp_path).returncode == 0
    layout = tmp_path / "plane_layout.obj"
    layout.write_text("keep me\n")
    result = run("plane", "--out", tmp_path, "--panel-size", "5")
    assert result.returncode == 1
    assert "refusing to overwrite" in result.stderr
    assert layout.read_text() == "keep me\n"
    result = run("plane", "--out", tmp_path, "--panel-size", "5", "--force")
    assert result.returncode == 0, result.stderr
    _, faces = read_obj(layout)
    assert len(faces) == 4 * 2
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]


def test_rejects_bad_options(tmp_path):
    assert run("sphere", "--out", tmp_path).returncode != 0
    result = run("plane", "--out", tmp_path, "--panel-size", "0")
    assert result.returncode == 1 and "--panel-size must be > 0" in result.stderr


def test_crease_case_is_two_cylinders_meeting_at_the_listed_edges(tmp_path):
    _, design, (layout_points, layout_faces), (reference_points, _) = generate(tmp_path, "crease")
    assert len(layout_faces) == 60  # 2 wings x 5 columns x 6 rows at 2 m
    # Each wing lies on a cylinder of radius 20 m about a vertical axis; the two axes are mirror
    # images, placed so the wings' tangents at x = 0 differ by 30 degrees.
    h0 = -math.radians(15)
    for points in (layout_points, reference_points):
        centre = np.where(points[:, :1] >= 0, [[20 * math.sin(h0), -20 * math.cos(h0)]],
                          [[-20 * math.sin(h0), -20 * math.cos(h0)]])
        assert np.abs(np.hypot(*(points[:, :2] - centre).T) - 20).max() < 1e-9
    # The listed creases are the vertical line x = 0, bottom to top, every one a layout edge.
    edges = design["creases"]["edges"]
    assert len(edges) == 6
    layout_edges = {tuple(sorted((f[k], f[(k + 1) % 4]))) for f in layout_faces for k in range(4)}
    for a, b in edges:
        assert tuple(sorted((a, b))) in layout_edges
        assert abs(layout_points[a, 0]) < 1e-12 and abs(layout_points[b, 0]) < 1e-12
    assert sorted(layout_points[[e[0] for e in edges] + [edges[-1][1]], 2]) == pytest.approx([0, 2, 4, 6, 8, 10, 12])


def test_subd_roof_writes_a_catmull_clark_cage_and_a_refined_layout(tmp_path):
    result = run("subd_roof", "--out", tmp_path)
    assert result.returncode == 0, result.stderr
    assert "subd_roof: 608 panels" in result.stdout
    design = json.loads((tmp_path / "subd_roof.json").read_text())
    assert design["reference"]["scheme"] == "catmull-clark"
    assert design["layout"] == {"subdivision_level": 2}
    points, faces = read_obj(tmp_path / design["reference"]["cage"])
    # An 8 x 5 grid of 7.5 x 8 m cells (2 m panels x 2^2) less the two courtyard cells; every
    # vertex used, all quads, each refined into 16 panels.
    assert len(faces) == 38 and all(len(f) == 4 for f in faces)
    assert len(faces) * 4 ** 2 == 608
    assert sorted({i for f in faces for i in f}) == list(range(len(points)))
    assert points[:, 0].min() == -30 and points[:, 0].max() == 30
    assert points[:, 1].min() == -20 and points[:, 1].max() == 20
    # Consistently oriented (counter-clockwise from above) and manifold: every directed edge
    # once, every undirected edge on one or two faces.
    directed = [(f[k], f[(k + 1) % 4]) for f in faces for k in range(4)]
    assert len(set(directed)) == len(directed)
    for f in faces:
        p = points[f]
        assert np.cross(p[1] - p[0], p[2] - p[0])[2] > 0
    # The courtyard: an inner boundary, so more boundary edges than the outer 2 (8 + 5).
    undirected = {}
    for a, b in directed:
        undirected.setdefault(tuple(sorted((a, b))), []).append((a, b))
    boundary = [e for e, uses in undirected.items() if len(uses) == 1]
    assert len(boundary) == 2 * (8 + 5) + 2 * (2 + 1)
    # The larger case: about 8,000 panels at 0.54 m; another level refines a coarser cage.
    big = run("subd_roof", "--out", tmp_path / "big", "--panel-size", "0.54")
    assert big.returncode == 0 and "subd_roof: 8192 panels" in big.stdout
    assert run("subd_roof", "--out", tmp_path).returncode == 1  # refuses to overwrite
    assert run("subd_roof", "--out", tmp_path / "bad", "--level", "9").returncode == 1
