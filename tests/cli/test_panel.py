# SPDX-License-Identifier: MIT
"""End-to-end tests of `formwork panel`: the output folder (report.json, panels.obj + .mtl), the
--json report, and one-line failures with a non-zero exit for bad input."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

CLI = os.environ.get("FORMWORK_CLI", "formwork")
MAKE_DESIGN = Path(__file__).resolve().parents[2] / "scripts" / "make_panel_design.py"


def run(*args):
    result = subprocess.run([CLI, "panel", *map(str, args)], capture_output=True, text=True, timeout=240)
    assert result.returncode >= 0, f"crashed with signal {-result.returncode}: {result.stderr}"
    return result


def one_line_error(result, *fragments):
    assert result.returncode != 0
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    for fragment in fragments:
        assert fragment in lines[0], lines[0]


@pytest.fixture(scope="module")
def design(tmp_path_factory):
    folder = tmp_path_factory.mktemp("design")
    subprocess.run([sys.executable, MAKE_DESIGN, "cylinder", "--panel-size", "4", "--out", folder],
                   check=True, capture_output=True, timeout=120)
    return folder / "cylinder.json"


def test_greedy_writes_report_and_panels(design, tmp_path):
    out = tmp_path / "out"
    result = run(design, "--out", out, "--mode", "greedy", "--no-render", "--json", "-q")
    assert result.returncode == 0, result.stderr
    printed = json.loads(result.stdout)
    written = json.loads((out / "report.json").read_text())
    assert printed == written
    assert written["mode"] == "greedy"
    assert written["design"] == str(design)
    assert written["panels"] == len(written["panel_results"]) > 0
    assert written["molds"] == len(written["mold_results"])
    assert set(written["by_type"]) >= {"panel.plane", "panel.cylinder"}
    assert sum(t["panels"] for t in written["by_type"].values()) == written["panels"]
    assert sum(b["panels"] for b in written["mold_reuse_histogram"]) == written["panels"]
    for key in ("max_divergence_mm", "max_kink_deg", "within_thresholds_pct", "cost", "steps"):
        assert key in written
    obj = (out / "panels.obj").read_text().splitlines()
    assert "mtllib panels.mtl" in obj
    assert sum(line.startswith("g panel_") for line in obj) == written["panels"]
    assert sum(line.startswith("usemtl ") for line in obj) == written["panels"]
    assert (out / "panels.mtl").read_text().count("newmtl ") >= 1
    assert not (out / "panels.png").exists()


def test_summary_and_refusing_existing_outputs(design, tmp_path):
    out = tmp_path / "out"
    first = run(design, "--out", out, "--mode", "greedy", "--no-render", "-q")
    assert first.returncode == 0, first.stderr
    assert "panels" in first.stdout and "max divergence" in first.stdout and "within thresholds" in first.stdout
    again = run(design, "--out", out, "--mode", "greedy", "--no-render", "-q")
    one_line_error(again, "report.json", "refusing to overwrite", "--overwrite")
    replaced = run(design, "--out", out, "--mode", "greedy", "--no-render", "-q", "--overwrite")
    assert replaced.returncode == 0, replaced.stderr


def test_progress_lines_on_stderr(design, tmp_path):
    result = run(design, "--out", tmp_path / "out", "--mode", "single-discrete", "--no-render")
    assert result.returncode == 0, result.stderr
    lines = [line for line in result.stderr.splitlines() if line.startswith("paneling [")]
    assert lines, result.stderr
    assert " mm " in lines[-1] and " deg " in lines[-1] and "molds" in lines[-1]


def test_missing_design_file(tmp_path):
    one_line_error(run(tmp_path / "nope.json", "--out", tmp_path / "out", "--no-render"), "nope.json")
    assert not (tmp_path / "out").exists()


def test_bad_mode(design, tmp_path):
    result = run(design, "--out", tmp_path / "out", "--mode", "fast")
    assert result.returncode == 2
    assert "fast" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1, result.stderr


def test_out_is_a_file(design, tmp_path):
    target = tmp_path / "file"
    target.write_text("x")
    one_line_error(run(design, "--out", target, "--no-render"), "is a file, not a folder")


def test_bad_design_content(tmp_path):
    design = tmp_path / "bad.json"
    design.write_text('{"reference": "r.obj", "layout": "l.obj", "thresholds": {"kink_deg": 0}}')
    one_line_error(run(design, "--out", tmp_path / "out", "--no-render"), "bad.json")
