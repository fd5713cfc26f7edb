# SPDX-License-Identifier: MIT
# energy.normal_curvature: normal curvature of the surface along a path, thesis eqs. (3.17), (3.18).
formwork_add_plugin(energy_normal_curvature SOURCES energy_normal_curvature.cc)
