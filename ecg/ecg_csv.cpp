#include "ecg/ecg_csv.hpp"

#include "core/error.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace beatfield::ecg {

EcgRecord read_ecg_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw FileError(file, "cannot be opened for reading");
  std::string line;
  if (!std::getline(in, line)) throw FileError(file, "empty file");
  std::vector<std::string> header;
  {
    std::istringstream h(line);
    for (std::string cell; std::getline(h, cell, ',');) {
      while (!cell.empty() && std::isspace(static_cast<unsigned char>(cell.back())))
        cell.pop_back();
      header.push_back(cell);
    }
  }
  if (header.size() < 2 || (header[0] != "time_ms" && header[0] != "t_ms"))
    throw FileError(file, "the first column must be time_ms, followed by one column per lead");
  EcgRecord r;
  r.source = file.string();
  r.leads.assign(header.begin() + 1, header.end());
  std::vector<double> t, values;
  for (int row = 2; std::getline(in, line); ++row) {
    if (line.find_first_not_of(" \r\t") == std::string::npos) continue;
    std::istringstream s(line);
    std::string cell;
    size_t col = 0;
    for (; std::getline(s, cell, ','); ++col) {
      char* end;
      const double v = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str())
        throw FileError(file, "row " + std::to_string(row) + ": '" + cell + "' is not a number");
      (col == 0 ? t : values).push_back(v);
    }
    if (col != header.size())
      throw FileError(file, "row " + std::to_string(row) + " has " + std::to_string(col) +
                                " columns; the header has " + std::to_string(header.size()));
  }
  if (t.size() < 2) throw FileError(file, "needs at least two samples");
  const double dt = (t.back() - t.front()) / (t.size() - 1);
  for (size_t k = 1; k < t.size(); ++k)
    if (std::abs(t[k] - t[k - 1] - dt) > 1e-6 * std::abs(dt) + 1e-9)
      throw FileError(file, "time column is not uniform at row " + std::to_string(k + 2));
  if (!(dt > 0)) throw FileError(file, "time must increase");
  r.fs_hz = 1000.0 / dt;
  r.t0_ms = t.front();
  r.mV = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      values.data(), static_cast<Eigen::Index>(t.size()),
      static_cast<Eigen::Index>(r.leads.size()));
  return r;
}

void write_ecg_csv(const std::filesystem::path& file, const EcgRecord& r) {
  std::ofstream out(file);
  out << "time_ms";
  for (const auto& l : r.leads) out << "," << l;
  out << "\n";
  char buf[64];
  for (int k = 0; k < r.num_samples(); ++k) {
    std::snprintf(buf, sizeof buf, "%.6g", r.t0_ms + 1000.0 * k / r.fs_hz);
    out << buf;
    for (int s = 0; s < r.mV.cols(); ++s) {
      std::snprintf(buf, sizeof buf, ",%.9g", r.mV(k, s));
      out << buf;
    }
    out << "\n";
  }
  if (!out) throw FileError(file, "cannot be written");
}

} // namespace beatfield::ecg
