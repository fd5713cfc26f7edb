# SPDX-License-Identifier: MIT
"""Image deformation (thesis 3.5): fisheye correction against a known lens, area and length
factors, salience weights, per-triangle angle targets (Fig. 3.18) and bad input.

Every test prints the numbers it asserts (run pytest with -s to see them)."""
import json
import math
import os
import pathlib
import subprocess

import numpy as np
import pytest

import formwork
from formwork import lens as lenses

BUILDING = pathlib.Path("/usr/share/doc/opencv-doc/examples/data/building.jpg")


def chessboard(width, height, square, supersampling=4):
    """An anti-aliased black-and-white chessboard (H, W, 3) uint8, squares aligned to the centre."""
    s = supersampling
    ys, xs = np.mgrid[0:height * s, 0:width * s]
    x = (xs + 0.5) / s - width / 2
    y = (ys + 0.5) / s - height / 2
    board = ((np.floor(x / square) + np.floor(y / square)) % 2).astype(float)
    board = board.reshape(height, s, width, s).mean(axis=(1, 3))
    gray = (30 + 200 * board).round().astype(np.uint8)
    return np.repeat(gray[:, :, None], 3, axis=2)


def resized(image, width):
    """Bilinear downscale of an image to `width` (aspect kept), with a box prefilter."""
    h, w = image.shape[:2]
    height = int(round(h * width / w))
    factor = w / width
    ys, xs = np.mgrid[0:height, 0:width]
    acc = np.zeros((height, width, image.shape[2]))
    taps = 3
    for i in range(taps):
        for j in range(taps):
            sx = (xs + (i + 0.5) / taps) * factor
            sy = (ys + (j + 0.5) / taps) * factor
            values, _ = lenses.sample_bilinear(image, sx.ravel(), sy.ravel())
            acc += values.reshape(height, width, -1)
    return (acc / taps**2).round().clip(0, 255).astype(np.uint8)


def similarity_fit(source, target):
    """Least-squares similarity (scale, rotation, translation) taking source (N, 2) to target."""
    ms, mt = source.mean(axis=0), target.mean(axis=0)
    a, b = source - ms, target - mt
    u, sigma, vt = np.linalg.svd(a.T @ b)
    rotation = (u @ vt).T
    if np.linalg.det(rotation) < 0:
        vt[-1] *= -1
        rotation = (u @ vt).T
    scale = sigma.sum() / (a**2).sum()
    return lambda p: (scale * (rotation @ (p - ms).T)).T + mt


def correct_fisheye(photo, tmp_path, name):
    """Distorts `photo` with the equidistant lens of DATA.md, straightens the images of a grid of
    20 straight lines, and compares the result with the exact undistorted photo. Returns the
    numbers."""
    h, w = photo.shape[:2]
    lens = lenses.EquidistantFisheye(w, h, hfov_deg=60.0, ratio=0.9)
    fisheye, fisheye_valid = lens.distort_image(photo)
    curves = lenses.line_grid_curves(lens, rows=10, columns=10, samples=16)
    assert len(curves) == 20
    constraints = {
        "mesh": {"max_edge_px": 12},
        "constraints": [{"type": "straight", "polyline": c.tolist()} for c in curves],
        "output": {"framing": "keep_size"},
    }
    result = formwork.deform_image(fisheye, constraints)
    report = result.report
    straight = [c for c in report["constraints"] if c["type"] == "straight"]
    rms = max(c["rms_deviation_px"] for c in straight)
    worst = max(c["max_deviation_px"] for c in straight)
    initial_rms = max(c["initial_rms_deviation_px"] for c in straight)

    # The truth: every rest vertex (a fisheye pixel position) has an exact undistorted position.
    # The energies fix the result only up to a similarity (nothing is pinned), so compare after
    # the best similarity, and against the uncorrected fisheye aligned the same way.
    rest = result.rest_mesh.vertices[:, :2]
    deformed = result.deformed_mesh.vertices[:, :2]
    truth = lens.undistort(rest)
    # Compare where the fisheye shows the photo (its black margins carry no content and no curves).
    inside = np.all(np.isfinite(truth), axis=1)
    inside[inside] = lenses.sample_bilinear(fisheye_valid.astype(float), rest[inside, 0], rest[inside, 1])[0] > 0.999
    align = similarity_fit(deformed[inside], truth[inside])
    align_identity = similarity_fit(rest[inside], truth[inside])
    vertex_error = np.linalg.norm(align(deformed[inside]) - truth[inside], axis=1)
    identity_error = np.linalg.norm(align_identity(rest[inside]) - truth[inside], axis=1)

    def render(positions):
        aligned = np.zeros((len(positions), 3))
        aligned[:, :2] = positions
        image, sx, sy = formwork.warp_image(fisheye, result.rest_mesh.vertices, aligned,
                                            result.rest_mesh.faces, "keep_size", w, h, 3)
        covered = np.isfinite(sx)
        # Only output pixels that show real photo content of the fisheye (not its black corners).
        values, _ = lenses.sample_bilinear(fisheye_valid.astype(float), np.where(covered, sx, -1).ravel(),
                                           np.where(covered, sy, -1).ravel())
        mask = covered & (values.reshape(h, w) > 0.999)
        return image[:, :, :3], mask

    corrected, mask = render(align(deformed))
    uncorrected, mask_identity = render(align_identity(rest))
    both = mask & mask_identity
    numbers = {
        "name": name,
        "vertices": report["mesh"]["vertices"],
        "iterations": report["iterations"],
        "termination": report["termination"],
        "max_rms_deviation_px": rms,
        "max_deviation_px": worst,
        "initial_max_rms_deviation_px": initial_rms,
        "vertex_error_median_px": float(np.median(vertex_error)),
        "vertex_error_p95_px": float(np.percentile(vertex_error, 95)),
        "identity_vertex_error_median_px": float(np.median(identity_error)),
        "psnr_corrected_db": lenses.psnr(corrected, photo, both),
        "psnr_uncorrected_db": lenses.psnr(uncorrected, photo, both),
        "compared_fraction": float(both.mean()),
        "seconds": report["timings"],
    }
    print(json.dumps(numbers, indent=1))
    formwork.write_image(str(tmp_path / f"{name}_fisheye.png"), fisheye)
    formwork.write_image(str(tmp_path / f"{name}_corrected.png"), corrected)
    return numbers


