#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace beatfield {

// A simple line chart for run figures (PV loops, pressure and volume traces): series drawn in
// a palette by their order, optional shaded x-bands (cardiac phases) with labels.
struct ChartSeries {
  std::string label;
  std::vector<double> x, y;
};
struct ChartBand {
  double x0, x1;
  std::string label; // written once per distinct label in the legend
  int shade;         // index into a palette of light fills
};
struct LineChart {
  std::string title, x_label, y_label;
  std::vector<ChartSeries> series;
  std::vector<ChartBand> bands;
};

// Panels stacked vertically into one PNG (about 900 x 300 pixels per panel).
void write_line_charts(const std::filesystem::path& png, const std::vector<LineChart>& panels);

} // namespace beatfield
