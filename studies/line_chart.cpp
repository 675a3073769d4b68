#include "studies/line_chart.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

namespace beatfield {
namespace {

const cv::Scalar kLine[] = {{40, 40, 200}, {200, 90, 20}, {40, 150, 40}, {150, 40, 150}, {0, 0, 0}};
const cv::Scalar kFill[] = {
    {235, 215, 200}, {200, 235, 250}, {210, 245, 210}, {245, 215, 245}, {225, 225, 225}};

// A round tick step giving about five ticks over `span`.
double tick_step(double span) {
  const double raw = span / 5, mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (raw <= m * mag) return m * mag;
  return 10 * mag;
}

void draw_panel(cv::Mat& img, const cv::Rect& box, const LineChart& c) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& s : c.series)
    for (size_t k = 0; k < s.x.size(); ++k)
      x0 = std::min(x0, s.x[k]), x1 = std::max(x1, s.x[k]), y0 = std::min(y0, s.y[k]),
      y1 = std::max(y1, s.y[k]);
  if (!(x1 > x0)) x1 = x0 + 1;
  if (!(y1 > y0)) y1 = y0 + 1;
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad, y1 += pad;
  auto px = [&](double x) { return box.x + static_cast<int>((x - x0) / (x1 - x0) * box.width); };
  auto py = [&](double y) {
    return box.y + box.height - static_cast<int>((y - y0) / (y1 - y0) * box.height);
  };
  for (const auto& b : c.bands)
    cv::rectangle(img, cv::Point(px(std::max(b.x0, x0)), box.y),
                  cv::Point(px(std::min(b.x1, x1)), box.y + box.height), kFill[b.shade % 5],
                  cv::FILLED);
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  char text[32];
  for (const bool vertical : {true, false}) {
    const double lo = vertical ? x0 : y0, hi = vertical ? x1 : y1, step = tick_step(hi - lo);
    for (double v = std::ceil(lo / step) * step; v <= hi; v += step) {
      std::snprintf(text, sizeof text, "%g", std::abs(v) < 1e-9 * step ? 0.0 : v);
      if (vertical) {
        cv::line(img, {px(v), box.y}, {px(v), box.y + box.height}, {230, 230, 230});
        cv::putText(img, text, {px(v) - 12, box.y + box.height + 16}, font, 0.4, {0, 0, 0}, 1,
                    cv::LINE_AA);
      } else {
        cv::line(img, {box.x, py(v)}, {box.x + box.width, py(v)}, {230, 230, 230});
        cv::putText(img, text, {box.x - 45, py(v) + 4}, font, 0.4, {0, 0, 0}, 1, cv::LINE_AA);
      }
    }
  }
  cv::rectangle(img, box, {90, 90, 90});
  for (size_t k = 0; k < c.series.size(); ++k) {
    std::vector<cv::Point> pts;
    for (size_t j = 0; j < c.series[k].x.size(); ++j)
      pts.emplace_back(px(c.series[k].x[j]), py(c.series[k].y[j]));
    cv::polylines(img, pts, false, kLine[k % 5], 2, cv::LINE_AA);
  }
  cv::putText(img, c.title, {box.x, box.y - 24}, font, 0.5, {0, 0, 0}, 1, cv::LINE_AA);
  cv::putText(img, c.x_label, {box.x + box.width / 2 - 30, box.y + box.height + 34}, font, 0.45,
              {0, 0, 0}, 1, cv::LINE_AA);
  cv::putText(img, c.y_label, {box.x - 60, box.y - 8}, font, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
  // Legend right of the title: series, then the distinct band labels.
  int baseline = 0;
  const int legend_x =
      box.x + std::max(260, cv::getTextSize(c.title, font, 0.5, 1, &baseline).width + 30);
  int x = legend_x;
  for (size_t k = 0; k < c.series.size(); ++k) {
    cv::line(img, {x, box.y - 28}, {x + 20, box.y - 28}, kLine[k % 5], 2);
    cv::putText(img, c.series[k].label, {x + 24, box.y - 24}, font, 0.42, {0, 0, 0}, 1,
                cv::LINE_AA);
    x += 34 + 8 * static_cast<int>(c.series[k].label.size());
  }
  std::set<std::string> seen;
  x = legend_x;
  for (const auto& b : c.bands) {
    if (!seen.insert(b.label).second) continue;
    cv::rectangle(img, cv::Rect(x, box.y - 14, 14, 10), kFill[b.shade % 5], cv::FILLED);
    cv::putText(img, b.label, {x + 18, box.y - 5}, font, 0.38, {60, 60, 60}, 1, cv::LINE_AA);
    x += 28 + 7 * static_cast<int>(b.label.size());
  }
}

} // namespace

void write_line_charts(const std::filesystem::path& png, const std::vector<LineChart>& panels) {
  if (panels.empty()) throw Error("chart: no panels for " + png.string());
  const int w = 1000, h = 320, left = 80, top = 50;
  cv::Mat img(static_cast<int>(panels.size()) * h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  for (size_t k = 0; k < panels.size(); ++k)
    draw_panel(img, cv::Rect(left, static_cast<int>(k) * h + top, w - left - 30, h - top - 50),
               panels[k]);
  if (!cv::imwrite(png.string(), img)) throw Error("chart: cannot write " + png.string());
}

} // namespace beatfield
