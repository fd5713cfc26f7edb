# SPDX-License-Identifier: MIT
"""The plugin registry as Python data: modules, failures, energy blocks and panel types."""
import os

import pytest

import formwork

DESCRIPTOR_KEYS = {"id", "label", "description", "module", "parameters"}
PARAMETER_KEYS = {"name", "type", "default", "minimum", "maximum", "unit", "tooltip", "choices"}
PYTHON_TYPES = {"bool": bool, "int": int, "double": float, "string": str}


def test_listing_is_what_the_cli_prints(cli_json):
    # Before any load_plugins() call, the process has loaded exactly the default folders.
    assert formwork.plugins() == cli_json("plugins")


def test_default_plugins_load_without_failures():
    report = formwork.plugins()
    assert set(report) == {"directories", "modules", "energy_blocks", "panel_types", "failures"}
    assert report["energy_blocks"] == formwork.energy_blocks()
    assert report["panel_types"] == formwork.panel_types()
    assert report["failures"] == []
    assert report["modules"], "no plugin module was loaded from " + repr(report["directories"])
    for module in report["modules"]:
        assert set(module) == {"name", "path", "energy_blocks", "panel_types"}
        assert module["name"] and os.path.isabs(module["path"])
        assert module["path"].endswith(".so")


def test_energy_position_and_panel_plane_are_registered():
    energy_ids = [block["id"] for block in formwork.energy_blocks()]
    panel_ids = [panel["id"] for panel in formwork.panel_types()]
    assert "energy.position" in energy_ids
    assert "panel.plane" in panel_ids
    assert energy_ids == sorted(energy_ids) and panel_ids == sorted(panel_ids)


@pytest.mark.parametrize("listing", [formwork.energy_blocks, formwork.panel_types])
def test_descriptors_are_complete(listing):
    modules = {module["name"]: module for module in formwork.plugins()["modules"]}
    kind = "energy_blocks" if listing is formwork.energy_blocks else "panel_types"
    for item in listing():
        assert set(item) == DESCRIPTOR_KEYS
        assert item["label"] and item["description"]
        # The module that registered the item lists its id.
        assert item["id"] in modules[item["module"]][kind]
        names = [parameter["name"] for parameter in item["parameters"]]
        assert len(names) == len(set(names))
        for parameter in item["parameters"]:
            assert set(parameter) == PARAMETER_KEYS
            assert parameter["type"] in PYTHON_TYPES
            assert type(parameter["default"]) is PYTHON_TYPES[parameter["type"]]
            assert isinstance(parameter["unit"], str) and parameter["tooltip"]
            for bound in ("minimum", "maximum"):
                assert parameter[bound] is None or isinstance(parameter[bound], float)
            assert isinstance(parameter["choices"], list)
            if parameter["choices"]:
                assert parameter["type"] == "string"
                assert parameter["default"] in parameter["choices"]
            if parameter["type"] in ("int", "double"):
                if parameter["minimum"] is not None:
                    assert parameter["default"] >= parameter["minimum"]
                if parameter["maximum"] is not None:
                    assert parameter["default"] <= parameter["maximum"]


def test_lookup_by_id():
    listed = {block["id"]: block for block in formwork.energy_blocks()}
    assert formwork.energy_block("energy.position") == listed["energy.position"]
    panels = {panel["id"]: panel for panel in formwork.panel_types()}
    assert formwork.panel_type("panel.plane") == panels["panel.plane"]


def test_unknown_id_raises_listing_known_ids():
    with pytest.raises(formwork.Error, match="energy.position"):
        formwork.energy_block("energy.no_such_block")
    with pytest.raises(formwork.Error, match="panel.plane"):
        formwork.panel_type("panel.no_such_type")


def test_loading_an_already_loaded_folder_is_a_no_op(plugin_build_dir):
    before = formwork.energy_blocks()
    report = formwork.load_plugins(plugin_build_dir)
    assert report == {"modules": [], "failures": []}
    assert formwork.energy_blocks() == before


def test_missing_folder_raises(tmp_path):
    with pytest.raises(formwork.Error, match="no_such_folder"):
        formwork.load_plugins(tmp_path / "no_such_folder")


def test_broken_module_is_reported_not_raised(tmp_path):
    broken = tmp_path / "broken_module.so"
    broken.write_bytes(b"this is not an ELF file")
    (tmp_path / "readme.txt").write_text("not a module: ignored")
    before = formwork.energy_blocks()
    report = formwork.load_plugins(tmp_path)
    assert report["modules"] == []
    assert len(report["failures"]) == 1
    failure = report["failures"][0]
    assert failure["path"].endswith("broken_module.so") and failure["problem"]
    # Remembered for plugins(), and the registry is unchanged.
    everything = formwork.plugins()
    assert failure in everything["failures"]
    assert str(tmp_path) in everything["directories"]
    assert formwork.energy_blocks() == before
