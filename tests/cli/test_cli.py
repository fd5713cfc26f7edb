# SPDX-License-Identifier: MIT
"""End-to-end tests of the `formwork` command line: reports, JSON output, help, and a clean
one-line failure with a non-zero exit for every kind of bad input."""
import json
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
