// SPDX-License-Identifier: MIT
// The energy a deformation setup assigns to given positions: F = sum r^2 of every term Deform
// minimizes (the preservation energies and the constraints, measured against the reference).
// It puts another method's result on formwork's scale, so the handle-drag benchmark can compare
// at equal quality: libigl's ARAP result (bench/peer_igl_arap.py writes it) against the
// Gauss-Newton iterates, both with the same hard handle and fixed vertices. Not a benchmark
// itself; BENCHMARKS.md quotes its output.
//
// usage: deformation_energy_at REFERENCE.off CONSTRAINTS.json DEFORMED.off
//   (DEFORMED has REFERENCE's faces, e.g. written by the peer with the same vertex order)
#include <cmath>
#include <cstdio>
#include <exception>

#include "formwork/deformation.h"
#include "formwork/deformation_setup.h"
#include "formwork/mesh_io.h"
#include "formwork/plugin_loader.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s REFERENCE.off CONSTRAINTS.json DEFORMED.off\n", argv[0]);
    return 2;
  }
  try {
    const formwork::Mesh reference = formwork::ReadMesh(argv[1]);
    const formwork::Mesh deformed = formwork::ReadMesh(argv[3]);
    if (deformed.num_vertices() != reference.num_vertices() ||
        deformed.num_faces() != reference.num_faces()) {
      std::fprintf(stderr, "%s: %d vertices and %d faces, the reference has %d and %d\n", argv[3],
                   deformed.num_vertices(), deformed.num_faces(), reference.num_vertices(),
                   reference.num_faces());
      return 1;
    }
    const formwork::DeformationSetup setup = formwork::ReadDeformationSetup(argv[2], reference);
    const formwork::FaceEnergies energies = formwork::DeformationFaceEnergies(
        reference, setup, deformed.positions(), formwork::GlobalPluginRegistry());
    double total = 0.0;
    for (size_t t = 0; t < energies.terms.size(); ++t) {
      const double term = energies.values.col(static_cast<Eigen::Index>(t)).sum();
      total += term;
      std::printf("%s %.9g\n", energies.terms[t].c_str(), term);
    }
    std::printf("F %.9g\n", total);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s\n", error.what());
    return 1;
  }
  return 0;
}
