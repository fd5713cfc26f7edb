// SPDX-License-Identifier: MIT
// The design file of paneling (docs/paneling.md) and the shipped cost sets
// (resources/cost_sets/*.json). Every check names the file and the entry, through
// json_entry::Entry, so the CLI can print one line and stop.
#include "formwork/paneling_design.h"

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>

#include <fmt/format.h>

#include "formwork/error.h"
#include "formwork/mesh_io.h"
#include "adaptive_thresholds_json.h"
#include "json_entry.h"
#include "paneling_design_subdivision.h"
#include "paneling_features_design.h"

namespace formwork {

namespace fs = std::filesystem;
using json_entry::Entry;
using json_entry::Json;

namespace {

constexpr double kDegree = M_PI / 180.0;

// The five panel types of the thesis (4.2), the default of "panel_types".
const std::vector<std::string> kDefaultPanelTypes = {"panel.plane", "panel.cylinder",
                                                     "panel.paraboloid", "panel.torus",
                                                     "panel.cubic"};

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& name : names) out += (out.empty() ? "" : ", ") + name;
  return out.empty() ? "none" : out;
}

// Folders that may hold cost_sets/, most specific first. FORMWORK_RESOURCE_DIR, when set,
// is the only one: an explicit override should not silently fall back to another copy.
std::vector<fs::path> ResourceDirectoryCandidates() {
  if (const char* value = std::getenv("FORMWORK_RESOURCE_DIR"); value && *value) {
    return {fs::path(value)};
  }
  std::vector<fs::path> candidates;
  // Installed: <prefix>/lib/libformwork_engine.so and <prefix>/share/formwork/cost_sets.
  // The engine library's own location, as DefaultPluginDirectories does, so the CLI, the
  // Python module and the GUI all find the same files.
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&ShippedCostSetNames), &info) && info.dli_fname) {
    std::error_code error;
    fs::path library = fs::canonical(fs::path(info.dli_fname), error);
    if (error) library = fs::path(info.dli_fname);
    candidates.push_back(library.parent_path().parent_path() / "share" / "formwork");
  }
#ifdef FORMWORK_SOURCE_RESOURCE_DIR
  // The build tree: the source tree's resources/.
  candidates.push_back(fs::path(FORMWORK_SOURCE_RESOURCE_DIR));
#endif
  return candidates;
}

// The folder of the shipped cost sets; throws formwork::Error listing where it looked.
fs::path CostSetDirectory() {
  std::string looked;
  for (const fs::path& candidate : ResourceDirectoryCandidates()) {
    const fs::path folder = candidate / "cost_sets";
    std::error_code error;
    if (fs::is_directory(folder, error)) return folder;
    looked += (looked.empty() ? "" : ", ") + folder.string();
  }
  throw Error("cost sets", fmt::format("no cost set folder found (looked in {}; set "
                                       "FORMWORK_RESOURCE_DIR to a folder holding cost_sets/)",
                                       looked.empty() ? "nothing" : looked));
}

double FiniteNumber(const Entry& entry) {
  const double value = entry.Number();
  if (!std::isfinite(value)) entry.Fail(fmt::format("must be finite, got {}", value));
  return value;
}

double GreaterThanZero(const Entry& entry) {
  const double value = FiniteNumber(entry);
  if (!(value > 0)) entry.Fail(fmt::format("must be > 0, got {}", value));
  return value;
}

double AtLeastZero(const Entry& entry) {
  const double value = FiniteNumber(entry);
  if (!(value >= 0)) entry.Fail(fmt::format("must be >= 0, got {}", value));
  return value;
}

int CountAtLeastZero(const Entry& entry) {
  const int value = entry.Integer();
  if (value < 0) entry.Fail(fmt::format("must be >= 0, got {}", value));
  return value;
}

// {"mold": 10, "panel": 1.5, "per": "m2", "assumptions": "..."}
PanelCost ParseCost(const Entry& entry) {
  entry.RequireObject({"mold", "panel", "per", "assumptions"});
  PanelCost cost;
  cost.mold = AtLeastZero(entry.Child("mold"));
  cost.panel = AtLeastZero(entry.Child("panel"));
  if (entry.Has("per")) {
    const Entry per = entry.Child("per");
    const std::string unit = per.String();
    if (unit != "panel" && unit != "m2") {
      per.Fail(fmt::format("expected \"panel\" or \"m2\", got \"{}\"", unit));
    }
    cost.panel_per_square_metre = unit == "m2";
  }
  if (entry.Has("assumptions")) entry.Child("assumptions").String();
  return cost;
}

