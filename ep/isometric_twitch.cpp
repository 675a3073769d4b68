#include "ep/isometric_twitch.hpp"

#include "core/error.hpp"

namespace beatfield::ep {

TwitchTrace isometric_twitch(const TensionModel& model, const CellTrace& beat, double stretch,
                             int beats, std::vector<double> state) {
  if (beat.cai_mM.size() != beat.t_ms.size() || beat.t_ms.size() < 2)
    throw Error("isometric twitch: the cell trace has no calcium record");
  if (state.empty()) state = model.initial_state();
  TwitchTrace tw;
  const double rate = 0.0;
  for (int b = 0; b < beats; ++b) {
    tw = TwitchTrace{};
    for (size_t k = 0; k + 1 < beat.t_ms.size(); ++k) {
      const double dt = beat.t_ms[k + 1] - beat.t_ms[k];
      const double cai = 0.5 * (beat.cai_mM[k] + beat.cai_mM[k + 1]);
      double ta;
      model.step(1, dt, &cai, &stretch, &rate, state.data(), &ta);
      tw.t_ms.push_back(beat.t_ms[k + 1] - beat.t_ms.front());
      tw.tension_kPa.push_back(ta);
      if (ta > tw.peak_kPa) tw.peak_kPa = ta, tw.time_to_peak_ms = tw.t_ms.back();
    }
  }
  tw.final_state = state;
  return tw;
}

} // namespace beatfield::ep
