# SPDX-License-Identifier: MIT
"""formwork.Session: kinds, setup, painted fields, solve, and the session file (docs/sessions.md):
round trips bit for bit, atomic saves, refusal of newer versions and of mismatched sources."""
import json
import os
import pathlib
import resource
import shutil
import signal
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import formwork

REPO = pathlib.Path(__file__).resolve().parents[2]

# A sphere whose equator is shortened to 70%: the setup of a constraints file (docs/constraints.md).
EQUATOR_SETUP = {
    "weights": {"conformal": 1.0, "areal": 1e-5, "position": 0.001},
    "constraints": [{"type": "length", "factor": 0.7,
                     "path": {"plane": {"point": [0, 0, 0], "normal": [0, 0, 1]}}}],
    "solver": {"max_iterations": 15},
}


@pytest.fixture()
def sphere_file(tmp_path):
    path = tmp_path / "sphere.off"
    formwork.write_mesh(formwork.icosphere(1.0, 3), str(path))
    return path


# Areal energy strong enough that the shape cannot just scale (conformal maps may): where the
# adaptive weights are high the surface moves less (thesis 3.5).
WEIGHTED_SETUP = {
    "weights": {"conformal": 1.0, "areal": 0.1, "position": 0.001},
    "constraints": [{"type": "length", "factor": 0.7,
                     "path": {"plane": {"point": [0, 0, 0.3], "normal": [0, 0, 1]}}}],
    "solver": {"max_iterations": 40},
}


def cap_weights(mesh, cap_weight, rest_weight):
    return np.where(mesh.vertices[:, 2] > 0.3, cap_weight, rest_weight)


def solved_session(sphere_file):
    session = formwork.Session(sphere_file)
    session.setup = WEIGHTED_SETUP
    session.set_field("adaptive_weights", cap_weights(session.mesh(), 20.0, 1.0))
    session.solve()
    return session


def test_kind_comes_from_the_extension(tmp_path):
    assert formwork.Session(tmp_path / "a.OFF").kind == "mesh"
    assert formwork.Session(tmp_path / "a.jpg").kind == "image"
    assert formwork.Session(tmp_path / "design.json").kind == "paneling"
    assert formwork.Session(tmp_path / "a.dat", kind="mesh").kind == "mesh"
    with pytest.raises(formwork.Error, match=r"a\.dat: cannot tell what to open from the extension '\.dat'"):
        formwork.Session(tmp_path / "a.dat")
    with pytest.raises(formwork.Error, match="unknown session kind 'photo'"):
        formwork.Session(tmp_path / "a.png", kind="photo")


def test_source_is_absolute_and_stored_relative(sphere_file, tmp_path):
    os.chdir(tmp_path)
    session = formwork.Session("sphere.off")
    assert session.source == str(sphere_file)
    session.save(tmp_path / "sphere.session.json")
    document = json.loads((tmp_path / "sphere.session.json").read_text())
    assert document["format"] == "formwork.session"
    assert document["version"] == formwork.SESSION_FORMAT_VERSION == 1
    assert document["source"] == "sphere.off"
    # The session and its mesh move together.
    moved = tmp_path / "moved"
    moved.mkdir()
    shutil.move(str(sphere_file), moved / "sphere.off")
    shutil.move(str(tmp_path / "sphere.session.json"), moved / "s.json")
    assert formwork.Session.load(moved / "s.json").source == str(moved / "sphere.off")


def test_solve_meets_the_setup(sphere_file):
    session = formwork.Session(sphere_file)
    session.setup = EQUATOR_SETUP
    report = session.solve()
    length = report["constraints"][0]
    assert length["type"] == "length"
    assert length["relative_error"] < 0.02, length
    deformed = session.result_mesh()
    assert np.all(np.isfinite(deformed.vertices))
    assert np.array_equal(session.result["positions"], deformed.vertices)
    assert session.result["report"] == report


def test_adaptive_weights_stiffen_where_they_are_high(sphere_file):
    rest = formwork.read_mesh(str(sphere_file)).vertices
    cap = rest[:, 2] > 0.35
    below = rest[:, 2] < 0.25

    def cap_over_rest_motion(weights):
        session = formwork.Session(sphere_file)
        session.setup = WEIGHTED_SETUP
        if weights is not None:
            session.set_field("adaptive_weights", weights(session.mesh()))
        session.solve()
        moved = np.linalg.norm(session.result["positions"] - rest, axis=1)
        return moved[cap].mean() / moved[below].mean()

    uniform = cap_over_rest_motion(None)
    stiff_cap = cap_over_rest_motion(lambda mesh: cap_weights(mesh, 20.0, 1.0))
    stiff_rest = cap_over_rest_motion(lambda mesh: cap_weights(mesh, 1.0, 20.0))
    print(f"cap / rest mean displacement: uniform {uniform:.3f}, stiff cap {stiff_cap:.3f}, stiff rest {stiff_rest:.3f}")
    assert stiff_cap < 0.85 * uniform
    assert stiff_rest > 1.15 * uniform


