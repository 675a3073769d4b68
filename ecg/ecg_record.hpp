#pragma once
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace beatfield::ecg {

// The 12 standard leads in the order used throughout (Einthoven, Goldberger, Wilson).
inline const std::array<std::string, 12> kTwelveLeads = {"I",  "II", "III", "aVR", "aVL", "aVF",
                                                         "V1", "V2", "V3",  "V4",  "V5",  "V6"};

// Multi-lead ECG: samples x leads in mV at a uniform rate.
struct EcgRecord {
  double fs_hz = 1000;
  double t0_ms = 0; // time of the first sample
  std::vector<std::string> leads;
  Eigen::MatrixXd mV; // rows: samples, cols: leads
  std::string source;

  int num_samples() const { return static_cast<int>(mV.rows()); }
  double duration_s() const { return num_samples() / fs_hz; }
  // Column of a lead (names are normalised first), or -1.
  int lead_index(const std::string& name) const;
  // The 12 standard leads in kTwelveLeads order; throws Error naming `source` when one is missing.
  EcgRecord twelve_leads() const;
};

// Canonical lead name ("i", "DI", "lead I" -> "I"; "AVR" -> "aVR"; "v1" -> "V1"), or nullopt for
// names that are not among the 12 leads (Frank leads, rhythm strips ...).
std::optional<std::string> normalise_lead_name(const std::string& name);

} // namespace beatfield::ecg
