#include "ecg/ecg_plot.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace beatfield::ecg {

void plot_twelve_leads(const std::filesystem::path& png, const std::vector<PlotTrace>& traces,
                       const std::string& title, const std::vector<std::string>& notes) {
  if (traces.empty()) throw Error("plot: no traces");
  // ECG paper: 25 mm/s and 10 mm/mV, a thin line every 1 mm and a thick one every 5 mm.
  constexpr double px_per_mm = 6, mm_per_ms = 0.025, mm_per_mV = 10;
  double t_min = 1e300, t_max = -1e300, v_max = 0.5;
  for (const auto& tr : traces) {
    t_min = std::min(t_min, tr.record->t0_ms);
    t_max = std::max(t_max,
                     tr.record->t0_ms + 1000.0 * (tr.record->num_samples() - 1) / tr.record->fs_hz);
    v_max = std::max(v_max, tr.record->mV.cwiseAbs().maxCoeff());
  }
  const int panel_w = static_cast<int>(std::ceil((t_max - t_min) * mm_per_ms * px_per_mm)) + 20;
  const int panel_h = static_cast<int>(std::ceil(2 * v_max * mm_per_mV * px_per_mm)) + 40;
  const int top = 60, margin = 10;
  cv::Mat img(top + 3 * panel_h + margin, std::max(4 * panel_w + margin, 560), CV_8UC3,
              cv::Scalar(255, 255, 255));
  const cv::Scalar colours[] = {{0, 0, 0}, {30, 30, 220}, {200, 90, 20}, {40, 150, 40}};
  cv::putText(img, title, {margin, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 1, cv::LINE_AA);
  for (size_t k = 0; k < traces.size(); ++k)
    cv::putText(img, traces[k].label, {margin + 220 * static_cast<int>(k), 50},
                cv::FONT_HERSHEY_SIMPLEX, 0.5, colours[k % 4], 2, cv::LINE_AA);
  for (int lead = 0; lead < 12; ++lead) {
    const int col = lead / 3, row = lead % 3;
    const cv::Rect box(margin + col * panel_w, top + row * panel_h, panel_w - margin,
                       panel_h - margin);
    const int mid = box.y + box.height / 2;
    for (int mm = 0; mm * px_per_mm <= box.width; ++mm) {
      const int x = box.x + static_cast<int>(mm * px_per_mm);
      cv::line(img, {x, box.y}, {x, box.y + box.height},
               mm % 5 == 0 ? cv::Scalar(160, 160, 245) : cv::Scalar(225, 225, 252));
    }
    for (int mm = -static_cast<int>(box.height / (2 * px_per_mm)); mm * px_per_mm <= box.height / 2;
         ++mm) {
      const int y = mid + static_cast<int>(mm * px_per_mm);
      cv::line(img, {box.x, y}, {box.x + box.width, y},
               mm % 5 == 0 ? cv::Scalar(160, 160, 245) : cv::Scalar(225, 225, 252));
    }
    cv::rectangle(img, box, {120, 120, 120});
    for (size_t k = 0; k < traces.size(); ++k) {
      const EcgRecord& r = *traces[k].record;
      const int c = r.lead_index(kTwelveLeads[lead]);
      if (c < 0) continue;
      std::vector<cv::Point> pts;
      for (int s = 0; s < r.num_samples(); ++s) {
        const double t = traces[k].record->t0_ms + 1000.0 * s / r.fs_hz;
        pts.emplace_back(box.x + static_cast<int>((t - t_min) * mm_per_ms * px_per_mm),
                         mid - static_cast<int>(r.mV(s, c) * mm_per_mV * px_per_mm));
      }
      cv::polylines(img, pts, false, colours[k % 4], 2, cv::LINE_AA);
    }
    std::string label = kTwelveLeads[lead];
    if (lead < static_cast<int>(notes.size()) && !notes[lead].empty()) label += "  " + notes[lead];
    cv::putText(img, label, {box.x + 6, box.y + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1,
                cv::LINE_AA);
  }
  if (!cv::imwrite(png.string(), img)) throw FileError(png, "cannot be written");
}

} // namespace beatfield::ecg