// {"panel.plane": {...}, "panel.cylinder": {...}, ...}
std::map<std::string, PanelCost> ParseCostTypes(const Entry& entry) {
  if (!entry.value().is_object()) {
    entry.Fail(fmt::format("expected an object of panel type ids, got {}", entry.value().dump()));
  }
  if (entry.value().empty()) entry.Fail("the cost set has no panel types");
  std::map<std::string, PanelCost> types;
  for (const auto& [type, unused] : entry.value().items()) {
    if (type.empty()) entry.Fail("a panel type id must not be empty");
    types[type] = ParseCost(entry.Child(type));
  }
  return types;
}

std::string CostSetTypeNames(const PanelCostSet& set) {
  std::vector<std::string> names;
  for (const auto& [type, unused] : set.types) names.push_back(type);
  return JoinNames(names);
}

std::string ResolvePath(const Entry& entry, const fs::path& base) {
  const std::string value = entry.String();
  if (value.empty()) entry.Fail("the path is empty");
  const fs::path path(value);
  return (path.is_absolute() || base.empty() ? path : base / path).lexically_normal().string();
}

PanelingDesign DesignFromJson(const Json& json, const std::string& path) {
  const Entry root(json, path, "");
  root.RequireObject({"description", "reference", "layout", "units", "thresholds", "panel_types",
                      "costs", "weights", "samples_per_edge", "iterations", "schedule",
                      "continuous_iterations", "adaptive_thresholds", "creases", "mold_reuse"});
  PanelingDesign design;
  design.path = path;
  if (root.Has("description")) root.Child("description").String();

  double scale = 1.0;  // model units to metres
  if (root.Has("units")) {
    const Entry units = root.Child("units");
    const std::string name = units.String();
    if (name == "mm") {
      scale = 0.001;
    } else if (name != "m") {
      units.Fail(fmt::format("expected \"m\" or \"mm\", got \"{}\"", name));
    }
  }

  // Checked before the meshes are read, so a typo in a number is reported at once.
  if (root.Has("thresholds")) {
    const Entry thresholds = root.Child("thresholds");
    thresholds.RequireObject({"divergence_mm", "kink_deg"});
    if (thresholds.Has("divergence_mm")) {
      design.thresholds.divergence = 0.001 * GreaterThanZero(thresholds.Child("divergence_mm"));
    }
    if (thresholds.Has("kink_deg")) {
      const Entry kink = thresholds.Child("kink_deg");
      const double degrees = GreaterThanZero(kink);
      if (!(degrees < 180)) kink.Fail(fmt::format("must be < 180, got {}", degrees));
      design.thresholds.kink = degrees * kDegree;
    }
  }

  design.panel_types = kDefaultPanelTypes;
  if (root.Has("panel_types")) {
    const Entry types = root.Child("panel_types");
    if (!types.value().is_array()) {
      types.Fail(fmt::format("expected a list of panel type ids, got {}", types.value().dump()));
    }
    if (types.value().empty()) types.Fail("the list is empty: allow at least one panel type");
    design.panel_types.clear();
    std::set<std::string> seen;
    for (size_t k = 0; k < types.value().size(); ++k) {
      const Entry element = types.Element(k);
      const std::string id = element.String();
      if (id.empty()) element.Fail("a panel type id must not be empty");
      if (!seen.insert(id).second) element.Fail(fmt::format("'{}' is listed twice", id));
      design.panel_types.push_back(id);
    }
  }

  if (root.Has("costs")) {
    const Entry costs = root.Child("costs");
    if (costs.value().is_string()) {
      const std::string name = costs.String();
      const std::vector<std::string> names = ShippedCostSetNames();
      if (std::find(names.begin(), names.end(), name) == names.end()) {
        costs.Fail(fmt::format("unknown cost set '{}' (shipped: {})", name, JoinNames(names)));
      }
      design.costs = costs.Select([&] { return ShippedCostSet(name); });
    } else if (costs.value().is_object()) {
      design.costs.name = "inline";
      design.costs.types = ParseCostTypes(costs);
    } else {
      costs.Fail(fmt::format("expected the name of a shipped cost set or an object of costs per "
                             "panel type, got {}", costs.value().dump()));
    }
  } else {
    design.costs = root.Select([&] { return ShippedCostSet("glass"); });
  }
  for (const std::string& type : design.panel_types) {
    if (design.costs.types.count(type) == 0) {
      const std::string where = root.Has("costs") ? "costs" : "panel_types";
      Entry(root.Has(where) ? json.at(where) : json, path, where)
          .Fail(fmt::format("the cost set '{}' has no entry for panel type '{}' (it has: {})",
                            design.costs.name, type, CostSetTypeNames(design.costs)));
    }
  }

  if (root.Has("weights")) {
    const Entry weights = root.Child("weights");
    weights.RequireObject({"fit", "div", "kink", "fair", "cen"});
    // E_fit alone ties the network to F: 0 would leave it free to drift (Fig. 4.4 spans 1e-4 to 1e3).
    if (weights.Has("fit")) design.weights.fit = GreaterThanZero(weights.Child("fit"));
    if (weights.Has("div")) design.weights.div = AtLeastZero(weights.Child("div"));
    if (weights.Has("kink")) design.weights.kink = AtLeastZero(weights.Child("kink"));
    if (weights.Has("fair")) design.weights.fair = AtLeastZero(weights.Child("fair"));
    if (weights.Has("cen")) design.weights.cen = AtLeastZero(weights.Child("cen"));
  }
  if (root.Has("samples_per_edge")) {
    design.samples_per_edge = CountAtLeastZero(root.Child("samples_per_edge"));
  }
  if (root.Has("iterations")) design.iterations = CountAtLeastZero(root.Child("iterations"));
  if (root.Has("continuous_iterations")) {
    design.continuous_iterations = CountAtLeastZero(root.Child("continuous_iterations"));
  }
  if (root.Has("schedule")) {
    const Entry schedule = root.Child("schedule");
    schedule.RequireObject({"divergence_start_offset_mm", "kink_start_offset_deg"});
    if (schedule.Has("divergence_start_offset_mm")) {
      design.divergence_start_offset = 0.001 * AtLeastZero(schedule.Child("divergence_start_offset_mm"));
    }
    if (schedule.Has("kink_start_offset_deg")) {
      design.kink_start_offset = kDegree * AtLeastZero(schedule.Child("kink_start_offset_deg"));
    }
  }

  const fs::path base = path.empty() ? fs::path() : fs::path(path).parent_path();
  const Entry reference = root.Child("reference");
  const Entry layout = root.Child("layout");
  const bool subdivision = reference.value().is_object() || layout.value().is_object();
  if (subdivision) {
    // A subdivision cage and/or a layout refined from it, read in metres
    // (paneling_design_subdivision.cc).
    ReadSubdivisionReference(reference, layout, base, scale, &design);
  } else {
    const std::string reference_path = ResolvePath(reference, base);
    const std::string layout_path = ResolvePath(layout, base);
    design.reference = reference.Select([&] { return ReadMesh(reference_path); });
    design.layout = layout.Select([&] { return ReadPolygonLayout(layout_path); });
  }
  if (root.Has("adaptive_thresholds")) {
    design.adaptive = ParseAdaptiveThresholds(root.Child("adaptive_thresholds"), path, base, scale,
                                              design.reference.num_vertices());
  }
  if (scale != 1.0 && !subdivision) {
    design.reference.SetPositions(design.reference.positions() * scale);
    design.layout.positions *= scale;
  }
  ReadDesignFeatures(root, &design);
  return design;
}

}  // namespace

