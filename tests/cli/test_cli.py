# SPDX-License-Identifier: MIT
"""End-to-end tests of the `formwork` command line: reports, JSON output, help, and a clean
one-line failure with a non-zero exit for every kind of bad input."""
import json
import math
import os
import subprocess
from pathlib import Path

import pytest

CLI = os.environ.get("FORMWORK_CLI", "formwork")
MESHES = Path(os.environ.get("FORMWORK_TEST_MESH_DIR", "build/data/meshes"))


def run(*args, check_crash=True):
    result = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, timeout=120)
    if check_crash:
        # A negative return code means a signal (a crash): never acceptable.
        assert result.returncode >= 0, f"crashed with signal {-result.returncode}: {result.stderr}"
    return result


def test_info_json_on_fandisk():
    result = run("info", "--json", MESHES / "fandisk.off")
    assert result.returncode == 0, result.stderr
    info = json.loads(result.stdout)
    assert info["vertices"] == 6475
    assert info["genus"] == 0
    assert info["boundary_loops"] == 0
    assert info["faces"] == 12946
    assert info["edges"] == 19419
    for key in ("zero_area_faces", "duplicate_faces", "non_manifold_edges", "isolated_vertices"):
        assert info[key] == 0
    assert len(info["bounding_box"]["min"]) == 3


def test_info_text_on_bunny():
    result = run("info", MESHES / "bunny00.off")
    assert result.returncode == 0, result.stderr
    assert "vertices              37706" in result.stdout
    assert "genus                 0" in result.stdout


def test_info_reports_boundary_loops_of_open_mesh():
    info = json.loads(run("info", "--json", MESHES / "mesh_with_border.off").stdout)
    assert info["boundary_loops"] >= 1


def test_plugins_lists_build_tree_modules():
    result = run("plugins", "--json")
    assert result.returncode == 0, result.stderr
    listing = json.loads(result.stdout)
    names = {m["name"] for m in listing["modules"]}
    assert {"energy_position", "panel_plane"} <= names
    ids = {b["id"] for b in listing["energy_blocks"]}
    assert "energy.position" in ids
    assert "panel.plane" in {p["id"] for p in listing["panel_types"]}
    position = next(b for b in listing["energy_blocks"] if b["id"] == "energy.position")
    weight = next(p for p in position["parameters"] if p["name"] == "weight")
    assert weight["type"] == "double" and weight["default"] == pytest.approx(0.001)
    text = run("plugins").stdout
    assert "energy.position" in text and "panel.plane" in text


@pytest.mark.parametrize("args", [["--help"], ["info", "--help"], ["plugins", "--help"]])
def test_help_everywhere(args):
    result = run(*args)
    assert result.returncode == 0
    assert "Usage" in result.stdout or "usage" in result.stdout.lower()


def test_usage_errors_are_one_line_and_exit_2():
    for args in ([], ["info"], ["frobnicate"], ["info", "--bogus", "x.off"]):
        result = run(*args)
        assert result.returncode == 2, (args, result.stdout, result.stderr)
        assert len(result.stderr.strip().splitlines()) == 1, result.stderr


TRIANGLE = "0 0 0\n1 0 0\n0 1 0\n"
BAD_INPUTS = {
    "empty.off": ("", 1, "the file is empty"),
    "truncated.off": ("OFF\n4 2 0\n0 0 0\n1 0 0\n", 1, "truncated.off:4: truncated"),
    "garbage.off": (bytes(range(256)) * 8, 1, "garbage.off:1: not an OFF file"),
    "garbage.stl": (bytes(range(256)) * 8, 1, "not an STL file"),
    "mesh.txt": ("OFF\n3 1 0\n" + TRIANGLE + "3 0 1 2\n", 1, "unsupported file extension '.txt'"),
    "nan.off": ("OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n", 1, "nan.off:4: vertex 1 x coordinate is not finite"),
    "inf.obj": ("v 0 0 0\nv 1 0 0\nv 0 inf 0\nf 1 2 3\n", 1, "inf.obj:3: vertex 2 y coordinate is not finite"),
    "range.off": ("OFF\n3 1 0\n" + TRIANGLE + "3 0 1 9\n", 1, "range.off:6: face 0 references vertex 9"),
    "zero_area.off": ("OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n2 0 0\n3 0 1 2\n3 0 3 1\n", 3,
                      "zero_area.off:8: face 1 has zero area"),
    "non_manifold.off": ("OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 4 1\n", 3,
                         "non_manifold.off:10: face 2 makes an edge non-manifold"),
    "isolated.off": ("OFF\n4 1 0\n" + TRIANGLE + "5 5 5\n3 0 1 2\n", 3, "isolated.off:6: vertex 3 is isolated"),
}


