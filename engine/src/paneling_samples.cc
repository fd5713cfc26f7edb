// SPDX-License-Identifier: MIT
#include "formwork/paneling_samples.h"

#include <cmath>
#include <fstream>

#include <fmt/format.h>

#include "formwork/atomic_file.h"
#include "formwork/error.h"

namespace formwork {
namespace {

constexpr double kMillimetres = 1000.0;
constexpr double kDegrees = 180.0 / M_PI;

nlohmann::json Number(double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr); }

nlohmann::json SummaryJson(const SampleThresholdReport::Summary& summary, double unit) {
  return {{"source", summary.source},
          {"min", Number(summary.min * unit)},
          {"max", Number(summary.max * unit)},
          {"mean", Number(summary.mean * unit)}};
}

std::string Cell(double value, int digits) {
  if (std::isnan(value)) return "";
  if (std::isinf(value)) return "inf";
  return fmt::format("{:.{}f}", value, digits);
}

}  // namespace

nlohmann::json SampleThresholdsJson(const SampleThresholdReport& report) {
  const int samples = static_cast<int>(report.samples.size());
  return {{"divergence_mm", SummaryJson(report.divergence, kMillimetres)},
          {"kink_deg", SummaryJson(report.kink, kDegrees)},
          {"deviation_mm", SummaryJson(report.deviation, kMillimetres)},
          {"samples", samples},
          {"samples_met", report.samples_met},
          {"samples_met_pct", Number(samples > 0 ? 100.0 * report.samples_met / samples : 100.0)},
          {"viewpoints", report.num_viewpoints},
          {"visibility_seconds", Number(report.visibility_seconds)}};
}

void WritePanelingSamplesCsv(const SampleThresholdReport& report, const std::string& path) {
  WriteFileAtomically(path, [&](const std::string& temporary) {
    std::ofstream stream(temporary);
    if (!stream) throw Error(path, "cannot write the samples");
    stream << "sample,x,y,z,visibility,nearest_m,divergence_threshold_mm,kink_threshold_deg,deviation_threshold_mm,"
              "divergence_mm,kink_deg,deviation_mm,met\n";
    for (size_t l = 0; l < report.samples.size(); ++l) {
      const SampleOutcome& s = report.samples[l];
      const bool has_visibility = s.visibility >= 0;
      stream << l << ',' << Cell(s.position.x(), 6) << ',' << Cell(s.position.y(), 6) << ','
             << Cell(s.position.z(), 6) << ',' << (has_visibility ? Cell(s.visibility, 6) : "") << ','
             << (has_visibility ? Cell(s.nearest, 4) : "") << ',' << Cell(s.divergence_threshold * kMillimetres, 4)
             << ',' << Cell(s.kink_threshold * kDegrees, 4) << ',' << Cell(s.deviation_threshold * kMillimetres, 4)
             << ',' << Cell(s.divergence * kMillimetres, 4) << ',' << Cell(s.kink * kDegrees, 4) << ','
             << Cell(s.deviation * kMillimetres, 4) << ',' << (s.met ? 1 : 0) << '\n';
    }
    if (!stream) throw Error(path, "writing the samples failed");
  });
}

}  // namespace formwork
