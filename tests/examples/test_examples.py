# SPDX-License-Identifier: MIT
"""The example scripts of resources/sessions/, each run as a user runs it (a subprocess, small
arguments) into a temporary folder, with its files and report values checked; the runner's
summary; one script through `formwork run` when the CLI has it.

ctest runs this under xvfb-run (tests/examples/CMakeLists.txt), so the PNG renders are checked
too; without a display, or with a formwork module that has no render_mesh, the scripts run with
--no-render and the render checks are skipped with the reason.

Environment: PYTHONPATH=<build>/python, FORMWORK_TEST_MESH_DIR (the libcgal-demo meshes),
FORMWORK_CLI (the formwork executable, optional).
"""
import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import formwork

ROOT = pathlib.Path(__file__).resolve().parents[2]
SESSIONS = ROOT / "resources" / "sessions"
CHECKER = ROOT / "tests" / "gui" / "check_screenshot.py"


def render_unavailable():
    """Why the scripts cannot render here, or None."""
    if not hasattr(formwork, "render_mesh"):
        return "this formwork module has no render_mesh"
    if not os.environ.get("DISPLAY"):
        return "no X display (ctest runs this file under xvfb-run)"
    return None


NO_RENDER = render_unavailable()


@pytest.fixture(scope="session")
def mesh_dir():
    value = os.environ.get("FORMWORK_TEST_MESH_DIR")
    if not value:
        pytest.skip("FORMWORK_TEST_MESH_DIR is not set (libcgal-demo meshes not extracted)")
    return pathlib.Path(value)


def run_script(name, *args, out, render=False, cli=None, expect=0):
    """Runs resources/sessions/NAME.py with ARGS --out OUT; returns the completed process."""
    command = [cli, "run"] if cli else [sys.executable]
    command += [str(SESSIONS / f"{name}.py"), *map(str, args), "--out", str(out)]
    if not render:
        command.append("--no-render")
    result = subprocess.run(command, capture_output=True, text=True, timeout=600, check=False)
    print(" ".join(command))
    print(result.stdout[-3000:], result.stderr[-3000:])
    assert result.returncode == expect, f"exit code {result.returncode}:\n{result.stdout}\n{result.stderr}"
    return result


def read_report(path):
    with open(path) as f:
        return json.load(f)


def check_png(path, min_colours=20):
    """The PNG shows a coloured mesh (tests/gui/check_screenshot.py, standard library only)."""
    result = subprocess.run([sys.executable, str(CHECKER), str(path), "--min-colours", str(min_colours),
                             "--min-mesh-fraction", "0.02"], capture_output=True, text=True, check=False)
    assert result.returncode == 0, f"{path}: {result.stdout}{result.stderr}"


def loop_length(vertices, loop):
    points = vertices[np.asarray(loop)]
    return float(np.linalg.norm(points - np.roll(points, -1, axis=0), axis=1).sum())


@pytest.mark.parametrize("factor", [1.3, 0.7])
def test_vase_rim_length(tmp_path, factor):
    out = tmp_path / "vase"
    run_script("vase_rim_length", "--factor", factor, "--rings", 10, "--segments", 20, out=out)
    report = read_report(out / "report.json")
    rim = report["rim"]
    assert rim["target_length"] == pytest.approx(factor * rim["initial_length"])
    assert rim["relative_error"] < 0.02, rim
    # Measured again here, on the written mesh: the top loop of the result.
    result = formwork.read_mesh(str(out / "vase_rim.off"))
    source = formwork.read_mesh(str(out / "vase.off"))
    loops = formwork.boundary_loops(result)
    top = max(loops, key=lambda loop: source.vertices[np.asarray(loop), 2].mean())
    assert loop_length(result.vertices, top) == pytest.approx(rim["target_length"], rel=0.02)
    assert loop_length(source.vertices, top) == pytest.approx(rim["initial_length"], rel=1e-5)
    assert report["bottom_max_displacement"] < 1e-6  # the bottom loop is fixed
    assert report["summary"]["rim_error_pct"] == pytest.approx(100 * rim["relative_error"])


def test_fandisk_bend(tmp_path, mesh_dir):
    out = tmp_path / "fandisk"
    run_script("fandisk_bend", "--mesh", mesh_dir / "fandisk.off", "--max-iterations", 8, out=out)
    report = read_report(out / "report.json")
    section = report["section"]
    assert section["type"] == "normal_curvature"
    assert section["target"] == pytest.approx(2.0 * section["initial"])
    # Most of the way from the initial normal curvature to the doubled one.
    assert abs(section["achieved"] - section["target"]) < 0.25 * abs(section["target"] - section["initial"]), section
    result = formwork.read_mesh(str(out / "fandisk_bend.off"))
    assert result.num_vertices == report["input"]["vertices"]
    assert report["max_displacement"] > 1e-3  # it did bend
    # The saved session holds the same result, and solving it again reproduces it exactly.
    session = formwork.Session.load(out / "fandisk_bend.session.json")
    assert session.kind == "mesh" and session.source == os.path.normpath(os.path.abspath(mesh_dir / "fandisk.off"))
    stored = session.result["positions"]
    assert np.allclose(stored, result.vertices, atol=1e-6)  # the OFF file holds single precision
    session.solve()
    assert np.array_equal(session.result["positions"], stored)


