# SPDX-License-Identifier: MIT
"""The open document and view of formwork-gui, for scripts in its Python console.

Only importable inside formwork-gui (its console imports it already)::

    m = formwork.gui.mesh()                 # a copy of the mesh on screen (formwork.Mesh)
    m.vertices[:, 2] *= 0.5                  # ... change it ...
    formwork.gui.set_mesh(m)                 # show it in place of the current one
    formwork.gui.screenshot("view.png")      # what the view shows, as a PNG
    s = formwork.gui.session()               # a copy of the open document (formwork.Session)

Everywhere else ``import formwork.gui`` raises ImportError; ``import formwork`` itself never
needs the GUI.
"""
import json
import os
import tempfile

try:
    import _formwork_gui as _host
except ImportError:
    raise ImportError(
        "formwork.gui is only available inside formwork-gui's Python console "
        "(plain Python has no open document or view)") from None

import formwork as _formwork

__all__ = ["has_mesh", "mesh", "set_mesh", "refresh", "screenshot", "session", "session_file",
           "source_file", "open", "save", "show_map", "undo", "redo", "set_field_values", "setup",
           "set_setup", "add_constraint", "solve"]


def has_mesh():
    """True if the window shows a mesh."""
    return _host.has_mesh()


def mesh():
    """A copy of the mesh on screen (formwork.Mesh); raises formwork.Error if none is open.
    Changing the copy changes nothing on screen until set_mesh()."""
    return _host.mesh()


def set_mesh(mesh):
    """Shows ``mesh`` (a formwork.Mesh) in place of the current one, as an edit of the open
    document; the view keeps its camera."""
    _host.set_mesh(mesh)


def refresh():
    """Redraws the view."""
    _host.refresh()


def screenshot(path):
    """Writes what the view shows as a PNG to ``path`` (str or os.PathLike; written to a
    temporary file and renamed). Raises formwork.Error if it cannot be written."""
    _host.screenshot(os.fspath(path))


def open(path):
    """Opens a mesh, photo, paneling design or session file in the window, as File > Open
    does (unsaved edits of the current document are dropped). Raises formwork.Error with the
    engine's message if it cannot be read."""
    _host.open(os.fspath(path))


def save(path=None):
    """Saves the open document as a session file, as File > Save (``path`` None: its own
    file) or File > Save As (``path`` given; ".session.json" is appended if missing)."""
    _host.save("" if path is None else os.fspath(path))


def show_map(map_id):
    """Shows a colour map as the map chooser does: "kappa1", "kappa2", "mean", "gaussian",
    "kappa1_change", "energy", "field:adaptive_weights", ...; "" shows the plain surface.
    Raises formwork.Error if the map is not available for the open document."""
    _host.show_map(map_id)


def undo():
    """Edit > Undo (nothing if there is nothing to undo)."""
    _host.undo()


def redo():
    """Edit > Redo (nothing if there is nothing to redo)."""
    _host.redo()


def set_field_values(name, values, blank=1.0):
    """One undoable edit of the per-vertex field ``name`` (e.g. "adaptive_weights", what the
    weight brush paints, "salience", "kink_threshold_deg"): ``values`` maps vertex ids to new
    values; other vertices keep theirs (``blank`` if the field did not exist yet: 1 for the
    weights, the design's kink threshold for "kink_threshold_deg"). This is the line a brush
    stroke echoes."""
    _host.set_field_values(name, {int(v): float(x) for v, x in dict(values).items()}, float(blank))


def setup():
    """A copy of the open document's setup as a dict: for a mesh session the constraints
    document of docs/constraints.md (what the Constraints dock lists), for an image session
    the image constraints of docs/image_deformation.md, for a paneling session its "mode"."""
    return json.loads(_host.setup_json())


def set_setup(setup):
    """Replaces the open document's setup by the dict ``setup`` as one undoable edit (the
    Constraints dock and the image mode then show it). It is checked as a solve would read it:
    a bad entry raises formwork.Error naming it. This is the line the docks' edits echo."""
    _host.set_setup_json(json.dumps(setup))


def add_constraint(constraint):
    """Appends ``constraint`` (a dict, one entry of the setup's "constraints") as one
    undoable edit: ``set_setup`` of the setup with it added."""
    current = setup()
    current.setdefault("constraints", []).append(constraint)
    set_setup(current)


def solve(from_last_result=False, mode=None, threads=None):
    """Solves the open document as its dock's button does and stores the result as one
    undoable edit; returns when it is done (the window waits meanwhile). Mesh sessions: the
    Constraints dock's Solve, the setup with the painted "adaptive_weights", starting from the
    input (``from_last_result=True``: from the last result, as the factor slider's and the
    handle's live re-solves do). Image sessions: the image mode's Deform. Paneling sessions:
    the Paneling dock's Run on the design with the session's "kink_threshold_deg" field, in
    ``mode`` ("full", "single-discrete", "greedy"; None: the setup's, else "full") on
    ``threads`` threads (None: 2). Raises formwork.Error with the engine's message."""
    _host.solve(bool(from_last_result), "" if mode is None else str(mode), 0 if threads is None else int(threads))


def session_file():
    """The session file of the open document (str), or None if it has none yet."""
    return _host.session_file()


def source_file():
    """The input file of the open document (the mesh, photo or design), or None."""
    return _host.source_file()


def session():
    """A copy of the open document as a formwork.Session, as it is now: kind, source, setup,
    painted fields and result, unsaved edits included. Changing the copy does not change the
    document; ``s.save(path)`` writes it (give the path: the copy was read from a temporary
    file). Raises formwork.Error if nothing is open."""
    with tempfile.TemporaryDirectory(prefix="formwork-gui-") as folder:
        path = os.path.join(folder, "document.session.json")
        _host.write_session_snapshot(path)
        return _formwork.Session.load(path)
