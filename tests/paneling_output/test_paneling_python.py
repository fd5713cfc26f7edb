# SPDX-License-Identifier: MIT
"""formwork.panel and formwork.read_panel_design: the report dict is what `formwork panel --json`
prints, progress dicts, cancelling, exceptions from the callback, bad input."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import formwork

MAKE_DESIGN = Path(__file__).resolve().parents[2] / "scripts" / "make_panel_design.py"


@pytest.fixture(scope="module")
def design(tmp_path_factory):
    folder = tmp_path_factory.mktemp("design")
    subprocess.run([sys.executable, MAKE_DESIGN, "cylinder", "--panel-size", "4", "--out", folder],
                   check=True, capture_output=True, timeout=120)
    return str(folder / "cylinder.json")


def without_times(report):
    report = dict(report)
    report.pop("seconds")
    report["steps"] = [{k: v for k, v in s.items() if k != "seconds"} for s in report["steps"]]
    return report


def test_read_panel_design(design):
    summary = formwork.read_panel_design(design)
    assert summary["path"] == design
    assert summary["layout"]["segments"] > 0
    assert summary["reference"]["faces"] > 0
    assert summary["thresholds"]["divergence_mm"] == pytest.approx(6.0)
    assert summary["thresholds"]["kink_deg"] == pytest.approx(3.0)
    assert "panel.cylinder" in summary["panel_types"]


def test_panel_report_and_progress(design):
    steps = []
    report = formwork.panel(design, mode="greedy", threads=1, progress=steps.append)
    assert report["mode"] == "greedy"
    assert report["panels"] == len(report["panel_results"]) > 0
    assert set(report["by_type"]) >= {"panel.plane", "panel.cylinder"}
    assert steps, "no progress"
    assert set(steps[-1]) == {"iteration", "num_iterations", "stage", "divergence_mm", "kink_deg", "cost",
                              "molds", "seconds"}


@pytest.mark.skipif("FORMWORK_CLI" not in os.environ, reason="needs the formwork CLI")
def test_panel_report_is_the_cli_report(design, tmp_path):
    printed = subprocess.run([os.environ["FORMWORK_CLI"], "panel", design, "--out", tmp_path / "out", "--mode",
                              "greedy", "--no-render", "--json", "-q"],
                             capture_output=True, text=True, timeout=240, check=True).stdout
    assert without_times(formwork.panel(design, mode="greedy")) == without_times(json.loads(printed))


def test_cancel_and_callback_exceptions(design):
    with pytest.raises(formwork.Error, match="cancelled"):
        formwork.panel(design, mode="single-discrete", progress=lambda step: False)

    def fail(step):
        raise KeyError("from the callback")

    with pytest.raises(KeyError, match="from the callback"):
        formwork.panel(design, mode="single-discrete", progress=fail)


def test_bad_input(design, tmp_path):
    with pytest.raises(formwork.Error, match="unknown paneling mode 'fast'"):
        formwork.panel(design, mode="fast")
    with pytest.raises(formwork.Error, match="threads"):
        formwork.panel(design, threads=0)
    with pytest.raises(formwork.Error, match="nope.json"):
        formwork.panel(str(tmp_path / "nope.json"))
    with pytest.raises(formwork.Error, match="nope.json"):
        formwork.read_panel_design(str(tmp_path / "nope.json"))
