# SPDX-License-Identifier: MIT
"""formwork.render_mesh, formwork.render_histogram and formwork.panel(out=...): PNGs of the
requested size that show a mesh, its colours and a colour bar; report.json and panels.obj as
`formwork panel --out` writes them; the errors. Runs under xvfb-run (tests/scripting/CMakeLists.txt);
the no-display case runs a child process without DISPLAY."""
import json
import os
import pathlib
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import formwork

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "gui"))
from check_screenshot import read_png  # noqa: E402  (the suite's stdlib-only PNG reader)

MAKE_DESIGN = ROOT / "scripts" / "make_panel_design.py"
WIDTH, HEIGHT = 400, 300
# render/: the mesh viewport is the left 84 % of the image, the colour bar's the right 16 %.
LEGEND_X = int(0.84 * WIDTH) + 2

needs_display = pytest.mark.skipif(not os.environ.get("DISPLAY"), reason="needs an X display (xvfb-run)")


def pixels(path, x_from=0, x_to=None):
    width, height, rows = read_png(path)
    x_to = width if x_to is None else x_to
    return [row[3 * x:3 * x + 3] for row in rows for x in range(x_from, x_to)]


def coloured(pixel, margin=60):
    """Clearly not grey: the colour-mapped parts, not shading or text."""
    return max(pixel) - min(pixel) > margin


def sphere_with_height():
    """A sphere and a signed field in [-1, 1] whose both signs face the camera (x: the view
    looks down at the sphere from the side)."""
    sphere = formwork.icosphere(1.0, 3)
    return sphere, sphere.vertices[:, 0].copy()


@needs_display
def test_diverging_field_and_colour_bar(tmp_path):
    sphere, height = sphere_with_height()
    png = tmp_path / "height.png"
    used = formwork.render_mesh(sphere, png, height, title="z", width=WIDTH, height=HEIGHT)
    assert png.is_file()
    width, height_px, _ = read_png(png)
    assert (width, height_px) == (WIDTH, HEIGHT)
    # Both signs: the diverging map, symmetric around 0, the 98th percentile of |z|.
    assert used[0] == pytest.approx(-used[1]) and 0.9 < used[1] <= 1.0
    mesh = pixels(png, 0, LEGEND_X - 4)
    assert len(set(mesh)) > 50, "blank or flat render"
    assert any(p[2] > p[0] + 60 for p in mesh), "no blue (negative) part"
    assert any(p[0] > p[2] + 60 for p in mesh), "no red (positive) part"
    bar = pixels(png, LEGEND_X)
    assert sum(coloured(p) for p in bar) > 200, "no colour bar"


@needs_display
def test_sequential_field_and_explicit_ranges(tmp_path):
    sphere, height = sphere_with_height()
    weights = height + 1.0  # in [0, 2]
    png = tmp_path / "weights.png"
    used = formwork.render_mesh(sphere, png, weights, width=WIDTH, height=HEIGHT)
    # Non-negative: auto picks the sequential map over a robust [low, high], not centred at 0.
    assert 0 <= used[0] < 0.2 and 1.8 < used[1] <= 2.0
    mesh = pixels(png, 0, LEGEND_X - 4)
    assert any(p[0] > 180 and p[1] > 180 and p[2] < 110 for p in mesh), "no viridis yellow"
    assert sum(coloured(p) for p in pixels(png, LEGEND_X)) > 200, "no colour bar"
    assert formwork.render_mesh(sphere, png, weights, range=(0.0, 4.0), width=WIDTH, height=HEIGHT) == (0.0, 4.0)
    assert formwork.render_mesh(sphere, png, height, colormap="diverging", range=0.5, width=WIDTH,
                                height=HEIGHT) == (-0.5, 0.5)
    assert formwork.render_mesh(sphere, str(png), height, colormap="sequential", width=WIDTH,
                                height=HEIGHT)[0] < 0


@needs_display
def test_shaded_render_has_no_colour_bar(tmp_path):
    sphere, _ = sphere_with_height()
    png = tmp_path / "shaded.png"
    assert formwork.render_mesh(sphere, png, width=WIDTH, height=HEIGHT) is None
    assert read_png(png)[:2] == (WIDTH, HEIGHT)
    assert len(set(pixels(png))) > 20, "no shading"
    assert sum(coloured(p) for p in pixels(png, LEGEND_X)) < 20


@needs_display
def test_render_errors(tmp_path):
    sphere, height = sphere_with_height()
    png = tmp_path / "bad.png"
    with pytest.raises(formwork.Error, match=r"field: expected an array of shape \(%d,\)" % len(height)):
        formwork.render_mesh(sphere, png, height[:-1])
    with pytest.raises(formwork.Error, match="colormap: unknown colour map 'rainbow'"):
        formwork.render_mesh(sphere, png, height, colormap="rainbow")
    with pytest.raises(formwork.Error, match="range"):
        formwork.render_mesh(sphere, png, height, colormap="diverging", range=(-1, 2))
    with pytest.raises(formwork.Error, match="range"):
        formwork.render_mesh(sphere, png, height, range=-1.0)
    with pytest.raises(formwork.Error, match="no_such_folder"):
        formwork.render_mesh(sphere, tmp_path / "no_such_folder" / "x.png", height)
    assert not png.exists()


