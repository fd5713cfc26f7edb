# SPDX-License-Identifier: MIT
"""The out-of-tree panel.cone example (resources/plugin_examples/panel_cone), built against the
installed package (fixtures sdk_prefix and sdk_panel_cone, tests/sdk/CMakeLists.txt), used from
the installed CLI and the installed Python module:
- `formwork plugins --json` with FORMWORK_PLUGIN_PATH=<built cone folder> lists panel.cone;
- its closest point agrees with a brute-force search over the cone, its fit recovers exact
  cone samples under a rigid motion, its Taylor cubic agrees with a cubic fitted to samples;
- paneling the generated conical roof (scripts/make_panel_design.py cone) uses cones where they
  are the cheapest exact type, and none where they are not allowed or priced out.
Environment (set by ctest): FORMWORK_SDK_PREFIX, FORMWORK_SDK_CONE_PLUGINS,
FORMWORK_SDK_PYTHON_DIR, FORMWORK_SOURCE_DIR, FORMWORK_SDK_CMAKE."""
import json
import math
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

PREFIX = pathlib.Path(os.environ["FORMWORK_SDK_PREFIX"])
CONE_PLUGINS = pathlib.Path(os.environ["FORMWORK_SDK_CONE_PLUGINS"])
PYTHON_DIR = pathlib.Path(os.environ["FORMWORK_SDK_PYTHON_DIR"]).resolve()
SOURCE = pathlib.Path(os.environ["FORMWORK_SOURCE_DIR"])
CLI = PREFIX / "bin" / "formwork"
MAKE_DESIGN = SOURCE / "scripts" / "make_panel_design.py"


def run_cli(*args, plugin_path=CONE_PLUGINS):
    env = dict(os.environ, FORMWORK_PLUGIN_PATH=str(plugin_path))
    result = subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True, env=env, timeout=240)
    assert result.returncode == 0, f"formwork {' '.join(map(str, args))} failed:\n{result.stderr}"
    return result


@pytest.fixture(scope="module")
def formwork_module():
    """The installed Python module (not the build tree's), with the cone plugin loaded."""
    sys.path.insert(0, str(PYTHON_DIR))
    import formwork
    assert pathlib.Path(formwork.__file__).resolve().is_relative_to(PYTHON_DIR), formwork.__file__
    formwork.load_plugins(str(CONE_PLUGINS))
    listing = formwork.plugins()
    # The installed module shares the installed engine, hence its plugin folder.
    assert str((PREFIX / "lib" / "formwork" / "plugins").resolve()) in listing["directories"]
    assert "panel.cone" in [t["id"] for t in listing["panel_types"]] and listing["failures"] == []
    return formwork


def test_installed_cli_lists_the_cone_and_its_own_plugins():
    listing = json.loads(run_cli("plugins", "--json").stdout)
    ids = [t["id"] for t in listing["panel_types"]]
    print("panel types:", ids, "failures:", listing["failures"])
    assert listing["failures"] == []
    assert "panel.cone" in ids
    # The installed CLI found the installed plugin folder by itself, next to the engine.
    assert str((PREFIX / "lib" / "formwork" / "plugins").resolve()) in listing["directories"]
    assert {"panel.plane", "panel.cylinder", "panel.paraboloid", "panel.torus", "panel.cubic"} <= set(ids)
    module = next(m for m in listing["modules"] if m["name"] == "panel_cone")
    assert pathlib.Path(module["path"]).parent == CONE_PLUGINS.resolve()


