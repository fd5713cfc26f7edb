# SPDX-License-Identifier: MIT
"""`formwork curvature MESH --filters FILE --out OUT --report REPORT`: curvature-domain processing
(thesis 3.6) from the command line: the mesh and report are written, sigma (3.23) is in the
report, and bad filters files fail in one line naming the file and the entry."""
import json
import os
import subprocess
from pathlib import Path

CLI = os.environ.get("FORMWORK_CLI", "formwork")
MESHES = Path(os.environ.get("FORMWORK_TEST_MESH_DIR", "build/data/meshes"))


def run(*args):
    result = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, timeout=240)
    assert result.returncode >= 0, f"crashed with signal {-result.returncode}: {result.stderr}"
    return result


def test_processing_writes_mesh_and_report(tmp_path):
    filters = tmp_path / "filters.json"
    filters.write_text(json.dumps({
        "filters": [{"type": "scale", "kappa1": 1.5}],
        "solver": {"reinitializations": 1, "max_iterations": 30}}))
    out, report = tmp_path / "out.off", tmp_path / "report.json"
    result = run("curvature", MESHES / "cactus.off", "--filters", filters, "--out", out,
                 "--report", report, "--quiet")
    assert result.returncode == 0, result.stderr
    assert "sigma" in result.stdout and f"wrote {out}" in result.stdout
    assert out.exists()
    data = json.loads(report.read_text())
    for key in ("sigma", "iterations", "seconds", "solves", "kept_solves", "layers", "converged", "termination"):
        assert key in data, key
    assert data["solves"] == 2 and data["kept_solves"] in (1, 2)
    assert data["iterations"] > 0
    # The targets are partly met: better than the unchanged mesh, not beyond exact.
    assert 0.3 < data["sigma"] <= 1.0
    layer = data["layers"][0]
    assert layer["target"]["kappa1"]["mean"] > layer["original"]["kappa1"]["mean"]
    assert layer["achieved"]["kappa1"]["mean"] > layer["original"]["kappa1"]["mean"]


def test_processing_json_output(tmp_path):
    filters = tmp_path / "filters.json"
    filters.write_text('{"filters": [{"type": "clamp", "min": -2, "max": 2}], "solver": {"max_iterations": 5, '
                       '"reinitializations": 0}}')
    result = run("curvature", MESHES / "cactus.off", "--filters", filters, "--out", tmp_path / "o.off",
                 "--json", "--quiet")
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)
    assert data["solves"] == 1 and "sigma" in data


def test_bad_filters_fail_in_one_line(tmp_path):
    filters = tmp_path / "bad.json"
    filters.write_text('{"filters": [{"type": "scale", "kappa3": 2}]}')
    result = run("curvature", MESHES / "cactus.off", "--filters", filters, "--out", tmp_path / "o.off")
    assert result.returncode == 1
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert f"{filters}: filters[0]: unknown key 'kappa3'" in lines[0]
    assert not (tmp_path / "o.off").exists()


def test_out_needs_filters_and_filters_need_out(tmp_path):
    result = run("curvature", MESHES / "cactus.off", "--out", tmp_path / "o.off")
    assert result.returncode != 0 and "--out: needs --filters" in result.stderr
    filters = tmp_path / "f.json"
    filters.write_text('{"filters": []}')
    result = run("curvature", MESHES / "cactus.off", "--filters", filters)
    assert result.returncode != 0 and "--filters: needs --out" in result.stderr
