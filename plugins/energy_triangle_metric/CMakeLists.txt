# SPDX-License-Identifier: MIT
# energy.triangle_metric: per-triangle angle and area targets (thesis Sec. 3.3.2, Figs. 3.5, 3.18).
formwork_add_plugin(energy_triangle_metric SOURCES energy_triangle_metric.cc)
