# SPDX-License-Identifier: MIT
# energy.areal: area preservation, thesis eqs. (3.8) and (3.10).
formwork_add_plugin(energy_areal SOURCES energy_areal.cc areal_cost.cc)