def test_round_trip_reproduces_the_solve_bit_for_bit(sphere_file, tmp_path):
    session = solved_session(sphere_file)
    session.view = {"camera": {"position": [0, 0, 5]}, "map": "kappa1"}
    path = tmp_path / "sphere.session.json"
    assert session.save(path) == str(path)
    loaded = formwork.Session.load(path)
    assert loaded.kind == "mesh" and loaded.path == str(path)
    assert loaded.setup == session.setup
    assert loaded.view == session.view
    assert loaded.fields.keys() == {"adaptive_weights"}
    # Stored values come back as the same doubles, not merely close ones.
    assert np.array_equal(loaded.fields["adaptive_weights"], session.fields["adaptive_weights"])
    assert np.array_equal(loaded.result["positions"], session.result["positions"])
    assert loaded.result["report"] == session.result["report"]
    # Solving the loaded session again gives exactly the stored result.
    loaded.solve()
    assert np.array_equal(loaded.result["positions"], session.result["positions"])
    # And a second save of an unchanged session writes the same bytes.
    again = tmp_path / "again.session.json"
    formwork.Session.load(path).save(again)
    assert again.read_bytes() == path.read_bytes()


def test_newer_version_and_foreign_files_are_refused(sphere_file, tmp_path):
    path = tmp_path / "s.json"
    formwork.Session(sphere_file).save(path)
    document = json.loads(path.read_text())
    document["version"] = 2
    path.write_text(json.dumps(document))
    with pytest.raises(formwork.Error, match=r"s\.json: session format version 2 was written by a newer "
                                             r"Formwork; this one reads versions up to 1"):
        formwork.Session.load(path)
    constraints = tmp_path / "constraints.json"
    constraints.write_text(json.dumps(EQUATOR_SETUP))
    with pytest.raises(formwork.Error, match=r"constraints\.json: not a session file"):
        formwork.Session.load(constraints)
    document["version"] = 1
    document["colour"] = "red"
    path.write_text(json.dumps(document))
    with pytest.raises(formwork.Error, match="unknown key 'colour'"):
        formwork.Session.load(path)
    (tmp_path / "broken.json").write_text('{"format": "formwork.session",\n "version": 1,\n "kind": }')
    with pytest.raises(formwork.Error, match=r"broken\.json:3: invalid JSON"):
        formwork.Session.load(tmp_path / "broken.json")
    with pytest.raises(formwork.Error, match=r"missing\.json: cannot open the session file"):
        formwork.Session.load(tmp_path / "missing.json")


def test_field_errors_name_the_field(sphere_file):
    session = formwork.Session(sphere_file)
    with pytest.raises(formwork.Error, match="field 'w': value 1 is not finite"):
        session.set_field("w", [1.0, float("nan")])
    with pytest.raises(formwork.Error, match="field 'w': expected a one-dimensional array"):
        session.set_field("w", np.ones((2, 2)))
    with pytest.raises(formwork.Error, match="unknown domain 'face'"):
        session.set_field("w", [1.0], domain="face")
    mesh = session.mesh()  # records the vertex count
    with pytest.raises(formwork.Error, match=f"field 'w': has 3 values, but the mesh has {mesh.num_vertices} vertices"):
        session.set_field("w", [1.0, 2.0, 3.0])
    weights = np.ones(mesh.num_vertices)
    weights[7] = -1.0
    session.set_field("adaptive_weights", weights)
    session.setup = WEIGHTED_SETUP
    with pytest.raises(formwork.Error, match="field 'adaptive_weights': vertex 7 has weight -1; adaptive weights must be positive"):
        session.solve()
    assert session.result is None  # a failed solve stores nothing
    with pytest.raises(formwork.Error, match="the session has no field 'nope'"):
        session.remove_field("nope")


def test_setup_errors_name_the_session_file(sphere_file, tmp_path):
    session = formwork.Session(sphere_file)
    session.setup = {"weights": {"conformal": 1.0}, "constraints": [{"type": "length", "factor": 0.5}]}
    session.save(tmp_path / "s.json")
    with pytest.raises(formwork.Error, match=r"s\.json: setup.*constraints\[0\]"):
        formwork.Session.load(tmp_path / "s.json").solve()
    with pytest.raises(formwork.Error, match="setup: expected a dict"):
        session.setup = [1, 2]


def test_a_replaced_mesh_is_refused(sphere_file, tmp_path):
    session = solved_session(sphere_file)
    session.save(tmp_path / "s.json")
    formwork.write_mesh(formwork.icosphere(1.0, 2), str(sphere_file), overwrite=True)  # fewer vertices now
    loaded = formwork.Session.load(tmp_path / "s.json")
    with pytest.raises(formwork.Error, match=r"s\.json: the session was saved with a 642-vertex, 1280-face "
                                             r"mesh, but .*sphere\.off now has 162 vertices and 320 faces"):
        loaded.mesh()
    with pytest.raises(formwork.Error, match="642-vertex"):
        loaded.solve()


