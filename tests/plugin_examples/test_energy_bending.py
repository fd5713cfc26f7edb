# SPDX-License-Identifier: MIT
"""The out-of-tree energy.bending example (resources/plugin_examples/energy_bending), built
against the installed package (fixtures sdk_prefix and sdk_energy_bending,
tests/plugin_examples/CMakeLists.txt), used
- from a constraints file with the installed CLI (`formwork deform`, the generic
  {"type": "energy", "id": "energy.bending"} entry), and
- from the installed Python module (load_plugins, make_energy, minimize, check_derivatives).
In both, a sphere held below z = -0.5 whose top is pulled sideways ends with less bending
energy with the bending term than without it, and the file and Python give the same shape.
Environment (set by ctest): FORMWORK_SDK_PREFIX, FORMWORK_SDK_BENDING_PLUGINS,
FORMWORK_SDK_PYTHON_DIR."""
import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

PREFIX = pathlib.Path(os.environ["FORMWORK_SDK_PREFIX"])
PLUGINS = pathlib.Path(os.environ["FORMWORK_SDK_BENDING_PLUGINS"])
PYTHON_DIR = pathlib.Path(os.environ["FORMWORK_SDK_PYTHON_DIR"]).resolve()
CLI = PREFIX / "bin" / "formwork"
BOTTOM = {"below_plane": {"point": [0, 0, -0.5], "normal": [0, 0, 1]}}
TOP = {"box": {"min": [-2, -2, 0.8], "max": [2, 2, 2]}}
PULL = [0.4, 0.0, 0.0]


@pytest.fixture(scope="module")
def fw():
    """The installed Python module with the example loaded."""
    sys.path.insert(0, str(PYTHON_DIR))
    import formwork
    assert pathlib.Path(formwork.__file__).resolve().is_relative_to(PYTHON_DIR), formwork.__file__
    report = formwork.load_plugins(str(PLUGINS))
    print("load_plugins:", report)
    return formwork


def run_cli(*args):
    env = dict(os.environ, FORMWORK_PLUGIN_PATH=str(PLUGINS))
    result = subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True, env=env, timeout=240)
    assert result.returncode == 0, f"formwork {' '.join(map(str, args))} failed:\n{result.stderr}"
    return result


def setup(with_bending):
    constraints = [{"type": "position", "vertices": TOP, "translate": PULL, "soft": True, "weight": 1.0}]
    if with_bending:
        constraints.append({"type": "energy", "id": "energy.bending", "parameters": {"weight": 0.5},
                            "name": "bending"})
    return {"weights": {"conformal": 1.0, "areal": 1.0, "position": 0.001},
            "fixed": [BOTTOM], "constraints": constraints, "solver": {"max_iterations": 100, "threads": 1}}


def test_installed_cli_lists_the_block_with_its_parameter():
    listing = json.loads(run_cli("plugins", "--json").stdout)
    assert listing["failures"] == []
    block = next(b for b in listing["energy_blocks"] if b["id"] == "energy.bending")
    assert [p["name"] for p in block["parameters"]] == ["weight"]
    module = next(m for m in listing["modules"] if m["name"] == "energy_bending")
    assert pathlib.Path(module["path"]).parent == PLUGINS.resolve()


def test_the_installed_module_passes_the_shipped_derivative_check(fw):
    for mesh in (fw.icosphere(radius=1.0, subdivisions=2), fw.plane_grid(size_x=2.0, size_y=1.0, nx=6, ny=3)):
        report = fw.check_derivatives(fw.make_energy("energy.bending", weight=2.0), mesh, configurations=3)
        assert report.passed, report.summary
        assert report.energy == "energy.bending"


def test_zero_at_rest_and_scale_invariant(fw):
    sphere = fw.icosphere(radius=1.0, subdivisions=2)
    bending = fw.make_energy("energy.bending")
    assert bending.evaluate(sphere) == 0.0
    squashed = sphere.vertices * np.array([1.0, 1.0, 0.7])
    e = bending.evaluate(sphere, positions=squashed)
    assert e > 1e-3
    small = fw.Mesh(1e-3 * sphere.vertices, sphere.faces)
    assert bending.evaluate(small, positions=1e-3 * squashed) == pytest.approx(e, rel=1e-9)


def test_constraints_file_and_python_use_the_block(fw, tmp_path):
    mesh_file = tmp_path / "sphere.off"
    fw.write_mesh(fw.icosphere(radius=1.0, subdivisions=3), str(mesh_file))
    sphere = fw.read_mesh(str(mesh_file))  # the reference exactly as the CLI reads it
    bending = fw.make_energy("energy.bending", weight=0.5)
    results = {}
    for with_bending in (False, True):
        name = "bent" if with_bending else "plain"
        constraints = tmp_path / f"{name}.json"
        constraints.write_text(json.dumps(setup(with_bending)))
        out = tmp_path / f"{name}.off"
        report = json.loads(run_cli("deform", mesh_file, "-c", constraints, "-o", out, "--json", "-q").stdout)
        assert report["converged"], (name, report["termination"], report["iterations"], report["final_cost"])
        results[name] = (fw.read_mesh(str(out)).vertices, report)
    bent, report = results["bent"]
    plain, _ = results["plain"]
    # The file's term is in the solve: its energy is reported per iteration.
    energies = report["iterations_report"][-1]["block_energies"]
    assert any("energy.bending" in name for name in energies), energies
    e_bent, e_plain = bending.evaluate(sphere, positions=bent), bending.evaluate(sphere, positions=plain)
    print(f"bending energy: with the term {e_bent:.6g}, without {e_plain:.6g}")
    assert e_bent < 0.9 * e_plain
    # Python: the same terms through make_energy + minimize, in the order deform adds them,
    # give the same shape.
    top = fw.select_vertices_in_box(sphere, min=[-2, -2, 0.8], max=[2, 2, 2])
    bottom = fw.select_vertices_below_plane(sphere, point=[0, 0, -0.5], normal=[0, 0, 1])
    pulled = sphere.vertices.copy()
    pulled[top] += PULL
    terms = [fw.make_energy("energy.conformal", weight=1.0), fw.make_energy("energy.areal", weight=1.0),
             fw.make_energy("energy.position", weight=0.001),
             (fw.make_energy("energy.position", weight=1.0), {"vertices": top, "target_positions": pulled}),
             bending]
    options = fw.SolverOptions.for_deformation()
    options.max_iterations = 100
    options.num_threads = 1
    result, summary = fw.minimize(sphere, terms, fixed=bottom, options=options)
    assert summary["converged"], summary["termination"]
    assert summary["terms"][4]["id"] == "energy.bending"
    assert summary["terms"][4]["initial_energy"] == 0.0 and summary["terms"][4]["energy"] > 0
    assert np.abs(result.vertices - bent).max() < 1e-6