@pytest.mark.parametrize("source", ["chessboard", "building"])
def test_fisheye_correction_straightens_lines_and_matches_the_undistorted_photo(source, tmp_path):
    if source == "chessboard":
        photo = chessboard(600, 450, 40)
    else:
        if not BUILDING.exists():
            pytest.skip("opencv-doc's building.jpg is not installed")
        photo = resized(formwork.read_image(str(BUILDING)), 600)
    n = correct_fisheye(photo, tmp_path, source)
    # The issue's bar: at 600 px width, RMS <= 0.3 px and max <= 1 px from straight lines.
    assert n["initial_max_rms_deviation_px"] > 3.0  # the distortion was real
    assert n["max_rms_deviation_px"] <= 0.3
    assert n["max_deviation_px"] <= 1.0
    # Closer to the truth than the uncorrected fisheye, in geometry and in pixels. Straight lines
    # fix the map only up to the spacing along them, which the conformal energy chooses, so the
    # result is not the exact inverse lens: a few pixels remain (printed above).
    assert n["vertex_error_median_px"] < 0.7 * n["identity_vertex_error_median_px"]
    assert n["psnr_corrected_db"] > n["psnr_uncorrected_db"] + 1.0
    assert n["compared_fraction"] > 0.5


def photo_gradient(width=400, height=300):
    ys, xs = np.mgrid[0:height, 0:width]
    return np.stack([xs * 255 // width, ys * 255 // height, (xs + ys) * 255 // (width + height)], axis=2).astype(np.uint8)


def test_area_and_length_factors_are_met_within_one_percent():
    photo = photo_gradient()
    constraints = {
        "mesh": {"max_edge_px": 10},
        "constraints": [
            {"type": "area", "polygon": [[60, 60], [160, 60], [160, 160], [60, 160]], "factor": 2.0},
            {"type": "length", "polyline": [[230, 200], [300, 210], [360, 190]], "factor": 1.5},
            {"type": "pin", "points": [[5, 5], [395, 295]]},
        ],
    }
    report = formwork.deform_image(photo, constraints).report
    area, length, pin = report["constraints"]
    print(json.dumps([area, length, pin], indent=1))
    assert area["target"] == pytest.approx(2.0 * area["initial"])
    assert area["initial"] == pytest.approx(100 * 100, rel=1e-9)
    assert area["relative_error"] < 0.01
    assert length["target"] == pytest.approx(1.5 * length["initial"])
    assert length["relative_error"] < 0.01
    assert pin["achieved"] == 0.0  # hard pins do not move


def conformal_distortion(rest, deformed, faces):
    """Per face sigma_max / sigma_min - 1 of the affine map rest -> deformed (0 = similarity)."""
    def edges(p):
        return np.stack([p[faces[:, 1]] - p[faces[:, 0]], p[faces[:, 2]] - p[faces[:, 0]]], axis=2)[:, :2, :]
    jac = edges(deformed) @ np.linalg.inv(edges(rest))
    s = np.linalg.svd(jac, compute_uv=False)
    return s[:, 0] / s[:, 1] - 1.0


def test_salience_weights_keep_the_bright_region_less_distorted(tmp_path):
    photo = photo_gradient(400, 300)
    salience = np.zeros((300, 400), dtype=np.uint8)
    salience[:, :200] = 255  # the left half is salient
    formwork.write_image(str(tmp_path / "salience.png"), salience)
    base = {
        "mesh": {"max_edge_px": 12},
        "constraints": [{"type": "length", "polyline": [[40, 150], [360, 150]], "factor": 1.3, "weight": 10}],
    }
    results = {}
    for name, extra in [("uniform", {}), ("salient", {"salience": {"image": str(tmp_path / "salience.png"),
                                                                  "min": 1, "max": 20}})]:
        result = formwork.deform_image(photo, {**base, **extra})
        rest = result.rest_mesh.vertices[:, :2]
        faces = result.rest_mesh.faces
        distortion = conformal_distortion(rest, result.deformed_mesh.vertices[:, :2], faces)
        centroid_x = rest[faces].mean(axis=1)[:, 0]
        left = distortion[centroid_x < 180].mean()
        right = distortion[centroid_x > 220].mean()
        results[name] = (left, right)
        assert result.report["constraints"][0]["relative_error"] < 0.01
    print("mean conformal distortion (left, right):", results)
    left, right = results["salient"]
    assert left < 0.5 * right
    # Without salience the two halves are distorted alike (the setup is symmetric up to the
    # triangulation): the salient half's share of the distortion drops by a large factor.
    u_left, u_right = results["uniform"]
    assert 0.5 < u_left / u_right < 2.0
    assert left / right < 0.2 * (u_left / u_right)


def test_equilateral_targets_make_the_mesh_more_uniform():
    """Fig. 3.18: every angle 60 degrees with areas kept."""
    photo = photo_gradient(300, 200)
    constraints = {
        "mesh": {"max_edge_px": 20, "min_angle_deg": 15},
        "weights": {"conformal": 0.01, "areal": 0.01},
        "constraints": [{"type": "triangles", "angle_deg": 60, "keep_area": True, "weight": 10}],
    }
    result = formwork.deform_image(photo, constraints)
    entry = result.report["constraints"][0]
    faces = result.rest_mesh.faces

    def angles(p):
        a, b, c = p[faces[:, 0]], p[faces[:, 1]], p[faces[:, 2]]
        def angle(u, v):
            return np.degrees(np.arctan2(np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]), (u * v).sum(axis=1)))
        return np.concatenate([angle(b - a, c - a), angle(c - b, a - b), angle(a - c, b - c)])

    before, after = angles(result.rest_mesh.vertices[:, :2]), angles(result.deformed_mesh.vertices[:, :2])
    print(f"angle spread (std, deg): before {before.std():.2f}, after {after.std():.2f}; "
          f"RMS deviation from 60: before {entry['initial']:.2f}, after {entry['achieved']:.2f}")
    def areas(p):
        a, b, c = p[faces[:, 0]], p[faces[:, 1]], p[faces[:, 2]]
        return 0.5 * np.abs((b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0])

    area_change = np.abs(areas(result.deformed_mesh.vertices[:, :2]) / areas(result.rest_mesh.vertices[:, :2]) - 1)
    print(f"relative area change: median {np.median(area_change):.4f}, max {area_change.max():.4f}")
    assert entry["initial"] == pytest.approx(np.sqrt(((before - 60) ** 2).mean()), rel=1e-6)
    # Vertices of valence other than 6 cannot have all angles at 60 degrees, so the spread cannot
    # vanish; the solve removes about a third of it (16.1 -> 10.5 degrees here).
    assert after.std() < 0.75 * before.std()
    assert entry["achieved"] < 0.75 * entry["initial"]
    assert np.median(area_change) < 0.1


