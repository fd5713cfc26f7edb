# SPDX-License-Identifier: MIT
# panel.paraboloid: paraboloid panels (elliptic or hyperbolic), thesis chapter 4.
formwork_add_plugin(panel_paraboloid SOURCES panel_paraboloid.cc)
