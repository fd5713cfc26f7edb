# SPDX-License-Identifier: MIT
"""Shared fixtures of the pytest suite: the real test meshes and the build's plugin folder.

ctest sets FORMWORK_TEST_MESH_DIR (meshes extracted from Debian's libcgal-demo),
FORMWORK_PLUGIN_BUILD_DIR and FORMWORK_CLI (the `formwork` executable); run by hand, set
PYTHONPATH=<build>/python and these.
"""
import json
import os
import pathlib
import subprocess

import pytest


@pytest.fixture(scope="session")
def mesh_dir():
    """Folder of the real test meshes; tests using it are skipped when there are none."""
    value = os.environ.get("FORMWORK_TEST_MESH_DIR")
    if not value:
        pytest.skip("FORMWORK_TEST_MESH_DIR is not set (libcgal-demo meshes not extracted)")
    path = pathlib.Path(value)
    assert path.is_dir(), f"FORMWORK_TEST_MESH_DIR={value} is not a folder"
    return path


@pytest.fixture(scope="session")
def plugin_build_dir():
    """The build tree's plugin folder (<build>/lib/formwork/plugins)."""
    value = os.environ.get("FORMWORK_PLUGIN_BUILD_DIR")
    if not value:
        pytest.skip("FORMWORK_PLUGIN_BUILD_DIR is not set")
    return pathlib.Path(value)


@pytest.fixture(scope="session")
def cli_json():
    """Runs `formwork <args> --json` and returns its parsed output."""
    cli = os.environ.get("FORMWORK_CLI")
    if not cli:
        pytest.skip("FORMWORK_CLI is not set")

    def run(*args):
        result = subprocess.run([cli, *map(str, args), "--json"], capture_output=True, text=True,
                                check=False, timeout=120)
        assert result.stdout, result.stderr
        return json.loads(result.stdout)

    return run
