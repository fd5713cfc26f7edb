# SPDX-License-Identifier: MIT
# energy.position: soft position constraints, thesis eq. (3.19).
formwork_add_plugin(energy_position SOURCES energy_position.cc)
