// SPDX-License-Identifier: MIT
// "reference": {"cage": ...} and "layout": {"subdivision_level": ...} of a design file.
#include "paneling_design_subdivision.h"

#include <fmt/format.h>

#include "formwork/error.h"
#include "formwork/mesh_io.h"
#include "formwork/subdivision_surface.h"

namespace formwork {

namespace fs = std::filesystem;
using json_entry::Entry;

namespace {

// Levels beyond these make meshes of millions of triangles from cages of a few hundred faces.
constexpr int kMinReferenceLevel = 1, kMaxReferenceLevel = 6;
constexpr int kMaxLayoutLevel = 6;

std::string Resolve(const Entry& entry, const fs::path& base) {
  const std::string value = entry.String();
  if (value.empty()) entry.Fail("the path is empty");
  const fs::path path(value);
  return (path.is_absolute() || base.empty() ? path : base / path).lexically_normal().string();
}

int IntegerIn(const Entry& entry, int lo, int hi) {
  const int value = entry.Integer();
  if (value < lo || value > hi) entry.Fail(fmt::format("must be in [{}, {}], got {}", lo, hi, value));
  return value;
}

double Sharpness(const Entry& entry) {
  const double value = entry.Number();
  if (!std::isfinite(value) || value < 0) entry.Fail(fmt::format("must be finite and >= 0, got {}", value));
  return value;
}

int CageVertex(const Entry& entry, int num_vertices) {
  const int value = entry.Integer();
  if (value < 0 || value >= num_vertices) {
    entry.Fail(fmt::format("vertex {} is out of range (the cage has {} vertices, numbered from 0)", value, num_vertices));
  }
  return value;
}

std::shared_ptr<const SubdivisionSurface> ReadCage(const Entry& reference, const fs::path& base, double scale) {
  reference.RequireObject({"cage", "scheme", "level", "creases", "corners"});
  SubdivisionScheme scheme = SubdivisionScheme::kCatmullClark;
  if (reference.Has("scheme")) {
    const Entry entry = reference.Child("scheme");
    const std::string name = entry.String();
    if (name == "loop") {
      scheme = SubdivisionScheme::kLoop;
    } else if (name != "catmull-clark") {
      entry.Fail(fmt::format("expected \"catmull-clark\" or \"loop\", got \"{}\"", name));
    }
  }
  SubdivisionSurface::Options options;
  if (reference.Has("level")) {
    options.tessellation_level = IntegerIn(reference.Child("level"), kMinReferenceLevel, kMaxReferenceLevel);
  }
  const Entry cage_entry = reference.Child("cage");
  const std::string cage_path = Resolve(cage_entry, base);
  const PolygonLayout polygons = cage_entry.Select([&] { return ReadPolygonLayout(cage_path); });
  SubdivisionCage cage;
  cage.path = cage_path;
  cage.positions = polygons.positions * scale;
  cage.faces = polygons.faces;
  const int num_vertices = static_cast<int>(cage.positions.rows());
  if (reference.Has("creases")) {
    const Entry creases = reference.Child("creases");
    if (!creases.value().is_array()) creases.Fail("expected a list of {\"edge\": [a, b], \"sharpness\": s}");
    for (size_t k = 0; k < creases.value().size(); ++k) {
      const Entry crease = creases.Element(k);
      crease.RequireObject({"edge", "sharpness"});
      const Entry edge = crease.Child("edge");
      if (!edge.value().is_array() || edge.value().size() != 2) edge.Fail("expected [a, b], two cage vertices");
      cage.creases.push_back({CageVertex(edge.Element(0), num_vertices), CageVertex(edge.Element(1), num_vertices),
                              Sharpness(crease.Child("sharpness"))});
    }
  }
  if (reference.Has("corners")) {
    const Entry corners = reference.Child("corners");
    if (!corners.value().is_array()) corners.Fail("expected a list of {\"vertex\": v, \"sharpness\": s}");
    for (size_t k = 0; k < corners.value().size(); ++k) {
      const Entry corner = corners.Element(k);
      corner.RequireObject({"vertex", "sharpness"});
      cage.corners.push_back({CageVertex(corner.Child("vertex"), num_vertices), Sharpness(corner.Child("sharpness"))});
    }
  }
  // The cage's topology problems (non-manifold, loop on polygons, creases off the cage) name the
  // cage file, under the entry that named it.
  return cage_entry.Select([&] { return std::make_shared<const SubdivisionSurface>(std::move(cage), scheme, options); });
}

}  // namespace

void ReadSubdivisionReference(const Entry& reference, const Entry& layout, const fs::path& base, double scale,
                              PanelingDesign* design) {
  if (reference.value().is_object()) {
    design->limit_surface = ReadCage(reference, base, scale);
    design->reference = design->limit_surface->tessellation().mesh;
  } else {
    const std::string path = Resolve(reference, base);
    design->reference = reference.Select([&] { return ReadMesh(path); });
    design->reference.SetPositions(design->reference.positions() * scale);
  }
  if (layout.value().is_object()) {
    layout.RequireObject({"subdivision_level"});
    const Entry level = layout.Child("subdivision_level");
    if (!design->limit_surface) {
      level.Fail("a layout refined from the cage needs a subdivision reference (\"reference\": {\"cage\": ...})");
    }
    const int refinement = IntegerIn(level, 0, kMaxLayoutLevel);
    design->layout = level.Select([&] { return design->limit_surface->RefinedCage(refinement); });
  } else {
    const std::string path = Resolve(layout, base);
    design->layout = layout.Select([&] { return ReadPolygonLayout(path); });
    design->layout.positions *= scale;
  }
}

}  // namespace formwork
