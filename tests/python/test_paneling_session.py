# SPDX-License-Identifier: MIT
"""A paneling session's painted kink thresholds (the field "kink_threshold_deg", docs/sessions.md):
Session.solve runs the design with them as the GUI's Run does, a saved session solves to the same
report, and a field that does not fit is refused in one line naming the session and the field."""
import json
import pathlib
import subprocess

import numpy as np
import pytest

import formwork

REPO = pathlib.Path(__file__).resolve().parents[2]


def without_seconds(value):
    if isinstance(value, dict):
        return {k: without_seconds(v) for k, v in value.items() if k != "seconds"}
    if isinstance(value, list):
        return [without_seconds(v) for v in value]
    return value


@pytest.fixture(scope="module")
def design(tmp_path_factory):
    folder = tmp_path_factory.mktemp("design")
    subprocess.run(["/usr/bin/python3.11", str(REPO / "scripts" / "make_panel_design.py"), "cylinder",
                    "--panel-size", "4", "--out", str(folder)], check=True, capture_output=True, timeout=120)
    return next(folder.glob("*.json"))


def reference_vertices(design):
    spec = json.loads(design.read_text())
    reference = spec["reference"]
    path = design.parent / (reference if isinstance(reference, str) else reference["mesh"])
    return formwork.read_mesh(path).num_vertices


def test_painted_thresholds_change_the_solve_and_survive_a_save(design, tmp_path):
    plain = formwork.Session(design)
    plain.setup = {"mode": "single-discrete"}
    unpainted = plain.solve()
    assert unpainted["sample_thresholds"]["kink_deg"]["source"] == "global"

    painted = formwork.Session(design)
    painted.setup = {"mode": "single-discrete"}
    n = reference_vertices(design)
    values = np.linspace(0.5, 4.0, n)
    painted.set_field("kink_threshold_deg", values)
    report = painted.solve()
    kink = report["sample_thresholds"]["kink_deg"]
    assert kink["source"] == "field"
    assert 0.5 <= kink["min"] < kink["max"] <= 4.0
    assert kink != unpainted["sample_thresholds"]["kink_deg"]

    path = tmp_path / "painted.session.json"
    painted.save(path)
    again = formwork.Session.load(path).solve()
    assert without_seconds(again) == without_seconds(report)


@pytest.mark.parametrize("values, message", [
    (lambda n: np.full(n - 1, 2.0), "has {short} values"),
    (lambda n: np.concatenate([[0.0], np.full(n - 1, 2.0)]), "vertex 0 is 0 degrees"),
    (lambda n: np.concatenate([np.full(n - 1, 2.0), [-3.0]]), "vertex {last} is -3 degrees"),
    (lambda n: np.concatenate([[200.0], np.full(n - 1, 2.0)]), "must be > 0 and < 180"),
])
def test_a_bad_field_is_one_line_naming_the_session_and_the_field(design, values, message, tmp_path):
    n = reference_vertices(design)
    session = formwork.Session(design)
    session.setup = {"mode": "single-discrete"}
    session.set_field("kink_threshold_deg", values(n))
    with pytest.raises(formwork.Error) as error:
        session.solve()
    text = str(error.value)
    assert "field 'kink_threshold_deg'" in text and "\n" not in text
    assert message.format(short=n - 1, last=n - 1) in text
    assert text.startswith("session: field 'kink_threshold_deg'")  # not saved yet
    # Saved and loaded, the message names the session file.
    path = tmp_path / "bad.session.json"
    session.save(path)
    with pytest.raises(formwork.Error) as error:
        formwork.Session.load(path).solve()
    assert str(error.value).startswith(f"{path}: field 'kink_threshold_deg'"), str(error.value)
