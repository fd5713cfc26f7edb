// SPDX-License-Identifier: MIT
// The "creases" and "mold_reuse" entries of a paneling design (thesis 4.4): crease edges named
// by layout vertices, a dihedral angle for detecting more, and the restrictions on mold reuse.
#include "paneling_features_design.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>

namespace formwork {
namespace {

using json_entry::Entry;

// Layout edges (smaller vertex first) of `layout`.
std::set<std::array<int, 2>> LayoutEdges(const PolygonLayout& layout) {
  std::set<std::array<int, 2>> edges;
  for (const auto& loop : layout.faces) {
    for (size_t k = 0; k < loop.size(); ++k) {
      const int a = loop[k], b = loop[(k + 1) % loop.size()];
      edges.insert({std::min(a, b), std::max(a, b)});
    }
  }
  return edges;
}

void ReadCreases(const Entry& entry, PanelingDesign* design) {
  entry.RequireObject({"edges", "detect_deg"});
  if (entry.Has("edges")) {
    const Entry edges = entry.Child("edges");
    if (!edges.value().is_array()) {
      edges.Fail(fmt::format("expected a list of layout edges [a, b], got {}", edges.value().dump()));
    }
    const std::set<std::array<int, 2>> layout_edges = LayoutEdges(design->layout);
    std::set<std::array<int, 2>> seen;
    for (size_t k = 0; k < edges.value().size(); ++k) {
      const Entry element = edges.Element(k);
      const std::vector<int> pair = element.Integers();
      if (pair.size() != 2) element.Fail(fmt::format("expected [a, b] (two layout vertex indices), got {}", element.value().dump()));
      const std::array<int, 2> edge{std::min(pair[0], pair[1]), std::max(pair[0], pair[1])};
      if (layout_edges.count(edge) == 0) {
        element.Fail(fmt::format("{}-{} is not an edge of the layout {}", pair[0], pair[1], design->layout.path));
      }
      if (!seen.insert(edge).second) element.Fail(fmt::format("{}-{} is listed twice", edge[0], edge[1]));
      design->creases.edges.push_back(edge);
    }
  }
  if (entry.Has("detect_deg")) {
    const Entry detect = entry.Child("detect_deg");
    const double degrees = detect.Number();
    if (!(degrees > 0 && degrees < 180)) detect.Fail(fmt::format("must be > 0 and < 180, got {}", degrees));
    design->creases.detect_angle = degrees * M_PI / 180.0;
  }
}

// The ids of a panel type list, each with a cost in the design's cost set.
std::vector<std::string> PanelTypeList(const Entry& entry, const PanelCostSet& costs) {
  if (!entry.value().is_array()) entry.Fail(fmt::format("expected a list of panel type ids, got {}", entry.value().dump()));
  if (entry.value().empty()) entry.Fail("the list is empty: allow at least one panel type");
  std::vector<std::string> ids;
  for (size_t k = 0; k < entry.value().size(); ++k) {
    const Entry element = entry.Element(k);
    const std::string id = element.String();
    if (id.empty()) element.Fail("a panel type id must not be empty");
    if (std::find(ids.begin(), ids.end(), id) != ids.end()) element.Fail(fmt::format("'{}' is listed twice", id));
    if (costs.types.count(id) == 0) {
      std::string names;
      for (const auto& [type, unused] : costs.types) names += (names.empty() ? "" : ", ") + type;
      element.Fail(fmt::format("the cost set '{}' has no entry for panel type '{}' (it has: {})", costs.name, id, names));
    }
    ids.push_back(id);
  }
  return ids;
}

// Zones from the layout file's OBJ groups: each face's zone is the group (`g` line) it follows,
// numbered in order of first appearance (faces before any `g` line: the unnamed group). The
// layout reader keeps every face's source line, which places it among the `g` lines.
std::vector<int> ZonesFromObjGroups(const Entry& entry, const PolygonLayout& layout) {
  std::ifstream stream(layout.path);
  if (!stream) entry.Fail(fmt::format("cannot read the layout {} for its groups", layout.path));
  std::vector<std::string> group_of_line(1, "");  // 1-based lines
  std::string line, group;
  bool any = false;
  while (std::getline(stream, line)) {
    std::istringstream tokens(line);
    std::string keyword;
    tokens >> keyword;
    if (keyword == "g") {
      std::string name, rest;
      tokens >> name;
      while (tokens >> rest) name += " " + rest;
      group = name;
      any = true;
    }
    group_of_line.push_back(group);
  }
  if (!any) entry.Fail(fmt::format("the layout {} has no OBJ groups ('g' lines)", layout.path));
  std::map<std::string, int> ids;
  std::vector<int> zones;
  for (size_t f = 0; f < layout.faces.size(); ++f) {
    const int source = f < layout.face_lines.size() ? layout.face_lines[f] : 0;
    if (source <= 0 || source >= static_cast<int>(group_of_line.size())) {
      entry.Fail(fmt::format("face {} of the layout {} has no known source line", f, layout.path));
    }
    const auto [it, inserted] = ids.emplace(group_of_line[source], static_cast<int>(ids.size()));
    zones.push_back(it->second);
  }
  return zones;
}

void ReadMoldReuse(const Entry& entry, PanelingDesign* design) {
  entry.RequireObject({"max_panels_per_mold", "zones", "segment_panel_types"});
  const int num_faces = static_cast<int>(design->layout.faces.size());
  MoldReuseSpec& spec = design->mold_reuse;
  if (entry.Has("max_panels_per_mold")) {
    const Entry limit = entry.Child("max_panels_per_mold");
    const int value = limit.Integer();
    if (value < 1) limit.Fail(fmt::format("must be >= 1, got {}", value));
    spec.max_panels_per_mold = value;
  }
  if (entry.Has("zones")) {
    const Entry zones = entry.Child("zones");
    if (zones.value().is_string()) {
      if (zones.String() != "obj_groups") {
        zones.Fail(fmt::format("expected a list of zone ids or \"obj_groups\", got \"{}\"", zones.String()));
      }
      const std::string extension = std::filesystem::path(design->layout.path).extension().string();
      if (extension != ".obj" && extension != ".OBJ") {
        zones.Fail(fmt::format("\"obj_groups\" needs an OBJ layout, got {}", design->layout.path));
      }
      spec.zones = ZonesFromObjGroups(zones, design->layout);
    } else {
      if (!zones.value().is_array()) {
        zones.Fail(fmt::format("expected a list of zone ids, one per layout face, or \"obj_groups\", got {}",
                               zones.value().dump()));
      }
      if (static_cast<int>(zones.value().size()) != num_faces) {
        zones.Fail(fmt::format("has {} entries, but the layout {} has {} faces (one zone id per face)",
                               zones.value().size(), design->layout.path, num_faces));
      }
      spec.zones = zones.Integers();
    }
  }
  if (entry.Has("segment_panel_types")) {
    const Entry rules = entry.Child("segment_panel_types");
    if (!rules.value().is_array()) {
      rules.Fail(fmt::format("expected a list of {{\"segments\": [...], \"panel_types\": [...]}}, got {}", rules.value().dump()));
    }
    spec.segment_panel_types.assign(num_faces, {});
    spec.segment_panel_types_entry.assign(num_faces, "");
    for (size_t r = 0; r < rules.value().size(); ++r) {
      const Entry rule = rules.Element(r);
      rule.RequireObject({"segments", "panel_types"});
      const Entry types_entry = rule.Child("panel_types");
      const std::vector<std::string> types = PanelTypeList(types_entry, design->costs);
      const Entry segments = rule.Child("segments");
      const std::vector<int> indices = segments.Integers();
      if (indices.empty()) segments.Fail("the list is empty");
      for (size_t k = 0; k < indices.size(); ++k) {
        const int s = indices[k];
        if (s < 0 || s >= num_faces) {
          segments.Element(k).Fail(fmt::format("segment {} is out of range (the layout {} has {} faces)", s, design->layout.path, num_faces));
        }
        if (!spec.segment_panel_types[s].empty()) {
          segments.Element(k).Fail(fmt::format("segment {} already has its panel types from {}", s, spec.segment_panel_types_entry[s]));
        }
        spec.segment_panel_types[s] = types;
        spec.segment_panel_types_entry[s] = types_entry.where();
      }
    }
  }
}

}  // namespace

void ReadDesignFeatures(const Entry& root, PanelingDesign* design) {
  if (root.Has("creases")) ReadCreases(root.Child("creases"), design);
  if (root.Has("mold_reuse")) ReadMoldReuse(root.Child("mold_reuse"), design);
}

}  // namespace formwork
