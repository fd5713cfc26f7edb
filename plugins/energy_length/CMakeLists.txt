# SPDX-License-Identifier: MIT
# energy.length: target length of a surface path, thesis eq. (3.16).
formwork_add_plugin(energy_length SOURCES energy_length.cc)