def test_inputs_are_never_overwritten(sphere_file):
    session = formwork.Session(sphere_file)
    before = sphere_file.read_bytes()
    with pytest.raises(formwork.Error, match="is the session's own source"):
        session.save(sphere_file)
    assert sphere_file.read_bytes() == before
    with pytest.raises(formwork.Error, match="this session was never saved"):
        session.save()


# A child process that saves a large session over `path` with a file-size limit: the write
# stops part-way, as when a disk fills or the process is killed.
INTERRUPTED_SAVE = textwrap.dedent("""
    import resource, signal, sys
    import numpy as np
    import formwork
    source, path, mode = sys.argv[1:]
    session = formwork.Session(source)
    session.set_field("big", np.linspace(0.0, 1.0, 2_000_000))
    # Python ignores SIGXFSZ at start-up, so a write past the limit fails with EFBIG; with the
    # default action the process is killed in the middle of the write instead.
    if mode == "killed":
        signal.signal(signal.SIGXFSZ, signal.SIG_DFL)
    resource.setrlimit(resource.RLIMIT_FSIZE, (1 << 20, 1 << 20))  # 1 MiB per file
    try:
        session.save(path)
    except formwork.Error as error:
        print(error)
        sys.exit(3)
    sys.exit(0)
""")


@pytest.mark.parametrize("mode", ["error", "killed"])
def test_an_interrupted_save_leaves_the_old_file_intact(sphere_file, tmp_path, mode):
    path = tmp_path / "s.json"
    old = formwork.Session(sphere_file)
    old.set_field("small", [1.0, 2.0])
    old.save(path)
    before = path.read_bytes()
    child = subprocess.run([sys.executable, "-c", INTERRUPTED_SAVE, str(sphere_file), str(path), mode],
                           capture_output=True, text=True, timeout=120, env=os.environ.copy())
    if mode == "error":
        assert child.returncode == 3, child.stderr
        assert "s.json" in child.stdout and ".tmp" not in child.stdout, child.stdout
        # The temporary was removed.
        assert sorted(p.name for p in tmp_path.iterdir()) == ["s.json", "sphere.off"]
    else:
        assert child.returncode == -signal.SIGXFSZ, (child.returncode, child.stderr)
    assert path.read_bytes() == before
    assert np.array_equal(formwork.Session.load(path).fields["small"], [1.0, 2.0])


def test_image_session(tmp_path):
    # A 64 x 48 gradient photo with one pinned point moved 4 px right: the deformed vertices are
    # in pixels and the pin is met.
    y, x = np.mgrid[0:48, 0:64]
    photo = np.stack([x * 4, y * 5, np.full_like(x, 128)], axis=-1).astype(np.uint8)
    formwork.write_image(str(tmp_path / "photo.png"), photo)
    session = formwork.Session(tmp_path / "photo.png")
    assert session.kind == "image"
    session.setup = {"mesh": {"max_edge_px": 8},
                     "constraints": [{"type": "pin", "points": [[32, 24]], "to": [[36, 24]]},
                                     {"type": "pin", "points": [[2, 2], [61, 45]]}]}
    report = session.solve()
    positions = session.result["positions"]
    assert positions.shape[1] == 3 and positions.shape[0] == report["mesh"]["vertices"]
    assert np.all(positions[:, 2] == 0)
    moved = np.linalg.norm(positions[:, :2] - [36, 24], axis=1).min()
    assert moved < 1e-6, moved
    session.save(tmp_path / "photo.session.json")
    loaded = formwork.Session.load(tmp_path / "photo.session.json")
    assert loaded.kind == "image" and np.array_equal(loaded.result["positions"], positions)
    with pytest.raises(formwork.Error, match="this is a 'image' session; only mesh sessions have a result mesh"):
        loaded.result_mesh()


def test_paneling_session(tmp_path):
    subprocess.run(["/usr/bin/python3.11", str(REPO / "scripts" / "make_panel_design.py"), "cylinder",
                    "--panel-size", "4", "--out", str(tmp_path)], check=True, capture_output=True, timeout=120)
    design = next(tmp_path.glob("*.json"))
    session = formwork.Session(design)
    assert session.kind == "paneling"
    session.setup = {"mode": "single-discrete"}
    stages = []
    report = session.solve(progress=lambda p: stages.append(p["stage"]))
    assert report["mode"] == "single-discrete"
    # A cylinder facade: one cylinder mold makes every panel.
    assert report["panels"] == 24 and report["molds"] == 1
    assert report["by_type"]["panel.cylinder"] == {"molds": 1, "panels": 24}
    assert report["within_thresholds_pct"] == 100.0
    assert stages, "no progress reported"
    assert session.result["positions"].shape == (0, 3)
    session.setup = {"mode": "fast"}
    with pytest.raises(formwork.Error, match="setup.mode: unknown paneling mode 'fast'"):
        session.solve()
    session.setup = {"iterations": 3}
    with pytest.raises(formwork.Error, match="setup: unknown key 'iterations'"):
        session.solve()
