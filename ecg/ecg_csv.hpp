#pragma once
#include "ecg/ecg_record.hpp"

#include <filesystem>

namespace beatfield::ecg {

// Lead traces as CSV: a header `time_ms,<lead>,<lead>...` then one row per sample, values in mV.
// The sampling rate and start time come from the time column (uniform within 1e-6 relative, else
// an Error).
EcgRecord read_ecg_csv(const std::filesystem::path& file);
void write_ecg_csv(const std::filesystem::path& file, const EcgRecord& record);

} // namespace beatfield::ecg