@pytest.mark.parametrize("name", sorted(BAD_INPUTS))
def test_bad_input_fails_cleanly(tmp_path, name):
    contents, code, message = BAD_INPUTS[name]
    path = tmp_path / name
    if isinstance(contents, bytes):
        path.write_bytes(contents)
    else:
        path.write_text(contents)
    before = path.read_bytes()
    for extra in ([], ["--json"]):
        result = run("info", *extra, path)
        assert result.returncode == code, result.stderr
        assert message in result.stderr, result.stderr
        if code == 1:
            # A file that cannot be read gives exactly one line and nothing on stdout.
            assert len(result.stderr.strip().splitlines()) == 1, result.stderr
            assert result.stdout == ""
        elif extra:
            # A readable mesh with defects still gets its full report, with the counts.
            report = json.loads(result.stdout)
            assert report["defects"], report
    assert path.read_bytes() == before  # inputs are never modified


def test_missing_file():
    result = run("info", "/nonexistent/mesh.off")
    assert result.returncode == 1
    assert result.stderr.strip() == "formwork info: /nonexistent/mesh.off: no such file"


def write_uv_sphere(path, rings=16, segments=32):
    """A closed unit sphere as OFF, outward oriented (stdlib only)."""
    points = [(0.0, 0.0, 1.0)]
    for i in range(1, rings):
        theta = math.pi * i / rings
        for j in range(segments):
            phi = 2 * math.pi * j / segments
            points.append((math.sin(theta) * math.cos(phi), math.sin(theta) * math.sin(phi), math.cos(theta)))
    points.append((0.0, 0.0, -1.0))
    south = len(points) - 1

    def ring(i, j):
        return 1 + i * segments + j % segments

    faces = [(0, ring(0, j), ring(0, j + 1)) for j in range(segments)]
    for i in range(rings - 2):
        for j in range(segments):
            faces.append((ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)))
            faces.append((ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)))
    faces += [(south, ring(rings - 2, j + 1), ring(rings - 2, j)) for j in range(segments)]
    lines = ["OFF", f"{len(points)} {len(faces)} 0"]
    lines += [f"{x!r} {y!r} {z!r}" for x, y, z in points]
    lines += [f"3 {a} {b} {c}" for a, b, c in faces]
    path.write_text("\n".join(lines) + "\n")


EQUATOR = {
    "weights": {"conformal": 1.0, "areal": 1e-5, "position": 0.001},
    "constraints": [{"type": "length", "path": {"plane": {"point": [0, 0, 0.01], "normal": [0, 0, 1]}},
                     "factor": 0.8}],
    "solver": {"max_iterations": 100},
}


def test_deform_writes_mesh_and_report(tmp_path):
    mesh, constraints = tmp_path / "sphere.off", tmp_path / "c.json"
    write_uv_sphere(mesh)
    constraints.write_text(json.dumps(EQUATOR))
    out, report_path = tmp_path / "out.off", tmp_path / "report.json"
    result = run("deform", mesh, "--constraints", constraints, "--out", out, "--report", report_path, "--json")
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    assert report == json.loads(report_path.read_text())
    for key in ("converged", "iterations", "seconds", "minimizer"):
        assert key in report
    constraint = report["constraints"][0]
    assert constraint["relative_error"] < 0.02, constraint
    assert "iteration   0" in result.stderr  # progress on stderr
    info = json.loads(run("info", "--json", out).stdout)
    assert info["vertices"] == json.loads(run("info", "--json", mesh).stdout)["vertices"]
    # Outputs are never silently replaced, and the input never.
    again = run("deform", mesh, "-c", constraints, "-o", out)
    assert again.returncode == 1 and "refusing to overwrite" in again.stderr
    into_input = run("deform", mesh, "-c", constraints, "-o", mesh, "--overwrite")
    assert into_input.returncode == 1 and "is the input mesh" in into_input.stderr


def test_deform_bad_constraints_fail_in_one_line(tmp_path):
    mesh = tmp_path / "sphere.off"
    write_uv_sphere(mesh, 8, 12)
    cases = {
        "syntax.json": ("{\n  \"weights\": {,\n}", "syntax.json:2: invalid JSON"),
        "key.json": (json.dumps({"constraints": [{"type": "area", "patch": {"faces": [0]}, "factor": 2,
                                                  "weigth": 3}]}),
                     "key.json: constraints[0]: unknown key 'weigth'"),
        "empty.json": ("", "empty.json: the file is empty"),
    }
    for name, (text, message) in cases.items():
        (tmp_path / name).write_text(text)
        result = run("deform", mesh, "-c", tmp_path / name, "-o", tmp_path / "out.off")
        assert result.returncode == 1, result.stderr
        assert message in result.stderr, result.stderr
        assert len(result.stderr.strip().splitlines()) == 1, result.stderr
        assert not (tmp_path / "out.off").exists()


