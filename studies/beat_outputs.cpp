#include "studies/beat_outputs.hpp"

#include "core/error.hpp"
#include "ecg/bspm_plot.hpp"
#include "ecg/ecg_csv.hpp"
#include "ecg/ecg_plot.hpp"
#include "ecg/wfdb.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace beatfield {

// BSPM maps at chosen instants (beat.bspm_map_times_ms, or the peaks of the surface RMS in the
// QRS and after it) and a movie of the whole run.
void write_bspm_figures(const Config& cfg, const SurfaceMesh& body, const Eigen::MatrixXd& frames,
                        double every_ms, double t0_ms, const data::HeartModel& model,
                        RunFolder& run) {
  std::vector<ecg::MapMarker> markers;
  for (const auto& e : model.electrodes) markers.push_back({e.name, e.position_mm});
  const Eigen::RowVectorXd rms = (frames.array().square().colwise().mean()).sqrt();
  std::vector<int> instants;
  const std::string times = cfg.get_string("beat.bspm_map_times_ms");
  if (times == "auto") {
    const int qrs_end =
        std::clamp(static_cast<int>((cfg.get_double("beat.av_delay_ms") + 150 - t0_ms) / every_ms),
                   0, static_cast<int>(frames.cols()));
    Eigen::Index peak;
    if (qrs_end > 0) rms.head(qrs_end).maxCoeff(&peak), instants.push_back(static_cast<int>(peak));
    if (qrs_end < frames.cols())
      rms.tail(frames.cols() - qrs_end).maxCoeff(&peak),
          instants.push_back(qrs_end + static_cast<int>(peak));
  } else {
    std::stringstream in(times);
    for (std::string item; std::getline(in, item, ',');) {
      const double t = std::stod(item);
      const int k = static_cast<int>(std::lround((t - t0_ms) / every_ms));
      if (k < 0 || k >= frames.cols())
        throw Error("beat.bspm_map_times_ms: " + item + " ms is outside the run");
      instants.push_back(k);
    }
  }
  for (int k : instants) {
    const double range = frames.col(k).cwiseAbs().maxCoeff();
    char name[64], title[128];
    std::snprintf(name, sizeof name, "bspm_%gms.png", t0_ms + k * every_ms);
    std::snprintf(title, sizeof title, "BSPM at %g ms (WCT reference), isolines every %.2g mV",
                  t0_ms + k * every_ms, range / 10);
    ecg::write_bspm_png(run.file(name),
                        ecg::draw_bspm(body, frames.col(k), range, range / 10, markers, title));
  }
  const int step =
      std::max(1, static_cast<int>(std::lround(cfg.get_double("beat.movie_every_ms") / every_ms)));
  const double range = frames.cwiseAbs().maxCoeff();
  ecg::BspmMovie movie(run.file("bspm.avi"), 10);
  for (int k = 0; k < frames.cols(); k += step) {
    char title[96];
    std::snprintf(title, sizeof title, "BSPM %g ms", t0_ms + k * every_ms);
    movie.add(ecg::draw_bspm(body, frames.col(k), range, range / 10, markers, title));
  }
}

void write_ecg_outputs(RunFolder& run, const ecg::EcgRecord& leads, const std::string& label,
                       const std::string& title) {
  ecg::write_ecg_csv(run.file("leads.csv"), leads);
  ecg::write_wfdb(run.file("leads"), leads);
  ecg::plot_twelve_leads(run.file("ecg.png"), {{&leads, label}}, title);
}

} // namespace beatfield
