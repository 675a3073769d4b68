#pragma once
#include "core/surface.hpp"

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace beatfield::ecg {

struct MapMarker {
  std::string name;
  Eigen::Vector3d position_mm;
};

// Body-surface potential map: the front (seen from the patient's front, patient's left on the
// right) and the back (seen from behind) of a closed body surface in LPS coordinates, values
// interpolated over each triangle, a diverging colour map symmetric about 0 over +-range_mV,
// isolines every `isoline_mV`, NaN values (masked) grey, markers (electrodes) drawn and named.
// Returns the BGR image.
cv::Mat draw_bspm(const SurfaceMesh& body, const Eigen::VectorXd& values_mV, double range_mV,
                  double isoline_mV, const std::vector<MapMarker>& markers,
                  const std::string& title);
void write_bspm_png(const std::filesystem::path& png, const cv::Mat& image);

// A BSPM movie: Motion-JPEG AVI (OpenCV's built-in writer), frames of equal size.
class BspmMovie {
public:
  BspmMovie(const std::filesystem::path& avi, double frames_per_second);
  ~BspmMovie();
  void add(const cv::Mat& frame);
  int frames() const { return frames_; }

private:
  std::filesystem::path file_;
  double fps_;
  struct Writer;
  std::unique_ptr<Writer> writer_;
  int frames_ = 0;
};

} // namespace beatfield::ecg
