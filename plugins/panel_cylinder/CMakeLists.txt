# SPDX-License-Identifier: MIT
# panel.cylinder: cylindrical panels (single-curved, bent glass), thesis chapter 4.
formwork_add_plugin(panel_cylinder SOURCES panel_cylinder.cc)
