#pragma once
#include "ecg/ecg_record.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace beatfield::ecg {

struct PlotTrace {
  const EcgRecord* record; // 12 leads; the traces share one time axis (each from its t0_ms)
  std::string label;
};

// 12-lead figure in the clinical layout (columns I-III, aVR-aVF, V1-V3, V4-V6) on ECG paper
// (25 mm/s, 10 mm/mV, 1 mm and 5 mm grid), traces overlaid in distinct colours, optional per-lead
// note (e.g. "r = 0.93"). PNG via OpenCV.
void plot_twelve_leads(const std::filesystem::path& png, const std::vector<PlotTrace>& traces,
                       const std::string& title, const std::vector<std::string>& lead_notes = {});

} // namespace beatfield::ecg
