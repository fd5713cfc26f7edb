# SPDX-License-Identifier: MIT
# panel.cubic: cubic height-field panels (custom molds), thesis chapter 4 and Appendix B.
formwork_add_plugin(panel_cubic SOURCES panel_cubic.cc)