def test_bunny_curvature_clamp(tmp_path, mesh_dir):
    out = tmp_path / "bunny"
    run_script("bunny_curvature_clamp", "--mesh", mesh_dir / "bunny00.off", "--max-iterations", 4,
               "--reinitializations", 0, out=out)
    report = read_report(out / "report.json")
    before, after = report["kappa_before"], report["kappa_after"]
    assert after["max_abs"] < before["max_abs"], (before, after)
    assert after["p99_abs"] < before["p99_abs"], (before, after)
    assert report["outside_bounds_fraction"]["after"] < report["outside_bounds_fraction"]["before"]
    low, high = report["clamp"]["min"], report["clamp"]["max"]
    target = report["processing"]["layers"][0]["target"] if "layers" in report["processing"] else None
    if target:  # the engine's targets are the clamped curvatures
        assert target["kappa1"]["max"] <= high + 1e-9 and target["kappa2"]["min"] >= low - 1e-9
    assert formwork.read_mesh(str(out / "bunny_clamped.off")).num_vertices == report["input"]["vertices"]


def test_photo_straighten(tmp_path):
    out = tmp_path / "photo"
    run_script("photo_straighten", "--max-edge-px", 40, out=out, render=True)  # renders nothing
    report = read_report(out / "report.json")
    straight = report["straightness"]
    assert straight["lines"] == 20
    assert straight["input_rms_px"] > 1.0  # the fisheye bends the lines visibly
    assert straight["result_rms_px"] < 0.1 * straight["input_rms_px"], straight
    for line in report["lines"]:
        assert line["snap_px"] < 1e-3  # the curve points are mesh vertices
        assert line["result_rms_px"] < line["input_rms_px"]
        # The engine measures on every mesh vertex of the curve (the refined ones too), this
        # script on the curve's own points: the same bend, not the same sample.
        assert line["engine_initial_rms_px"] == pytest.approx(line["input_rms_px"], rel=0.2)
        assert line["engine_rms_px"] < 0.1 * line["engine_initial_rms_px"]
    corrected = formwork.read_image(str(out / "corrected.png"))
    photo = formwork.read_image(str(out / "case" / "fisheye.png"))
    assert corrected.shape[:2] == photo.shape[:2]


def test_hypar_paneling(tmp_path):
    out = tmp_path / "hypar"
    render = NO_RENDER is None
    run_script("hypar_paneling", "--panel-size", 6, "--mode", "single-discrete", out=out, render=render)
    report = read_report(out / "report.json")
    totals = report["totals"]
    assert totals["panels"] == report["design"]["panels"] > 0
    assert totals["molds"] > 0
    assert totals["within_thresholds_pct"] >= 90.0, totals
    assert totals["max_divergence_mm"] <= 6.0 + 1e-6 or totals["within_thresholds_pct"] < 100
    result = read_report(out / "result" / "report.json")  # formwork.panel's own
    assert result["cost"] == pytest.approx(totals["cost"])
    assert (out / "result" / "panels.obj").stat().st_size > 0
    if render:
        check_png(out / "result" / "panels.png", min_colours=4)
        check_png(out / "result" / "mold_reuse.png", min_colours=4)


def noisy_sphere(seed=3):
    """A unit icosphere with its vertices moved radially by up to 2%."""
    sphere = formwork.icosphere(1.0, 3)
    rng = np.random.default_rng(seed)
    vertices = sphere.vertices * (1.0 + 0.02 * rng.uniform(-1, 1, (sphere.num_vertices, 1)))
    return formwork.Mesh(vertices, sphere.faces)


def write_off(path, mesh):
    formwork.write_mesh(mesh, str(path))


def test_batch_folder_reports_bad_files(tmp_path):
    folder = tmp_path / "meshes"
    folder.mkdir()
    write_off(folder / "sphere.off", noisy_sphere())
    write_off(folder / "torus.off", formwork.torus(1.0, 0.4, 24, 12))
    (folder / "broken.off").write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n")
    (folder / "notes.txt").write_text("not a mesh, and not matched by the pattern\n")
    out = tmp_path / "batch"
    run_script("batch_folder", "--folder", folder, "--pattern", "*.off", "--max-iterations", 4,
               out=out, render=True, expect=1)
    summary = read_report(out / "summary.json")
    status = {entry["name"]: entry for entry in summary["entries"]}
    assert set(status) == {"broken", "sphere", "torus"}
    assert status["broken"]["status"] == "failed"
    assert "broken.off" in status["broken"]["error"]
    assert status["sphere"]["status"] == status["torus"]["status"] == "ok"
    assert summary["failed"] == ["broken"]
    assert summary["counts"] == {"ok": 2, "skipped": 0, "failed": 1}
    sphere = read_report(out / "sphere.json")
    # Smoothing (cross-scale targets) evens out the noise of the mean curvature on the sphere.
    before, after = sphere["curvature_before"]["mean"], sphere["curvature_after"]["mean"]
    assert after["std"] < 0.7 * before["std"], (before, after)
    assert after["mean"] == pytest.approx(1.0, rel=0.2)
    assert (out / "sphere.smooth.off").exists() and (out / "torus.smooth.off").exists()
    assert read_report(out / "broken.json")["status"] == "failed"
    assert "| broken | failed |" in (out / "summary.md").read_text()
    assert sorted(p.name for p in folder.iterdir()) == ["broken.off", "notes.txt", "sphere.off", "torus.off"]