@needs_display
def test_histogram(tmp_path):
    png = tmp_path / "histogram.png"
    values = np.concatenate([np.zeros(1000), np.linspace(-1, 1, 100)])
    bins = formwork.render_histogram(values, png, bins=10, title="values", width=WIDTH, height=HEIGHT)
    assert sum(bins["counts"]) == 1100 and len(bins["counts"]) == 10
    assert (bins["min"], bins["max"]) == (-1.0, 1.0)
    assert read_png(png)[:2] == (WIDTH, HEIGHT)
    assert sum(coloured(p, 40) for p in pixels(png)) > 500, "no bars"
    with pytest.raises(formwork.Error, match="bin"):
        formwork.render_histogram(values, png, bins=0)


def test_no_display_is_a_one_line_error_with_the_hint(tmp_path):
    environment = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    child = subprocess.run([sys.executable, "-c", textwrap.dedent(f"""
        import formwork
        sphere = formwork.icosphere(1.0, 1)
        try:
            formwork.render_mesh(sphere, {str(tmp_path / 'x.png')!r}, sphere.vertices[:, 0])
        except formwork.Error as error:
            print(error)
        """)], capture_output=True, text=True, env=environment, timeout=120, check=True)
    message = child.stdout.strip()
    assert len(message.splitlines()) == 1
    assert "x.png" in message and "DISPLAY is unset" in message and "xvfb-run" in message
    assert not (tmp_path / "x.png").exists()


# ---------------------------------------------------------------------------- panel(out=...)

@pytest.fixture(scope="module")
def design(tmp_path_factory):
    folder = tmp_path_factory.mktemp("design")
    subprocess.run([sys.executable, MAKE_DESIGN, "hypar", "--panel-size", "4", "--out", folder],
                   check=True, capture_output=True, timeout=120)
    return str(folder / "hypar.json")


@needs_display
def test_panel_out_writes_the_cli_files(design, tmp_path):
    out = tmp_path / "out"
    report = formwork.panel(design, mode="greedy", threads=1, out=out)
    assert sorted(p.name for p in out.iterdir()) == ["mold_reuse.png", "panels.mtl", "panels.obj", "panels.png",
                                                     "report.json", "samples.csv"]
    assert json.loads((out / "report.json").read_text()) == report
    assert report["mode"] == "greedy" and report["panels"] > 0
    obj = (out / "panels.obj").read_text()
    assert "mtllib panels.mtl" in obj and obj.count("\ng panel_") == report["panels"]
    for name, least in (("panels.png", 20), ("mold_reuse.png", 3)):
        colours = set(pixels(out / name))
        assert len(colours) >= least, f"{name} looks blank"
    # The panels' type colours (formwork::PanelTypeColour), not only grey shading.
    assert any(coloured(p, 40) for p in pixels(out / "mold_reuse.png"))


@needs_display
def test_panel_out_refuses_existing_files(design, tmp_path):
    out = tmp_path / "out"
    formwork.panel(design, mode="greedy", threads=1, out=out, render=False)
    assert sorted(p.name for p in out.iterdir()) == ["panels.mtl", "panels.obj", "report.json",
                                                      "samples.csv"]
    before = (out / "report.json").read_text()
    with pytest.raises(formwork.Error, match="report.json: the file exists; refusing to overwrite it "
                                             r"\(pass overwrite=True\)"):
        formwork.panel(design, mode="greedy", out=out, render=False)
    assert (out / "report.json").read_text() == before
    report = formwork.panel(design, mode="greedy", out=str(out), render=False, overwrite=True)
    assert json.loads((out / "report.json").read_text()) == report
    (tmp_path / "a_file").write_text("")
    with pytest.raises(formwork.Error, match="is a file, not a folder"):
        formwork.panel(design, mode="greedy", out=tmp_path / "a_file")


@pytest.mark.skipif("FORMWORK_CLI" not in os.environ, reason="needs the formwork CLI")
def test_panel_out_files_match_the_cli(design, tmp_path):
    formwork.panel(design, mode="greedy", threads=1, out=tmp_path / "python", render=False)
    subprocess.run([os.environ["FORMWORK_CLI"], "panel", design, "--out", tmp_path / "cli", "--mode", "greedy",
                    "--threads", "1", "--no-render", "-q"], check=True, capture_output=True, timeout=240)

    def without_times(path):
        report = json.loads(path.read_text())
        report.pop("seconds")
        for step in report["steps"]:
            step.pop("seconds")
        return report

    assert without_times(tmp_path / "python" / "report.json") == without_times(tmp_path / "cli" / "report.json")
    assert (tmp_path / "python" / "panels.obj").read_text() == (tmp_path / "cli" / "panels.obj").read_text()
    assert (tmp_path / "python" / "panels.mtl").read_text() == (tmp_path / "cli" / "panels.mtl").read_text()
    assert (tmp_path / "python" / "samples.csv").read_text() == (tmp_path / "cli" / "samples.csv").read_text()


def test_panel_out_without_display_warns_and_skips_renders(design, tmp_path):
    environment = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    out = tmp_path / "out"
    child = subprocess.run([sys.executable, "-W", "always", "-c", textwrap.dedent(f"""
        import formwork
        formwork.panel({design!r}, mode="greedy", threads=1, out={str(out)!r})
        """)], capture_output=True, text=True, env=environment, timeout=240, check=True)
    assert "not rendering" in child.stderr and "xvfb-run" in child.stderr
    assert sorted(p.name for p in out.iterdir()) == ["panels.mtl", "panels.obj", "report.json",
                                                      "samples.csv"]
