#include "studies/beat_record.hpp"

#include "core/error.hpp"

#include <string>

namespace beatfield {
namespace {
constexpr long kSampleValues = 16; // t, 4 volumes, 4 pressures, aorta, PA, 4 flows, atria
} // namespace

void BeatRecord::save(io::StateArrays& out) const {
  std::vector<double> flat;
  flat.reserve(samples.size() * kSampleValues);
  for (const mechanics::HemodynamicSample& s : samples) {
    flat.push_back(s.t_ms);
    flat.insert(flat.end(), s.volume_mL.begin(), s.volume_mL.end());
    flat.insert(flat.end(), s.pressure_mmHg.begin(), s.pressure_mmHg.end());
    flat.insert(flat.end(), {s.aortic_mmHg, s.pulmonary_artery_mmHg, s.flows.mitral, s.flows.aortic,
                             s.flows.tricuspid, s.flows.pulmonary, s.atria_active ? 1.0 : 0.0});
  }
  out.put("record.samples", std::move(flat));
  std::vector<double> venous; // a key of its own: checkpoints written before it still load
  for (const mechanics::HemodynamicSample& s : samples)
    venous.insert(venous.end(), {s.systemic_venous_mmHg, s.pulmonary_venous_mmHg});
  out.put("record.venous_mmHg", std::move(venous));
  std::vector<double> ventricles; // also a key of its own
  for (const mechanics::HemodynamicSample& s : samples)
    ventricles.push_back(s.ventricles_active ? 1.0 : 0.0);
  out.put("record.ventricles_active", std::move(ventricles));
  out.put("record.motion",
          std::vector<double>{esv_mL, twist_apex_deg, twist_base_deg, avpd_lv_mm, avpd_rv_mm,
                              avpd_septum_mm, double(newton_iterations), double(cuts),
                              apex_shift_mm});
  out.put("record.det_F", std::vector<double>{min_det_F, double(min_det_F_cell), min_det_F_ms});
}

void BeatRecord::load(const io::StateArrays& in) {
  const std::vector<double>& flat = in.get("record.samples");
  samples.assign(flat.size() / kSampleValues, {});
  for (size_t k = 0; k < samples.size(); ++k) {
    const double* v = flat.data() + k * kSampleValues;
    mechanics::HemodynamicSample& s = samples[k];
    s.t_ms = v[0];
    for (int c = 0; c < 4; ++c) s.volume_mL[c] = v[1 + c], s.pressure_mmHg[c] = v[5 + c];
    s.aortic_mmHg = v[9], s.pulmonary_artery_mmHg = v[10];
    s.flows = {v[11], v[12], v[13], v[14]};
    s.atria_active = v[15] != 0;
  }
  if (in.contains("record.venous_mmHg")) {
    const std::vector<double>& venous = in.get("record.venous_mmHg", 2 * long(samples.size()));
    for (size_t k = 0; k < samples.size(); ++k)
      samples[k].systemic_venous_mmHg = venous[2 * k],
      samples[k].pulmonary_venous_mmHg = venous[2 * k + 1];
  }
  if (in.contains("record.ventricles_active")) {
    const std::vector<double>& active = in.get("record.ventricles_active", long(samples.size()));
    for (size_t k = 0; k < samples.size(); ++k) samples[k].ventricles_active = active[k] != 0;
  }
  const std::vector<double>& m = in.get("record.motion");
  if (m.size() != 8 && m.size() != 9)
    throw Error("checkpoint: record.motion has " + std::to_string(m.size()) +
                " values, expected 9 (8 in checkpoints written before the apex shift)");
  esv_mL = m[0], twist_apex_deg = m[1], twist_base_deg = m[2];
  avpd_lv_mm = m[3], avpd_rv_mm = m[4], avpd_septum_mm = m[5];
  newton_iterations = static_cast<int>(m[6]), cuts = static_cast<int>(m[7]);
  apex_shift_mm = m.size() > 8 ? m[8] : 0;
  if (in.contains("record.det_F")) { // not in checkpoints of before
    const std::vector<double>& j = in.get("record.det_F", 3);
    min_det_F = j[0], min_det_F_cell = static_cast<int>(j[1]), min_det_F_ms = j[2];
  }
}

} // namespace beatfield
