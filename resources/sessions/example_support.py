# SPDX-License-Identifier: MIT
"""Shared plumbing of the example scripts in resources/sessions/ (not an example itself).

Where the data is (the build's extracted meshes, the repository's scripts/ and resources/), an
--out folder that never receives an input, JSON reports written atomically, progress lines, and
PNG renders through formwork.render_mesh that a --no-render flag turns off. Copy this file
together with an example script when you move the script elsewhere.

The scripts run with `python3.11` (PYTHONPATH=<build>/python) or `formwork run SCRIPT.py ARGS`;
both put this folder first on sys.path, so `import example_support` finds this file.
"""
import json
import math
import os
import pathlib
import sys
import tempfile
import time

import numpy as np

import formwork

HERE = pathlib.Path(__file__).resolve().parent
# resources/sessions/ -> the repository (or the source tree the build was configured from).
REPOSITORY = HERE.parent.parent
SCRIPTS = REPOSITORY / "scripts"
RESOURCES = REPOSITORY / "resources"


def mesh_dir():
    """The folder of the real test meshes (Debian's libcgal-demo, extracted by the build).

    Looked up in this order: $FORMWORK_MESH_DIR, $FORMWORK_TEST_MESH_DIR (set by ctest), the
    build tree the imported formwork package comes from (<build>/python/formwork ->
    <build>/data/meshes), then <repository>/build/data/meshes. Returns a path that may not exist;
    callers name it in their error message.
    """
    for variable in ("FORMWORK_MESH_DIR", "FORMWORK_TEST_MESH_DIR"):
        if os.environ.get(variable):
            return pathlib.Path(os.environ[variable])
    package = pathlib.Path(formwork.__file__).resolve().parent
    candidate = package.parent.parent / "data" / "meshes"
    if candidate.is_dir():
        return candidate
    return REPOSITORY / "build" / "data" / "meshes"


def default_mesh(name):
    """Path of one bundled mesh, e.g. default_mesh("fandisk.off")."""
    return mesh_dir() / name


def load_script(name):
    """Imports one of the repository's scripts/ (e.g. "make_panel_design") as a module, so the
    examples reuse the generators instead of copying them."""
    import importlib.util
    path = SCRIPTS / f"{name}.py"
    if not path.exists():
        raise FileNotFoundError(f"{path} not found (the examples expect the repository's scripts/ "
                                "two folders up from resources/sessions/)")
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


class Output:
    """The --out folder of one run: created if missing; refuses to write over any input."""

    def __init__(self, folder, inputs=()):
        self.folder = pathlib.Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        self.inputs = {pathlib.Path(p).resolve() for p in inputs if p}
        self.written = {}

    def path(self, name, key=None):
        """The path of output `name` in the folder; raises if it is one of the inputs."""
        path = self.folder / name
        if path.resolve() in self.inputs:
            raise ValueError(f"refusing to write {path}: it is one of the inputs (choose another --out)")
        self.written[key or name] = str(path)
        return path

    def add_input(self, path):
        self.inputs.add(pathlib.Path(path).resolve())

    def write_json(self, name, data, key=None):
        """Writes `data` as indented JSON, to a temporary file renamed into place."""
        path = self.path(name, key)
        text = json.dumps(to_json(data), indent=2, allow_nan=False) + "\n"
        handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        try:
            with os.fdopen(handle, "w") as f:
                f.write(text)
            os.replace(temporary, path)
        except BaseException:
            if os.path.exists(temporary):
                os.unlink(temporary)
            raise
        return path

    def write_mesh(self, name, mesh, key=None):
        """Writes a mesh (format by extension); replaces an earlier output of the same name."""
        path = self.path(name, key)
        formwork.write_mesh(mesh, str(path), overwrite=True)
        return path


def to_json(value):
    """numpy scalars and arrays to plain Python; NaN and infinities to None (strict JSON)."""
    if isinstance(value, dict):
        return {str(k): to_json(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_json(v) for v in value]
    if isinstance(value, np.ndarray):
        return to_json(value.tolist())
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, pathlib.Path):
        return str(value)
    return value


def say(script, message):
    """A progress line, flushed at once (the runner and `formwork run` stream it)."""
    print(f"{script}: {message}", flush=True)


def solver_progress(script, every=5):
    """A progress callback for formwork.deform / process_curvature: one line every `every`
    iterations (and the first)."""
    def callback(info):
        iteration = info.get("iteration", 0)
        if iteration <= 1 or iteration % every == 0:
            say(script, f"  iteration {iteration}: cost {info.get('cost', float('nan')):.6g}")
        return True
    return callback


def field_stats(values):
    """min, max, mean, standard deviation, rms, the largest magnitude and the 99th percentile
    of the magnitude of a per-vertex field (plain vertex averages, not area-weighted)."""
    values = np.asarray(values, dtype=float)
    return {"min": float(values.min()), "max": float(values.max()), "mean": float(values.mean()),
            "std": float(values.std()),
            "rms": float(np.sqrt(np.mean(values ** 2))), "max_abs": float(np.abs(values).max()),
            "p99_abs": float(np.percentile(np.abs(values), 99))}


def add_render_argument(parser):
    parser.add_argument("--no-render", action="store_true",
                        help="write no PNG (for machines without a display; renders need X, "
                             "e.g. xvfb-run -a -s '-screen 0 1280x800x24')")


def render(output, name, mesh, field=None, **options):
    """PNG of `mesh` (coloured by the per-vertex `field` with a colour bar) via
    formwork.render_mesh; returns the path written."""
    if not hasattr(formwork, "render_mesh"):
        raise RuntimeError("this formwork module has no render_mesh (an older build?): "
                           "rebuild, or pass --no-render")
    path = output.path(name)
    formwork.render_mesh(mesh, str(path), field, **options)
    return path


def run_main(script, main):
    """Runs main() and exits with its code; formwork.Error and bad files end the script with
    one line on stderr and exit code 1 instead of a traceback."""
    start = time.monotonic()
    try:
        code = main()
    except (formwork.Error, FileNotFoundError, FileExistsError, RuntimeError) as error:
        print(f"{script}: error: {error}", file=sys.stderr, flush=True)
        code = 1
    except KeyboardInterrupt:
        print(f"{script}: interrupted", file=sys.stderr, flush=True)
        code = 130
    say(script, f"done in {time.monotonic() - start:.1f} s" if not code else f"failed (exit code {code})")
    sys.exit(code or 0)