@pytest.mark.parametrize("constraint, message", [
    ({"type": "straight", "polyline": [[10, 10], [500, 20]]}, "constraints[0].polyline[1]: (500, 20) is outside the 400x300 image"),
    ({"type": "straight", "polyline": [[10, 10], [10, 10]]}, "constraints[0].polyline: points 0 and 1 coincide"),
    ({"type": "straight", "polyline": [[10, 10]]}, "constraints[0].polyline: a polyline needs at least 2 points, got 1"),
    ({"type": "area", "polygon": [[10, 10], [100, 100], [100, 10], [20, 120]], "factor": 2},
     "constraints[0].polygon: the polygon intersects itself"),
    ({"type": "area", "polygon": [[10, 10], [100, 10], [100, 100]]}, "constraints[0]: give exactly one of 'target' and 'factor'"),
    ({"type": "length", "polyline": [[10, 10], [50, 10]], "factor": -1}, "constraints[0].factor: must be positive"),
    ({"type": "bend", "polyline": [[10, 10], [50, 10]]}, "constraints[0].type: unknown constraint type 'bend'"),
    ({"type": "pin", "points": [[float("nan"), 3]]}, 'constraints[0].points[0][0]: expected a number, got "nan"'),
    ({"type": "path_curvature", "polyline": [[10, 10], [14, 10]], "target": 0.1},
     "constraints[0] (path_curvature): the polyline is a single mesh edge"),
    ({"type": "pin", "points": [[200, 150]], "to": [[380, 150]]}, "constraints[0] (pin): moving the pinned point there folds"),
])
def test_bad_constraints_give_one_line_errors(constraint, message):
    with pytest.raises(formwork.Error) as error:
        formwork.deform_image(photo_gradient(), {"constraints": [constraint]})
    text = str(error.value)
    print(text)
    assert message in text
    assert "\n" not in text