def test_batch_folder_area_edit_skips_large(tmp_path):
    folder = tmp_path / "meshes"
    folder.mkdir()
    write_off(folder / "small.off", formwork.icosphere(1.0, 1))
    write_off(folder / "large.off", formwork.icosphere(1.0, 4))
    out = tmp_path / "batch"
    run_script("batch_folder", "--folder", folder, "--edit", "area", "--area-factor", 1.5,
               "--max-vertices", 1000, out=out, render=True)
    summary = read_report(out / "summary.json")
    assert summary["counts"] == {"ok": 1, "skipped": 1, "failed": 0}
    small = read_report(out / "small.json")
    assert small["edit_report"]["relative_error"] < 0.02
    assert small["area_after"] == pytest.approx(1.5 * small["area"], rel=0.02)


def test_runner_summary(tmp_path):
    out = tmp_path / "examples"
    command = [sys.executable, str(SESSIONS / "run_all.py"), "--quick", "--only", "vase_rim_length",
               "--only", "photo_straighten", "--out", str(out)]
    if NO_RENDER:
        command.append("--no-render")
    result = subprocess.run(command, capture_output=True, text=True, timeout=600, check=False)
    print(result.stdout[-3000:], result.stderr[-3000:])
    assert result.returncode == 0, result.stdout + result.stderr
    summary = read_report(out / "summary.json")
    assert [row["script"] for row in summary["scripts"]] == ["vase_rim_length", "photo_straighten"]
    assert all(row["status"] == "ok" for row in summary["scripts"])
    vase = summary["scripts"][0]["key_numbers"]
    assert vase["rim_error_pct"] < 2.0
    assert (out / "vase_rim_length" / "vase_rim.off").exists() and (out / "photo_straighten" / "corrected.png").exists()
    table = (out / "summary.md").read_text()
    assert "| vase_rim_length | ok |" in table and "rim_error_pct=" in table
    assert "| script | status | seconds | key numbers |" in result.stdout


def test_runner_reports_a_failing_script(tmp_path):
    # A mesh folder that does not exist makes the batch script fail; the runner says so.
    out = tmp_path / "examples"
    env = dict(os.environ, FORMWORK_MESH_DIR=str(tmp_path / "missing"))
    result = subprocess.run([sys.executable, str(SESSIONS / "run_all.py"), "--quick", "--only", "batch_folder",
                             "--no-render", "--out", str(out)], capture_output=True, text=True, timeout=600,
                            check=False, env=env)
    print(result.stdout[-2000:], result.stderr[-2000:])
    assert result.returncode == 1
    row = read_report(out / "summary.json")["scripts"][0]
    assert row["status"] == "failed" and row["exit_code"] == 1
    assert "FAILED: batch_folder" in result.stdout


@pytest.mark.skipif(NO_RENDER is not None, reason=f"renders not checked: {NO_RENDER}")
def test_renders(tmp_path, mesh_dir):
    vase = tmp_path / "vase"
    run_script("vase_rim_length", "--rings", 10, "--segments", 20, out=vase, render=True)
    check_png(vase / "vase_rim.png")
    bunny = tmp_path / "bunny"
    run_script("bunny_curvature_clamp", "--mesh", mesh_dir / "fandisk.off", "--max-iterations", 3,
               "--reinitializations", 0, out=bunny, render=True)
    check_png(bunny / "kappa_before.png")
    check_png(bunny / "kappa_after.png")
    assert read_report(bunny / "report.json")["renders"]["after"].endswith("kappa_after.png")


def formwork_run_available():
    cli = os.environ.get("FORMWORK_CLI")
    if not cli or not os.path.exists(cli):
        return None
    probe = subprocess.run([cli, "run", "--help"], capture_output=True, text=True, check=False)
    return cli if probe.returncode == 0 else None


def test_through_formwork_run(tmp_path):
    cli = formwork_run_available()
    if not cli:
        pytest.skip("FORMWORK_CLI has no `run` subcommand (or is not set)")
    out = tmp_path / "vase"
    run_script("vase_rim_length", "--factor", 0.7, "--rings", 10, "--segments", 20, out=out, cli=cli)
    assert read_report(out / "report.json")["rim"]["relative_error"] < 0.02
    folder = tmp_path / "meshes"
    folder.mkdir()
    write_off(folder / "sphere.off", formwork.icosphere(1.0, 2))
    (folder / "bad.off").write_text("OFF\n")
    run_script("batch_folder", "--folder", folder, "--max-iterations", 3, out=tmp_path / "batch", cli=cli,
               render=True, expect=1)
    assert read_report(tmp_path / "batch" / "summary.json")["failed"] == ["bad"]
