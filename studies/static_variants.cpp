#include "studies/static_variants.hpp"

#include "core/error.hpp"
#include "ecg/leads.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace beatfield {

VolumeCurve read_volume_curve(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw FileError(file, "cannot be read");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::istringstream h(line);
    for (std::string c; std::getline(h, c, ',');) header.push_back(c);
  }
  auto column = [&](const std::string& name) {
    for (size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return k;
    throw FileError(file, "has no column " + name);
  };
  const size_t t = column("t_ms"), v = column("v_lv_ml"), p = column("phase");
  VolumeCurve c;
  for (int row = 2; std::getline(in, line); ++row) {
    std::vector<std::string> cells;
    std::istringstream r(line);
    for (std::string x; std::getline(r, x, ',');) cells.push_back(x);
    if (cells.size() != header.size())
      throw FileError(file, "row " + std::to_string(row) + " has " + std::to_string(cells.size()) +
                                " cells, the header " + std::to_string(header.size()));
    try {
      c.t_ms.push_back(std::stod(cells[t])), c.lv_ml.push_back(std::stod(cells[v]));
    } catch (const std::exception&) {
      throw FileError(file, "row " + std::to_string(row) + ": time or LV volume is not a number");
    }
    c.phase.push_back(cells[p]);
  }
  if (c.t_ms.empty()) throw FileError(file, "has no samples");
  return c;
}

std::vector<VariantFrame> variant_frames(const VolumeCurve& c, const std::vector<double>& frame_ms,
                                         const std::array<double, 3>& given_ms) {
  if (frame_ms.empty()) throw Error("static variants: the dynamic run has no heart frames");
  const size_t n = c.t_ms.size();
  auto first_of = [&](const std::string& phase, size_t from) {
    for (size_t k = from; k < n; ++k)
      if (c.phase[k] == phase) return k;
    return n;
  };
  const size_t ejection = first_of("ejection", 0);
  if (ejection == n)
    throw Error("static variants: the dynamic beat has no ejection, so no end-diastole or "
                "end-systole (give the frames as times)");
  const size_t atrial = first_of("atrial_contraction", 0);
  size_t ed = 0, es = ejection;
  for (size_t k = 0; k < ejection; ++k)
    if (c.lv_ml[k] > c.lv_ml[ed]) ed = k;
  for (size_t k = ejection; k < n; ++k)
    if (c.lv_ml[k] < c.lv_ml[es]) es = k;
  const std::array<double, 3> found = {c.t_ms[atrial == n || atrial == 0 ? 0 : atrial - 1],
                                       c.t_ms[ed], c.t_ms[es]};
  std::vector<VariantFrame> out;
  for (size_t v = 0; v < kStaticVariants.size(); ++v) {
    const double want = std::isfinite(given_ms[v]) ? given_ms[v] : found[v];
    size_t best = 0;
    for (size_t k = 1; k < frame_ms.size(); ++k)
      if (std::abs(frame_ms[k] - want) < std::abs(frame_ms[best] - want)) best = k;
    out.push_back({kStaticVariants[v], frame_ms[best], static_cast<int>(best)});
  }
  return out;
}

VariantFrame move_to_variant_frame(MovingTorsoForward& forward, const VariantFrame& wanted,
                                   const std::vector<double>& frame_ms,
                                   const std::function<ConductorMotion(int)>& motion_of_frame,
                                   std::vector<std::string>& failed) {
  const int n = static_cast<int>(frame_ms.size()), k0 = wanted.heart_frame;
  std::vector<int> order = {k0};
  for (int d = 1; d <= forward.max_held_frames(); ++d)
    for (int k : {k0 - d, k0 + d})
      if (k >= 0 && k < n) order.push_back(k);
  for (int k : order) try {
      forward.move(motion_of_frame(k));
      VariantFrame f = wanted;
      f.heart_frame = k, f.t_ms = frame_ms[static_cast<size_t>(k)];
      return f;
    } catch (const Error& e) {
      failed.push_back("frame at " + std::to_string(frame_ms[static_cast<size_t>(k)]) +
                       " ms: " + e.what());
    }
  std::string all;
  for (const std::string& f : failed) all += "; " + f;
  throw Error("static " + wanted.name + ": no conductor could be built within " +
              std::to_string(forward.max_held_frames()) + " heart frames of " +
              std::to_string(wanted.t_ms) + " ms (forward.max_held_frames)" + all);
}

StaticVariant evaluate_static_variant(MovingTorsoForward& forward, const io::XdmfReader& vm_frames,
                                      const VariantFrame& frame) {
  forward.factorize_if_carried(); // one factorization for all of the variant's solves
  StaticVariant s;
  s.frame = frame;
  const std::vector<double>& t = vm_frames.times();
  s.leads.fs_hz = t.size() > 1 ? 1000.0 / (t[1] - t[0]) : 1000.0;
  s.leads.t0_ms = t.empty() ? 0 : t[0];
  s.leads.leads.assign(ecg::kTwelveLeads.begin(), ecg::kTwelveLeads.end());
  s.leads.source = "static " + frame.name + " geometry (t = " + std::to_string(frame.t_ms) + " ms)";
  s.leads.mV.resize(vm_frames.frames(), 12);
  for (int k = 0; k < vm_frames.frames(); ++k) {
    const TorsoForward::Frame f = forward.solve(vm_frames.field(k, "vm_mV").row(0).transpose());
    if (k == 0) s.bspm_mV.resize(f.bspm_mV.size(), vm_frames.frames());
    s.leads.mV.row(k) = ecg::twelve_leads(f.electrodes_mV).transpose();
    s.bspm_mV.col(k) = f.bspm_mV;
  }
  return s;
}

} // namespace beatfield
