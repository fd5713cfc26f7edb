# SPDX-License-Identifier: MIT
# energy.curvature: principal-curvature preservation, thesis eq. (3.12) with the tensor (3.13).
formwork_add_plugin(energy_curvature SOURCES energy_curvature.cc)
