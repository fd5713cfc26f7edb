// SPDX-License-Identifier: MIT
// `formwork info MESH [--json]`: size, topology, bounding box and defects of a mesh file.
#include <iostream>
#include <memory>

#include "commands.h"
#include "formwork/mesh_info.h"

namespace formwork::cli {

Runner AddInfoCommand(CLI::App& app) {
  struct Options {
    std::string mesh;
    bool json = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = app.add_subcommand(
      "info", "Report vertices, faces, edges, genus, boundary loops, bounding box and defects "
              "(zero-area and duplicate faces, non-manifold edges, isolated vertices). Exits 3 "
              "if the mesh has defects.");
  command->add_option("mesh", options->mesh, "Mesh file (.off, .obj, .ply, .stl)")->required();
  command->add_flag("--json", options->json, "Print one JSON object on stdout");
  return [options]() {
    const MeshInfo info = InspectMeshFile(options->mesh);
    if (options->json) {
      std::cout << info.ToJson().dump(2) << "\n";
    } else {
      std::cout << info.ToText();
    }
    for (const std::string& message : info.defect_messages) {
      std::cerr << "formwork info: " << message << "\n";
    }
    return info.defect_messages.empty() ? kExitOk : kExitDefects;
  };
}

}  // namespace formwork::cli
