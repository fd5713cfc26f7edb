# SPDX-License-Identifier: MIT
# panel.torus: toroidal panels, thesis chapter 4 and Appendix B.1.
formwork_add_plugin(panel_torus SOURCES panel_torus.cc)