def test_install_puts_the_module_into_the_prefix_plugin_folder(tmp_path):
    """`cmake --install` of the example writes <prefix>/lib/formwork/plugins/panel_cone.so: the
    folder an engine installed in that prefix searches without FORMWORK_PLUGIN_PATH. (Into a
    scratch prefix: the shared sdk-prefix must stay as sdk.install made it for other tests.)"""
    build = CONE_PLUGINS.parent
    result = subprocess.run([os.environ.get("FORMWORK_SDK_CMAKE", "cmake"), "--install", str(build), "--prefix", str(tmp_path)],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    assert (tmp_path / "lib" / "formwork" / "plugins" / "panel_cone.so").is_file()
    # The installed package ships the example sources for users to copy.
    assert (PREFIX / "share" / "formwork" / "plugin_examples" / "panel_cone" / "panel_cone.cc").is_file()


# ------------------------------------------------------------------------------ the geometry
# The canonical cone of shape [alpha, s] (panel_cone.cc): apex (0, -s, 0), axis
# D = (0, cos a, sin a), radial direction of the origin's meridian (0, sin a, -cos a), x = (1,0,0).

def cone_points(alpha, s, phi, t):
    """Points at angle phi around the axis (phi = 0: the origin's meridian) and distance t from
    the apex, in the canonical frame; phi, t arrays of one shape -> (..., 3)."""
    apex = np.array([0.0, -s, 0.0])
    axis = np.array([0.0, math.cos(alpha), math.sin(alpha)])
    radial0 = np.array([0.0, math.sin(alpha), -math.cos(alpha)])
    ex = np.array([1.0, 0.0, 0.0])
    phi, t = np.asarray(phi, float)[..., None], np.asarray(t, float)[..., None]
    radial = np.cos(phi) * radial0 + np.sin(phi) * ex
    return apex + t * (math.cos(alpha) * axis + math.sin(alpha) * radial)


def brute_force_distance(alpha, s, p):
    """Smallest distance from p to the cone by a grid over (phi, t), refined three times
    around the best sample."""
    phi_lo, phi_hi, t_lo, t_hi = -math.pi, math.pi, 0.0, 4.0 * (s + np.linalg.norm(p))
    best = None
    for _ in range(4):
        phi, t = np.meshgrid(np.linspace(phi_lo, phi_hi, 401), np.linspace(t_lo, t_hi, 401), indexing="ij")
        d = np.linalg.norm(cone_points(alpha, s, phi, t) - p, axis=-1)
        i, j = np.unravel_index(np.argmin(d), d.shape)
        best = d[i, j]
        dphi, dt = (phi_hi - phi_lo) / 400, (t_hi - t_lo) / 400
        phi_lo, phi_hi = phi[i, j] - 4 * dphi, phi[i, j] + 4 * dphi
        t_lo, t_hi = max(0.0, t[i, j] - 4 * dt), t[i, j] + 4 * dt
    return best


def test_closest_point_agrees_with_brute_force(formwork_module):
    cone = formwork_module.make_panel_type("panel.cone")
    assert cone.num_shape_parameters == 2 and cone.uses_centering
    rng = np.random.default_rng(7)
    worst = 0.0
    for alpha, s in [(math.radians(60), 6.0), (0.3, 2.0), (1.2, 10.0)]:
        shape = np.array([alpha, s])
        for p in rng.uniform(-3, 3, size=(12, 3)):
            point, normal = cone.closest_point(shape, p)
            point, normal = np.asarray(point), np.asarray(normal)
            distance = np.linalg.norm(point - p)
            brute = brute_force_distance(alpha, s, p)
            worst = max(worst, abs(distance - brute))
            # Never farther than the best sample, and the best sample not nearer either.
            assert distance <= brute + 1e-9
            assert brute - distance < 1e-6
            assert abs(np.linalg.norm(normal) - 1) < 1e-12
            # The point lies on the cone: angle alpha between (point - apex) and the axis.
            u = point - np.array([0.0, -s, 0.0])
            if np.linalg.norm(u) > 1e-9:
                axis = np.array([0.0, math.cos(alpha), math.sin(alpha)])
                assert abs(math.acos(np.clip(u @ axis / np.linalg.norm(u), -1, 1)) - alpha) < 1e-9
                assert abs(normal @ u) < 1e-9  # normal perpendicular to the generator
    print(f"closest point vs brute force: worst |difference| {worst:.3g} m over 36 points")
    origin_point, origin_normal = cone.closest_point(np.array([1.0, 4.0]), np.zeros(3))
    assert np.allclose(origin_point, 0, atol=1e-12) and np.allclose(origin_normal, [0, 0, 1], atol=1e-12)
    assert not cone.is_valid_shape(np.array([0.0, 1.0]))
    assert not cone.is_valid_shape(np.array([math.pi / 2, 1.0]))
    assert not cone.is_valid_shape(np.array([0.5, -1.0]))
    assert cone.is_valid_shape(np.array([0.5, 1.0]))


def rotation(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k


def test_fit_recovers_exact_cone_samples(formwork_module):
    cone = formwork_module.make_panel_type("panel.cone")
    rng = np.random.default_rng(3)
    for alpha, s, size in [(math.radians(60), 8.0, 2.0), (0.5, 4.0, 1.5), (1.0, 15.0, 3.0)]:
        # A panel of about size x size metres around the point at distance s on the meridian.
        half_angle = 0.5 * size / (s * math.sin(alpha))
        phi, t = np.meshgrid(np.linspace(-half_angle, half_angle, 7), np.linspace(s - size / 2, s + size / 2, 7),
                             indexing="ij")
        canonical = cone_points(alpha, s, phi, t).reshape(-1, 3)
        r = rotation(rng.normal(size=3), rng.uniform(0, math.pi))
        offset = rng.uniform(-20, 20, size=3)
        world = canonical @ r.T + offset
        fit = cone.fit(world)
        shape, frame = np.asarray(fit["shape"]), np.asarray(fit["frame"])
        # The frame is re-centred along the generator at the points' mean, so s is where the
        # panel sits: the original s plus the mean canonical y of the samples.
        expected_s = s + canonical[:, 1].mean()
        print(f"fit alpha={alpha:.4f} s={s:g}: got alpha={shape[0]:.8f} s={shape[1]:.6f} "
              f"rms={fit['rms_distance']:.3g} m")
        assert fit["rms_distance"] < 1e-7
        assert abs(shape[0] - alpha) < 1e-6
        assert abs(shape[1] - expected_s) < 1e-6
        distances = np.asarray(cone.distances(shape, frame, world))
        assert np.abs(distances).max() < 1e-6
    with pytest.raises(formwork_module.Error):
        cone.fit(np.zeros((12, 3)))
    with pytest.raises(formwork_module.Error):
        cone.fit(np.zeros((5, 3)))


def test_taylor_cubic_matches_a_fit_to_samples(formwork_module):
    cone = formwork_module.make_panel_type("panel.cone")
    alpha, s = 0.8, 5.0
    taylor = cone.taylor_cubic(np.array([alpha, s]))
    # Exact samples of a small patch around the origin, as a height field z(x, y).
    h = 0.05
    phi, t = np.meshgrid(np.linspace(-h, h, 15) / (s * math.sin(alpha)), s + np.linspace(-h, h, 15), indexing="ij")
    p = cone_points(alpha, s, phi, t).reshape(-1, 3)
    x, y, z = p[:, 0], p[:, 1], p[:, 2]
    columns = [np.ones_like(x), x, y, x * x, x * y, y * y, x ** 3, x * x * y, x * y * y, y ** 3]
    coefficients = np.linalg.lstsq(np.stack(columns, axis=1), z, rcond=None)[0]
    fitted = dict(zip("abcdef", coefficients[[3, 5, 6, 7, 8, 9]]))
    print("taylor:", {k: round(v, 6) for k, v in taylor.items()}, "fitted:", {k: round(v, 6) for k, v in fitted.items()})
    assert abs(taylor["a"] - 1 / (2 * s * math.tan(alpha))) < 1e-15
    for key in "abcdef":
        assert abs(taylor[key] - fitted[key]) < 2e-3 * abs(taylor["a"]) * (1 if key in "ab" else 1 / h), key


# ------------------------------------------------------------------------------ paneling

@pytest.fixture(scope="module")
def cone_design(tmp_path_factory):
    folder = tmp_path_factory.mktemp("cone_design")
    subprocess.run([sys.executable, str(MAKE_DESIGN), "cone", "--out", str(folder)], check=True,
                   capture_output=True, text=True)
    return folder, json.loads((folder / "cone.json").read_text())


def panel(folder, name, design):
    path = folder / f"{name}.json"
    path.write_text(json.dumps(design))
    # The single discrete step on F: the design's known answer lies on F. The full interleaved
    # iteration may leave F for a cheaper paneling within the thresholds (measured: 6 cones and
    # 9 planes, cost 62.49, network up to 28 mm off F, against 15 cones, 68.32, on F).
    report = json.loads(run_cli("panel", path, "--out", folder / f"out_{name}", "--mode", "single-discrete",
                                "--no-render", "--json", "-q").stdout)
    by_type = {k: v["panels"] for k, v in report["by_type"].items()}
    molds = {k: v["molds"] for k, v in report["by_type"].items()}
    print(f"{name}: cost {report['cost']:.2f}, panels {by_type}, molds {molds}, max divergence "
          f"{report['max_divergence_mm']:.3f} mm, max kink {report['max_kink_deg']:.3f} deg, "
          f"within thresholds {report['within_thresholds_pct']:.1f} %")
    return report, by_type


def test_paneling_uses_cones_where_they_are_cheapest(cone_design):
    folder, design = cone_design
    assert "panel.cone" in design["panel_types"]
    report, by_type = panel(folder, "cheapest", design)
    panels = sum(by_type.values())
    assert panels == 15
    assert by_type["panel.cone"] == panels  # exact and cheapest: every panel
    assert report["by_type"]["panel.cone"]["molds"] == 1  # one opening angle, one mold
    assert report["within_thresholds_pct"] == 100.0
    assert report["max_deviation_mm"] < 1e-3

    # Cones not allowed: another type takes over, at a higher cost.
    no_cones = dict(design, panel_types=[t for t in design["panel_types"] if t != "panel.cone"])
    other, other_by_type = panel(folder, "no_cones", no_cones)
    assert "panel.cone" not in other_by_type and sum(other_by_type.values()) == 15
    assert other["cost"] > report["cost"]

    # Cones allowed but priced above the alternatives: none are used.
    expensive = json.loads(json.dumps(design))
    expensive["costs"]["panel.cone"] = {"mold": 1000, "panel": 50, "per": "m2"}
    priced_out, priced_out_by_type = panel(folder, "expensive_cones", expensive)
    assert priced_out_by_type["panel.cone"] == 0 and sum(priced_out_by_type.values()) == 15
    assert priced_out["cost"] < 15 * 50
