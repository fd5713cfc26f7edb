# SPDX-License-Identifier: MIT
# panel.plane: planar panels (flat glass, no mold), thesis chapter 4.
formwork_add_plugin(panel_plane SOURCES panel_plane.cc)
