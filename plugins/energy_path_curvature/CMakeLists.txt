# SPDX-License-Identifier: MIT
# energy.path_curvature: curvature of a surface path itself (thesis Sec. 3.5, fandisk Fig. 3.13).
formwork_add_plugin(energy_path_curvature SOURCES energy_path_curvature.cc)
