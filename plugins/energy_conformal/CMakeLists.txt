# SPDX-License-Identifier: MIT
# energy.conformal: conformal (MIPS) energy in three forms, thesis eqs. (3.21), (3.9) and (3.11).
formwork_add_plugin(energy_conformal SOURCES energy_conformal.cc reference_triangle.cc
                    deformed_triangle.cc incircle_cost.cc cotangent_cost.cc angle_cost.cc)