def test_curvature_json_and_export_on_fandisk(tmp_path):
    mesh = MESHES / "fandisk.off"
    before = mesh.read_bytes()
    csv = tmp_path / "fandisk_curvature.csv"
    result = run("curvature", mesh, "--scale", "2", "--json", "--export", csv)
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    assert report["vertices"] == 6475
    assert report["scale"] == 2 and report["neighbourhood"] == "ball"
    assert report["radius"] == pytest.approx(2 * report["one_ring_radius"])
    for name in ("kappa1", "kappa2", "mean", "gaussian"):
        s = report[name]
        assert s["count"] == 6475
        assert s["min"] <= s["p01"] <= s["p05"] <= s["p25"] <= s["p50"] <= s["p75"] <= s["p95"] \
            <= s["p99"] <= s["max"], s
        assert all(math.isfinite(v) for v in s.values())
    # kappa1 >= kappa2 at every vertex, so their order statistics are ordered too.
    assert report["kappa1"]["p50"] >= report["kappa2"]["p50"]
    # fandisk is a closed machine part: no boundary, no isolated vertices; its sharp convex
    # and concave edges make kappa1 large positive and kappa2 large negative somewhere.
    assert report["flags"]["boundary"] == 0 and report["flags"]["isolated"] == 0
    assert report["kappa1"]["max"] > 10 and report["kappa2"]["min"] < -10
    assert report["outputs"]["export"] == str(csv)
    lines = csv.read_text().splitlines()
    assert lines[0] == "vertex,x,y,z,kappa1,kappa2,mean,gaussian,flags"
    assert len(lines) == 6476
    rows = [line.split(",") for line in lines[1:]]
    kappa2 = sorted(float(r[5]) for r in rows)
    assert kappa2[0] == pytest.approx(report["kappa2"]["min"], rel=1e-12)
    for r in rows[:200]:
        k1, k2, h, k = map(float, r[4:8])
        assert k1 >= k2 and h == pytest.approx((k1 + k2) / 2) and k == pytest.approx(k1 * k2)
    # PLY export lists the attributes in its header.
    ply = tmp_path / "fandisk_curvature.ply"
    assert run("curvature", mesh, "--export", ply, "--json").returncode == 0
    header = ply.read_bytes().split(b"end_header")[0].decode()
    for name in ("kappa1", "kappa2", "mean", "gaussian", "flags"):
        assert f" {name}\n" in header, header
    # Outputs are never silently replaced, and the input never, and the input is untouched.
    again = run("curvature", mesh, "--export", csv)
    assert again.returncode == 1 and "refusing to overwrite" in again.stderr
    assert len(again.stderr.strip().splitlines()) == 1
    copy = tmp_path / "copy.ply"
    copy.write_bytes(ply.read_bytes())
    into_input = run("curvature", copy, "--export", copy, "--overwrite")
    assert into_input.returncode == 1 and "is the input mesh" in into_input.stderr
    assert mesh.read_bytes() == before


def test_curvature_text_and_bad_options(tmp_path):
    mesh = MESHES / "fandisk.off"
    text = run("curvature", mesh)
    assert text.returncode == 0, text.stderr
    assert "6475 vertices, scale 0 (barycentric)" in text.stdout
    assert "kappa2" in text.stdout and "flags: boundary 0, isolated 0" in text.stdout
    for args, message in ((["--scale", "-1"], "--scale"),
                          (["--quantity", "curl"], "--quantity"),
                          (["--neighbourhood", "sphere"], "--neighbourhood")):
        result = run("curvature", mesh, *args)
        assert result.returncode == 2, (args, result.stderr)
        assert message in result.stderr and len(result.stderr.strip().splitlines()) == 1
    bad = run("curvature", mesh, "--export", tmp_path / "field.txt")
    assert bad.returncode == 1 and "field.txt" in bad.stderr and ".csv" in bad.stderr
    size = run("curvature", mesh, "--size", "12x", "--render", tmp_path / "r.png")
    assert size.returncode == 1 and "--size" in size.stderr


def test_curvature_render_without_display_fails_in_one_line(tmp_path):
    environment = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    png = tmp_path / "render.png"
    result = subprocess.run([CLI, "curvature", str(MESHES / "fandisk.off"), "--render", str(png)],
                            capture_output=True, text=True, timeout=120, env=environment)
    assert result.returncode == 1, result.stderr
    assert len(result.stderr.strip().splitlines()) == 1, result.stderr
    assert "xvfb-run" in result.stderr or "built without rendering" in result.stderr
    assert not png.exists()
