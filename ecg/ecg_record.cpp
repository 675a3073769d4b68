#include "ecg/ecg_record.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cctype>

namespace beatfield::ecg {

std::optional<std::string> normalise_lead_name(const std::string& raw) {
  std::string s;
  for (char c : raw)
    if (!std::isspace(static_cast<unsigned char>(c)) && c != '-' && c != '_')
      s += static_cast<char>(std::toupper(c));
  if (s.rfind("LEAD", 0) == 0) s = s.substr(4);
  if (s.rfind("D", 0) == 0 && (s == "DI" || s == "DII" || s == "DIII"))
    s = s.substr(1); // European DI, DII, DIII
  static const std::pair<const char*, const char*> names[] = {
      {"I", "I"},     {"II", "II"}, {"III", "III"}, {"AVR", "aVR"}, {"AVL", "aVL"},
      {"AVF", "aVF"}, {"V1", "V1"}, {"V2", "V2"},   {"V3", "V3"},   {"V4", "V4"},
      {"V5", "V5"},   {"V6", "V6"}, {"1", "I"},     {"2", "II"},    {"3", "III"}};
  for (const auto& [from, to] : names)
    if (s == from) return std::string(to);
  return std::nullopt;
}

int EcgRecord::lead_index(const std::string& name) const {
  const auto want = normalise_lead_name(name);
  for (size_t i = 0; i < leads.size(); ++i)
    if (normalise_lead_name(leads[i]) == want || leads[i] == name) return static_cast<int>(i);
  return -1;
}

EcgRecord EcgRecord::twelve_leads() const {
  EcgRecord r;
  r.fs_hz = fs_hz;
  r.t0_ms = t0_ms;
  r.source = source;
  r.mV.resize(num_samples(), 12);
  for (int k = 0; k < 12; ++k) {
    const int i = lead_index(kTwelveLeads[k]);
    if (i < 0) throw Error(source + ": lead " + kTwelveLeads[k] + " is missing");
    r.mV.col(k) = mV.col(i);
    r.leads.push_back(kTwelveLeads[k]);
  }
  return r;
}

} // namespace beatfield::ecg
