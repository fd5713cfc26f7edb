# SPDX-License-Identifier: MIT
"""Sharp features (thesis 4.4, Fig. 4.18) end to end: the crease case of
scripts/make_panel_design.py through `formwork panel`. Across the listed crease the panels keep
the design's 30 degree kink while the rest meets the kink threshold; detection from the
reference surface's dihedral angles finds exactly the listed edges; bad crease and mold-reuse
entries are one-line errors naming the design file and the entry."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

CLI = os.environ.get("FORMWORK_CLI", "formwork")
MAKE_DESIGN = Path(__file__).resolve().parents[2] / "scripts" / "make_panel_design.py"
CREASE_DEG = 30.0
KINK_DEG = 3.0


def run(design, out, *args):
    result = subprocess.run([CLI, "panel", str(design), "--out", str(out), "--no-render", "--json", "-q", *args],
                            capture_output=True, text=True, timeout=600)
    assert result.returncode >= 0, f"crashed with signal {-result.returncode}: {result.stderr}"
    return result


@pytest.fixture(scope="module")
def case(tmp_path_factory):
    folder = tmp_path_factory.mktemp("crease")
    subprocess.run([sys.executable, MAKE_DESIGN, "crease", "--out", folder], check=True, capture_output=True, timeout=120)
    return folder


def variant(case, name, **changes):
    """The crease design with some keys replaced (None: removed), written beside it."""
    design = json.loads((case / "crease.json").read_text())
    design["iterations"] = 2  # the case is exact: two rounds of the schedule suffice
    for key, value in changes.items():
        if value is None:
            design.pop(key, None)
        else:
            design[key] = value
    path = case / f"{name}.json"
    path.write_text(json.dumps(design, indent=2))
    return path


def listed_edges(case):
    return sorted(sorted(edge) for edge in json.loads((case / "crease.json").read_text())["creases"]["edges"])


@pytest.fixture(scope="module")
def with_crease(case, tmp_path_factory):
    result = run(variant(case, "listed"), tmp_path_factory.mktemp("listed"))
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)


def test_the_case_lists_the_middle_column_as_crease(case):
    edges = listed_edges(case)
    assert len(edges) == 6  # 12 m high at 2 m panels
    # One vertical line: consecutive vertices.
    assert all(b == a + 1 for a, b in edges) and all(edges[k][1] == edges[k + 1][0] for k in range(5))


def test_the_crease_keeps_its_angle_and_the_rest_meets_the_threshold(case, with_crease):
    report = with_crease
    creases = report["creases"]
    print(json.dumps({k: report[k] for k in ("molds", "cost", "within_thresholds_pct", "max_kink_deg",
                                                  "max_divergence_mm", "selected")}), json.dumps(creases))
    assert sorted(sorted(e) for e in creases["edges"]) == listed_edges(case)
    # Pairs of panels across the crease: one at each of the 4 interior samples of the 6 edges,
    # 2 x 2 at the 5 inner corners of the crease line, one at its 2 ends on the border.
    assert creases["crease"]["pairs"] == 6 * 4 + 5 * 4 + 2
    # Each panel is held within delta / 2 of F's normal on its own side, so across the crease
    # the kink is the design's 30 degrees within delta = 3 degrees, plus the reference mesh's
    # facets beside the crease, which lean 0.7 degree off the cylinder each (0.25 m of a 20 m
    # radius): 30 +- 4.5 degrees. Measured: 30.29 degrees at every pair.
    assert CREASE_DEG - 4.5 <= creases["crease"]["min_kink_deg"] <= creases["crease"]["max_kink_deg"] <= CREASE_DEG + 4.5
    # Away from the crease the panels meet the kink threshold; the crease does not count there.
    assert creases["smooth"]["max_kink_deg"] <= KINK_DEG + 1e-9
    assert report["max_kink_deg"] <= KINK_DEG + 1e-9
    assert report["max_divergence_mm"] <= 6 + 1e-9
    assert report["within_thresholds_pct"] == pytest.approx(100.0)
    # Both wings are the same cylinder: a handful of cylinder molds at most, no custom ones.
    assert report["custom_molds"] == 0
    assert report["by_type"]["panel.cylinder"]["panels"] == report["panels"]


def test_without_the_crease_the_fold_is_rounded_off_by_leaving_the_surface(case, with_crease, tmp_path):
    result = run(variant(case, "smooth", creases=None), tmp_path / "out")
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    print(json.dumps({k: report[k] for k in ("molds", "cost", "within_thresholds_pct", "max_kink_deg", "custom_molds",
                                                  "max_deviation_mm", "mean_deviation_mm")}))
    assert report["creases"]["edges"] == [] and report["creases"]["crease"]["pairs"] == 0
    # Held to a 3 degree kink everywhere, the paneling removes the 30 degree fold: the panels
    # meet the threshold across it only because the continuous step moves the curve network far
    # off F (measured: 184 mm at most, 95 mm on average), while with the crease marked the
    # network stays on F.
    assert report["max_kink_deg"] <= KINK_DEG + 1e-9
    assert report["max_deviation_mm"] > 50
    assert with_crease["max_deviation_mm"] < 5


def test_detection_from_dihedral_angles_finds_exactly_the_crease(case, tmp_path):
    for threshold in (5, 15, 25):
        result = run(variant(case, f"detect{threshold}", creases={"detect_deg": threshold}), tmp_path / f"out{threshold}",
                     "--mode", "greedy")
        assert result.returncode == 0, result.stderr
        found = sorted(sorted(e) for e in json.loads(result.stdout)["creases"]["edges"])
        assert found == listed_edges(case), f"detect_deg {threshold}"
    # Above the fold's angle nothing is a crease.
    result = run(variant(case, "detect40", creases={"detect_deg": 40}), tmp_path / "out40", "--mode", "greedy")
    assert result.returncode == 0, result.stderr
    assert json.loads(result.stdout)["creases"]["edges"] == []


def one_line_error(result, *fragments):
    assert result.returncode != 0
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    for fragment in fragments:
        assert fragment in lines[0], lines[0]


def test_bad_entries_are_one_line_errors(case, tmp_path):
    out = tmp_path / "out"
    bad = variant(case, "bad_edge", creases={"edges": [[35, 36], [0, 36]]})
    one_line_error(run(bad, out), str(bad), "creases.edges[1]: 0-36 is not an edge of the layout")
    bad = variant(case, "bad_zones", mold_reuse={"zones": [0] * 59})
    one_line_error(run(bad, out), str(bad), "mold_reuse.zones: has 59 entries, but the layout", "has 60 faces")
    bad = variant(case, "bad_limit", mold_reuse={"max_panels_per_mold": 0})
    one_line_error(run(bad, out), str(bad), "mold_reuse.max_panels_per_mold: must be >= 1, got 0")
    costs = {t: {"mold": 1, "panel": 1} for t in ("panel.plane", "panel.cylinder", "panel.paraboloid", "panel.torus",
                                                  "panel.cubic", "panel.bent")}
    bad = variant(case, "bad_type", costs=costs,
                  mold_reuse={"segment_panel_types": [{"segments": [0, 1], "panel_types": ["panel.plane", "panel.bent"]}]})
    one_line_error(run(bad, out), str(bad), "mold_reuse.segment_panel_types[0].panel_types[1]: unknown panel type 'panel.bent'")
    bad = variant(case, "bad_fit", weights={"fit": 0})
    one_line_error(run(bad, out), str(bad), "weights.fit: must be > 0, got 0")
