# SPDX-License-Identifier: MIT
"""Formwork: constraint-based surface processing, from Python.

The same engine calls the CLI and the GUI make, on numpy arrays:

- ``Mesh``: a manifold triangle mesh with named per-vertex and per-face attributes
  (``Mesh(vertices, faces)`` from a #V x 3 float64 and a #F x 3 integer array).
- Files: ``read_mesh``, ``write_mesh``, ``read_raw_mesh``, ``inspect`` (OFF, OBJ, PLY, STL) and
  ``find_mesh_defects``.
- Geometry (``face_areas``, ``barycentric_vertex_areas``, ``inner_angles``, ``face_normals``,
  ``vertex_normals``, ``edge_lengths``, ``signed_dihedral_angles``, ``bounding_box``,
  ``surface_area``) and topology (``boundary_loops``, ``connected_components``, ``genus``).
- Fixture meshes with known geometry: ``icosphere``, ``uv_sphere``, ``cylinder``, ``torus``,
  ``plane_grid``, ``surface_of_revolution``.
- Curvature: ``curvature`` (principal, mean and Gaussian curvature per vertex at a scale);
  ``curvature_targets`` (the targets a filter list asks for, per layer, before solving) and
  ``process_curvature`` (curvature-domain shape processing: filtered curvature targets
  reconstructed into a surface, thesis 3.6).
- Paneling (thesis chapter 4): ``panel`` (a design file to the report dict of
  ``formwork panel --json``) and ``read_panel_design``.
- Renders (PNG files, need an X display: ``xvfb-run``): ``render_mesh`` (a mesh shaded or
  coloured by a per-vertex field, with a colour bar) and ``render_histogram``.
- Sessions: ``Session`` (a mesh, photo or design with its setup, painted fields and result, saved
  as a versioned JSON file the GUI opens too; docs/sessions.md) and ``load_session``.
- Selections and paths: ``select_vertices_in_box``, ``select_vertices_in_sphere``, ...,
  ``select_faces_inside_path``, ``shortest_surface_path``, ``plane_section`` and
  ``SurfacePath`` (points on the surface, with ``length``).
- Energies: ``make_energy`` (an energy block from the registry with checked parameters: an
  ``Energy`` with ``evaluate`` and ``measure``), ``minimize`` (a sum of energy terms, solved
  like ``deform``) and ``SolverOptions``; ``check_derivatives`` (an energy block's analytic
  Jacobians against finite differences, for plugin authors: a ``DerivativeCheckReport``).
- Plugins: ``plugins``, ``load_plugins``, ``energy_blocks``, ``energy_block``, ``panel_types``,
  ``panel_type``; ``make_panel_type`` (a configured ``PanelType``: fit, distances, closest point,
  Taylor cubic).

Every engine failure raises ``formwork.Error`` (a ``ValueError``) whose message names where the
problem is (file and line, argument, parameter) and what it is.

Example::

    import formwork
    sphere = formwork.icosphere(radius=0.5, subdivisions=4)
    print(formwork.surface_area(sphere), formwork.genus(sphere))
"""

# The compiled extension holds the docstrings; this package only gives it its public name.
# Names are listed explicitly (not `import *`) so editors and linters see them; a test checks
# that the list covers every public name of the extension.
from formwork._formwork import (  # noqa: F401  (re-exports)
    Error,
    Mesh,
    __version__,
    # files
    find_mesh_defects,
    inspect,
    read_mesh,
    read_raw_mesh,
    write_mesh,
    # geometry
    barycentric_vertex_areas,
    bounding_box,
    edge_lengths,
    face_areas,
    face_normals,
    inner_angles,
    signed_dihedral_angles,
    surface_area,
    vertex_normals,
    # topology
    boundary_loops,
    connected_components,
    genus,
    # fixture meshes
    cylinder,
    icosphere,
    plane_grid,
    surface_of_revolution,
    torus,
    uv_sphere,
    # plugins
    energy_block,
    energy_blocks,
    load_plugins,
    panel_type,
    panel_types,
    PanelType,
    make_panel_type,
    plugins,
    # deformation
    deform,
    # curvature field
    curvature,
    # curvature-domain processing
    process_curvature,
    curvature_targets,
    # images and image deformation
    ImageDeformation,
    deform_image,
    read_image,
    warp_image,
    write_image,
    # paneling
    panel,
    read_panel_design,
    # surface paths and selections
    SurfacePath,
    mesh_point_at_vertex,
    plane_section,
    select_faces,
    select_faces_in_box,
    select_faces_in_sphere,
    select_faces_inside_path,
    select_vertices,
    select_vertices_below_plane,
    select_vertices_in_box,
    select_vertices_in_sphere,
    shortest_surface_path,
    # solver options, energy blocks and minimization
    SolverOptions,
    Energy,
    make_energy,
    minimize,
    # derivative check of energy blocks (plugin authors)
    DerivativeCheckReport,
    check_derivatives,
    # sessions
    SESSION_FORMAT_VERSION,
    Session,
    load_session,
    # renders (PNG, need an X display: xvfb-run)
    render_histogram,
    render_mesh,
)

__all__ = [
    "Error", "Mesh",
    "find_mesh_defects", "inspect", "read_mesh", "read_raw_mesh", "write_mesh",
    "barycentric_vertex_areas", "bounding_box", "edge_lengths", "face_areas", "face_normals",
    "inner_angles", "signed_dihedral_angles", "surface_area", "vertex_normals",
    "boundary_loops", "connected_components", "genus",
    "cylinder", "icosphere", "plane_grid", "surface_of_revolution", "torus", "uv_sphere",
    "energy_block", "energy_blocks", "load_plugins", "panel_type", "panel_types", "plugins",
    "PanelType", "make_panel_type",
    "deform",
    "curvature",
    "process_curvature", "curvature_targets",
    "ImageDeformation", "deform_image", "read_image", "warp_image", "write_image",
    "panel", "read_panel_design",
    "SurfacePath", "mesh_point_at_vertex", "plane_section", "select_faces", "select_faces_in_box",
    "select_faces_in_sphere", "select_faces_inside_path", "select_vertices",
    "select_vertices_below_plane", "select_vertices_in_box", "select_vertices_in_sphere",
    "shortest_surface_path",
    "SolverOptions", "Energy", "make_energy", "minimize",
    "DerivativeCheckReport", "check_derivatives",
    "SESSION_FORMAT_VERSION", "Session", "load_session",
    "render_histogram", "render_mesh",
]

# Show the public names in reprs, help() and tracebacks (formwork.Mesh, not
# formwork._formwork.Mesh). Built-in functions may refuse the assignment; that only affects
# how they print.
for _name in __all__:
    try:
        setattr(globals()[_name], "__module__", __name__)
    except (AttributeError, TypeError):
        pass
del _name