def test_cli_runs_the_issue_example_and_refuses_bad_files(tmp_path):
    cli = os.environ.get("FORMWORK_CLI")
    if not cli:
        pytest.skip("FORMWORK_CLI is not set")
    photo = tmp_path / "photo.png"
    formwork.write_image(str(photo), photo_gradient(400, 350))
    example = pathlib.Path(__file__).resolve().parents[2] / "resources" / "image_constraints" / "issue_example.json"
    out, report = tmp_path / "out.png", tmp_path / "report.json"
    run = subprocess.run([cli, "image", str(photo), "-c", str(example), "-o", str(out), "--report", str(report),
                          "--mesh", str(tmp_path / "deformed.obj"), "--displacement", str(tmp_path / "d.pfm"), "-q"],
                         capture_output=True, text=True)
    print(run.stdout, run.stderr)
    assert run.returncode == 0, run.stderr
    data = json.loads(report.read_text())
    assert [c["type"] for c in data["constraints"]] == ["straight", "pin", "area", "length"]
    assert data["constraints"][0]["rms_deviation_px"] <= 0.3
    assert data["constraints"][2]["relative_error"] < 0.01
    assert data["constraints"][3]["relative_error"] < 0.01
    assert formwork.read_image(str(out)).shape[:2] == (350, 400)
    assert (tmp_path / "deformed.obj").exists() and (tmp_path / "d.pfm").exists()
    # Refusals: an unreadable photo, an existing output without --overwrite.
    bad = tmp_path / "bad.png"
    bad.write_text("not an image")
    run = subprocess.run([cli, "image", str(bad), "-c", str(example), "-o", str(tmp_path / "x.png")],
                         capture_output=True, text=True)
    assert run.returncode == 1 and str(bad) in run.stderr and run.stderr.count("\n") == 1, run.stderr
    before = out.read_bytes()
    run = subprocess.run([cli, "image", str(photo), "-c", str(example), "-o", str(out)], capture_output=True, text=True)
    assert run.returncode == 1 and "refusing to overwrite" in run.stderr
    assert out.read_bytes() == before


@pytest.mark.parametrize("framing", ["keep_size", "fit_all", "crop"])
def test_output_framing(framing):
    photo = photo_gradient(300, 200)
    constraints = {
        "mesh": {"max_edge_px": 15},
        "constraints": [{"type": "area", "polygon": [[100, 50], [200, 50], [200, 150], [100, 150]], "factor": 2.0}],
        "output": {"framing": framing},
    }
    result = formwork.deform_image(photo, constraints)
    out = result.report["output"]
    deformed = result.deformed_mesh.vertices[:, :2]
    placed = out["scale"] * deformed + np.array(out["offset"])
    print(framing, out, "deformed extent", deformed.min(axis=0), deformed.max(axis=0))
    assert result.image.shape[:2] == (out["height"], out["width"])
    if framing == "keep_size":
        assert (out["width"], out["height"]) == (300, 200)
        assert out["scale"] == 1.0 and out["offset"] == [0.0, 0.0]
    if framing == "fit_all":
        # The whole deformed photo is inside the frame (to a pixel) and touches two sides.
        assert placed.min() >= -1e-6 and placed[:, 0].max() <= out["width"] + 1e-6
        assert placed[:, 1].max() <= out["height"] + 1e-6
    if framing == "crop":
        # No gaps: every output pixel shows the photo, so there is no alpha channel.
        assert out["coverage"] == 1.0
        assert result.image.shape[2] == 3
        assert np.all(np.isfinite(result.source_x))


def test_a_straight_line_on_a_single_mesh_edge_is_already_straight():
    result = formwork.deform_image(photo_gradient(), {"constraints": [{"type": "straight", "polyline": [[10, 10], [14, 10]]}]})
    entry = result.report["constraints"][0]
    assert entry["rms_deviation_px"] == 0.0 and entry["max_deviation_px"] == 0.0
