# SPDX-License-Identifier: MIT
# energy.area: target area of a face patch, thesis eq. (3.15).
formwork_add_plugin(energy_area SOURCES energy_area.cc)