double PanelCostSet::PanelCostOf(const std::string& type, double area) const {
  const auto found = types.find(type);
  if (found == types.end()) {
    throw Error(fmt::format("cost set '{}'", name),
                fmt::format("no entry for panel type '{}' (it has: {})", type, CostSetTypeNames(*this)));
  }
  return found->second.panel_per_square_metre ? found->second.panel * area : found->second.panel;
}

std::vector<std::string> ShippedCostSetNames() {
  std::vector<std::string> names;
  fs::path folder;
  try {
    folder = CostSetDirectory();
  } catch (const Error&) {
    return names;
  }
  std::error_code error;
  for (fs::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
    if (it->path().extension() == ".json") names.push_back(it->path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

PanelCostSet ShippedCostSet(const std::string& name) {
  const fs::path folder = CostSetDirectory();
  const std::vector<std::string> names = ShippedCostSetNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    throw Error(folder.string(),
                fmt::format("no shipped cost set '{}' (known: {})", name, JoinNames(names)));
  }
  const std::string file = (folder / (name + ".json")).string();
  const Json json = json_entry::ReadJsonFile(file, "cost set file");
  const Entry root(json, file, "");
  root.RequireObject({"name", "assumptions", "types"});
  if (root.Has("name") && root.Child("name").String() != name) {
    root.Child("name").Fail(fmt::format("is '{}' but the file is {}.json", root.Child("name").String(), name));
  }
  root.Child("assumptions").String();
  PanelCostSet set;
  set.name = name;
  set.types = ParseCostTypes(root.Child("types"));
  return set;
}

PanelingDesign ReadPanelingDesign(const std::string& path) {
  const Json json = json_entry::ReadJsonFile(path, "design file");
  return DesignFromJson(json, path);
}

PanelingDesign PanelingDesignFromJsonText(const std::string& json_text, const std::string& path) {
  return DesignFromJson(json_entry::ParseJsonText(json_text, path, "the design is empty"), path);
}

}  // namespace formwork
