// SPDX-License-Identifier: MIT
// One (or more) Loop subdivision steps of a triangle mesh with OpenMesh's LoopT, for the
// 150k-vertex bunny of the handle-drag benchmark (BENCHMARKS.md, case 3): bunny00's 37.7k
// vertices become ~151k. Not a benchmark itself; bench/run_deformation_bench.sh calls it.
//
// usage: loop_subdivide IN.off OUT.off [steps = 1]
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Subdivider/Uniform/LoopT.hh>

#include <cstdio>
#include <cstdlib>

namespace {
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<>;
}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s IN.off OUT.off [steps]\n", argv[0]);
    return 2;
  }
  const int steps = argc > 3 ? std::atoi(argv[3]) : 1;
  TriMesh mesh;
  if (!OpenMesh::IO::read_mesh(mesh, argv[1])) {
    std::fprintf(stderr, "cannot read %s\n", argv[1]);
    return 1;
  }
  OpenMesh::Subdivider::Uniform::LoopT<TriMesh> loop;
  loop.attach(mesh);
  loop(static_cast<size_t>(steps));
  loop.detach();
  // Full precision: the drag's vertex selection by z must see the same coordinates here and
  // in the formwork and libigl runs.
  OpenMesh::IO::Options options;
  if (!OpenMesh::IO::write_mesh(mesh, argv[2], options, 17)) {
    std::fprintf(stderr, "cannot write %s\n", argv[2]);
    return 1;
  }
  std::printf("%zu vertices, %zu faces\n", mesh.n_vertices(), mesh.n_faces());
  return 0;
}
