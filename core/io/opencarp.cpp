#include "core/io/opencarp.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

namespace beatfield::io {
namespace {

std::ifstream open(const std::filesystem::path& f) {
  std::ifstream in(f);
  if (!in) throw FileError(f, "cannot be opened for reading");
  return in;
}

// The entry count on the first line, refused when the file is too short to hold that many.
long long read_count(std::istream& in, const std::filesystem::path& f, int min_bytes_per_entry) {
  long long n;
  if (!(in >> n) || n < 0) throw FileError(f, "first line must hold the entry count");
  const auto size = static_cast<long long>(std::filesystem::file_size(f));
  if (n > size / min_bytes_per_entry)
    throw FileError(f, "truncated: the header announces " + std::to_string(n) +
                           " entries but the file has " + std::to_string(size) + " bytes");
  return n;
}

} // namespace

TetMesh read_opencarp(const std::filesystem::path& base, double mm_per_unit) {
  std::filesystem::path stem = base;
  if (stem.extension() == ".pts" || stem.extension() == ".elem" || stem.extension() == ".lon")
    stem.replace_extension();
  const auto pts = std::filesystem::path(stem).concat(".pts"),
             elem = std::filesystem::path(stem).concat(".elem"),
             lon = std::filesystem::path(stem).concat(".lon");
  TetMesh m;
  {
    auto in = open(pts);
    const long long n = read_count(in, pts, 6);
    m.points.resize(3, n);
    for (long long i = 0; i < n; ++i)
      if (!(in >> m.points(0, i) >> m.points(1, i) >> m.points(2, i)))
        throw FileError(pts, "truncated or malformed at point " + std::to_string(i) + " of " +
                                 std::to_string(n));
    m.points *= mm_per_unit;
  }
  {
    auto in = open(elem);
    const long long n = read_count(in, elem, 11);
    m.cells.resize(4, n);
    m.labels.resize(n);
    std::string type;
    for (long long c = 0; c < n; ++c) {
      if (!(in >> type))
        throw FileError(elem,
                        "truncated at element " + std::to_string(c) + " of " + std::to_string(n));
      if (type != "Tt")
        throw FileError(elem, "element " + std::to_string(c) + " has type '" + type +
                                  "'; only tetrahedra (Tt) are supported");
      for (int k = 0; k < 4; ++k)
        if (!(in >> m.cells(k, c))) throw FileError(elem, "malformed element " + std::to_string(c));
      // The region tag is optional in openCARP.
      std::string rest;
      std::getline(in, rest);
      std::istringstream tag(rest);
      if (!(tag >> m.labels[c])) m.labels[c] = 0;
    }
  }
  if (std::filesystem::exists(lon)) {
    auto in = open(lon);
    int vectors;
    if (!(in >> vectors) || (vectors != 1 && vectors != 2))
      throw FileError(lon, "first line must be 1 (fibres) or 2 (fibres and sheets)");
    Eigen::MatrixXd f(3 * vectors, m.num_cells());
    for (int c = 0; c < m.num_cells(); ++c)
      for (int k = 0; k < 3 * vectors; ++k)
        if (!(in >> f(k, c))) throw FileError(lon, "truncated at element " + std::to_string(c));
    m.cell_data["fibre"] = f.topRows(3);
    if (vectors == 2) m.cell_data["sheet"] = f.bottomRows(3);
  }
  m.validate(elem.string());
  return m;
}

IgbSeries read_igb(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw FileError(file, "cannot open");
  std::string header(1024, '\0');
  if (!in.read(header.data(), 1024)) throw FileError(file, "shorter than the 1024-byte IGB header");
  std::map<std::string, std::string> h;
  std::istringstream words(header.substr(0, header.find('\0')));
  for (std::string w; words >> w;)
    if (auto c = w.find(':'); c != std::string::npos) h[w.substr(0, c)] = w.substr(c + 1);
  auto number = [&](const char* key, double fallback) {
    auto it = h.find(key);
    if (it == h.end()) return fallback;
    try {
      return std::stod(it->second);
    } catch (const std::exception&) {
      throw FileError(file, std::string("IGB header: bad value of ") + key);
    }
  };
  const long nx = std::lround(number("x", -1)), ny = std::lround(number("y", 1)),
             nz = std::lround(number("z", 1)), nt = std::lround(number("t", -1));
  if (nx <= 0 || nt <= 0 || ny <= 0 || nz <= 0)
    throw FileError(file, "IGB header: missing or bad x/y/z/t");
  const std::string type = h.count("type") ? h["type"] : "float";
  if (type != "float" && type != "double")
    throw FileError(file, "IGB type '" + type + "' is not float or double");
  const bool big = h.count("systeme") && h["systeme"] == "big_endian";
  const long n = nx * ny * nz;
  IgbSeries s;
  s.values.resize(n, nt);
  const size_t width = type == "float" ? 4 : 8;
  std::vector<unsigned char> buf(width * n);
  for (long t = 0; t < nt; ++t) {
    if (!in.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(buf.size())))
      throw FileError(file,
                      "data ends at frame " + std::to_string(t) + " of " + std::to_string(nt));
    for (long i = 0; i < n; ++i) {
      unsigned char* b = buf.data() + width * i;
      if (big) std::reverse(b, b + width);
      if (width == 4) {
        float f;
        std::memcpy(&f, b, 4);
        s.values(i, t) = f;
      } else {
        double d;
        std::memcpy(&d, b, 8);
        s.values(i, t) = d;
      }
    }
  }
  const double org = number("org_t", 0);
  const double inc = number("inc_t", nt > 1 ? number("dim_t", nt - 1) / (nt - 1) : 1);
  for (long t = 0; t < nt; ++t) s.times_ms.push_back(org + inc * t);
  return s;
}

void write_igb(const std::filesystem::path& file, const IgbSeries& s) {
  std::ofstream out(file, std::ios::binary);
  if (!out) throw FileError(file, "cannot write");
  const long nt = s.values.cols();
  const double inc = nt > 1 ? s.times_ms[1] - s.times_ms[0] : 1;
  std::ostringstream h;
  h << "x:" << s.values.rows() << " y:1 z:1 t:" << nt
    << " type:float systeme:little_endian org_t:" << (nt ? s.times_ms[0] : 0) << " inc_t:" << inc
    << " dim_t:" << inc * (nt - 1) << " unites:mV\n";
  std::string header = h.str();
  header.resize(1024, ' ');
  header[1023] = '\f';
  out.write(header.data(), 1024);
  for (long t = 0; t < nt; ++t)
    for (long i = 0; i < s.values.rows(); ++i) {
      const float f = static_cast<float>(s.values(i, t));
      out.write(reinterpret_cast<const char*>(&f), 4);
    }
  if (!out) throw FileError(file, "write failed");
}

} // namespace beatfield::io
