// SPDX-License-Identifier: MIT
// The per-sample part of a paneling report: the thresholds the curve-network samples were held
// to (thesis 4.4, adaptive thresholds) summarized for report.json, and every sample as a row
// of samples.csv in the output folder.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "formwork/paneling.h"

namespace formwork {

/// {"divergence_mm": {source, min, max, mean}, "kink_deg": {...}, "deviation_mm": {...},
/// "samples": L, "samples_met": n, "samples_met_pct": p, "viewpoints": V,
/// "visibility_seconds": s}. Infinite values (no deviation limit) are written as null.
nlohmann::json SampleThresholdsJson(const SampleThresholdReport& report);

/// Writes the samples as CSV (header `sample,x,y,z,visibility,nearest_m,divergence_threshold_mm,
/// kink_threshold_deg,deviation_threshold_mm,divergence_mm,kink_deg,deviation_mm,met`; sample
/// index = the order adaptive_thresholds lists use; visibility and nearest_m empty when not
/// computed, nearest_m "inf" for unseen samples, deviation_threshold_mm "inf" without a limit)
/// to `path` atomically, replacing an existing file. Throws formwork::Error naming `path`.
void WritePanelingSamplesCsv(const SampleThresholdReport& report, const std::string& path);

}  // namespace formwork
