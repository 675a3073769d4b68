#include "ecg/bspm_plot.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace beatfield::ecg {
namespace {

constexpr int kPanelHeight = 520;
// Visible surface whose value is NaN (masked): drawn grey, without isolines.
constexpr double kMasked = std::numeric_limits<double>::infinity();

// Rasterises the surface seen along +y (front view, viewer at -y) or -y (back view) into a value
// image with a depth buffer; NaN where no surface is visible.
cv::Mat raster(const SurfaceMesh& s, const Eigen::VectorXd& v, bool front, double scale,
               const Eigen::Vector2d& origin, int w, int h) {
  cv::Mat value(h, w, CV_64F, cv::Scalar(std::nan(""))), depth(h, w, CV_64F, cv::Scalar(1e300));
  auto project = [&](const Eigen::Vector3d& p) {
    const double u = front ? p.x() : -p.x(); // back view: patient's left on the image's left
    return Eigen::Vector3d(scale * (u - origin.x()) + 0.5 * w,
                           0.5 * h - scale * (p.z() - origin.y()),
                           front ? p.y() : -p.y()); // depth: distance from the viewer
  };
  for (int t = 0; t < s.num_triangles(); ++t) {
    Eigen::Vector3d q[3];
    double f[3];
    for (int k = 0; k < 3; ++k)
      q[k] = project(s.points.col(s.triangles(k, t))), f[k] = v[s.triangles(k, t)];
    const double area = (q[1].x() - q[0].x()) * (q[2].y() - q[0].y()) -
                        (q[2].x() - q[0].x()) * (q[1].y() - q[0].y());
    if (std::abs(area) < 1e-12) continue;
    const int x0 = std::max(0,
                            static_cast<int>(std::floor(std::min({q[0].x(), q[1].x(), q[2].x()})))),
              x1 = std::min(w - 1,
                            static_cast<int>(std::ceil(std::max({q[0].x(), q[1].x(), q[2].x()})))),
              y0 = std::max(0,
                            static_cast<int>(std::floor(std::min({q[0].y(), q[1].y(), q[2].y()})))),
              y1 = std::min(h - 1,
                            static_cast<int>(std::ceil(std::max({q[0].y(), q[1].y(), q[2].y()}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double b1 =
            ((x - q[0].x()) * (q[2].y() - q[0].y()) - (q[2].x() - q[0].x()) * (y - q[0].y())) /
            area;
        const double b2 =
            ((q[1].x() - q[0].x()) * (y - q[0].y()) - (x - q[0].x()) * (q[1].y() - q[0].y())) /
            area;
        const double b0 = 1 - b1 - b2;
        if (b0 < -1e-9 || b1 < -1e-9 || b2 < -1e-9) continue;
        const double d = b0 * q[0].z() + b1 * q[1].z() + b2 * q[2].z();
        if (d >= depth.at<double>(y, x)) continue;
        depth.at<double>(y, x) = d;
        const double f_xy = b0 * f[0] + b1 * f[1] + b2 * f[2];
        value.at<double>(y, x) = std::isnan(f_xy) ? kMasked : f_xy;
      }
  }
  return value;
}

// Blue (negative) - white (0) - red (positive), BGR.
cv::Vec3b diverging(double x) {
  x = std::clamp(x, -1.0, 1.0);
  const double a = std::abs(x);
  const auto fade = static_cast<unsigned char>(255 * (1 - a));
  return x < 0 ? cv::Vec3b(255, fade, fade) : cv::Vec3b(fade, fade, 255);
}

} // namespace

cv::Mat draw_bspm(const SurfaceMesh& body, const Eigen::VectorXd& v, double range_mV,
                  double isoline_mV, const std::vector<MapMarker>& markers,
                  const std::string& title) {
  if (v.size() != body.num_points()) throw Error("BSPM map: values do not match the surface nodes");
  const Eigen::Vector3d lo = body.points.rowwise().minCoeff(),
                        hi = body.points.rowwise().maxCoeff();
  const double scale = 0.92 * kPanelHeight / (hi.z() - lo.z());
  const int w = static_cast<int>(scale * (hi.x() - lo.x()) / 0.92) + 20, h = kPanelHeight;
  const Eigen::Vector2d origin(0.5 * (lo.x() + hi.x()), 0.5 * (lo.z() + hi.z()));
  const double range = range_mV > 0 ? range_mV : 1;
  cv::Mat img(h + 50, 2 * w + 90, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int panel = 0; panel < 2; ++panel) {
    const bool front = panel == 0;
    const cv::Mat value = raster(body, v, front, scale,
                                 front ? origin : Eigen::Vector2d(-origin.x(), origin.y()), w, h);
    cv::Mat roi = img(cv::Rect(panel * w, 40, w, h));
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const double f = value.at<double>(y, x);
        if (std::isfinite(f)) roi.at<cv::Vec3b>(y, x) = diverging(f / range);
        if (f == kMasked) roi.at<cv::Vec3b>(y, x) = cv::Vec3b(200, 200, 200);
      }
    // Isolines: boundaries of the bands between consecutive levels.
    if (isoline_mV > 0) {
      cv::Mat band(h, w, CV_32S, cv::Scalar(0));
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const double f = value.at<double>(y, x);
          band.at<int>(y, x) =
              std::isfinite(f) ? static_cast<int>(std::floor(f / isoline_mV)) : INT32_MIN;
        }
      for (int y = 0; y + 1 < h; ++y)
        for (int x = 0; x + 1 < w; ++x) {
          const int b = band.at<int>(y, x);
          if (b == INT32_MIN) continue;
          const int r = band.at<int>(y, x + 1), d = band.at<int>(y + 1, x);
          if ((r != b && r != INT32_MIN) || (d != b && d != INT32_MIN))
            roi.at<cv::Vec3b>(y, x) = cv::Vec3b(60, 60, 60);
        }
    }
    for (const auto& m : markers) {
      const double depth_side = front ? -m.position_mm.y() : m.position_mm.y();
      if (depth_side < 0) continue; // on the other side of the body
      const double u = front ? m.position_mm.x() - origin.x() : -m.position_mm.x() + origin.x();
      const cv::Point p(static_cast<int>(scale * u + 0.5 * w),
                        static_cast<int>(0.5 * h - scale * (m.position_mm.z() - origin.y())));
      cv::circle(roi, p, 4, {0, 0, 0}, -1, cv::LINE_AA);
      cv::putText(roi, m.name, p + cv::Point(5, -5), cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1,
                  cv::LINE_AA);
    }
    cv::putText(img, front ? "front" : "back", {panel * w + 10, 32}, cv::FONT_HERSHEY_SIMPLEX, 0.55,
                {0, 0, 0}, 1, cv::LINE_AA);
  }
  // Colour bar.
  const int bx = 2 * w + 20, by = 60, bh = h - 60;
  for (int y = 0; y < bh; ++y)
    cv::line(img, {bx, by + y}, {bx + 18, by + y}, cv::Scalar(diverging(1 - 2.0 * y / bh)), 1);
  char buf[64];
  std::snprintf(buf, sizeof buf, "+%.2g mV", range);
  cv::putText(img, buf, {bx - 5, by - 6}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1, cv::LINE_AA);
  std::snprintf(buf, sizeof buf, "-%.2g", range);
  cv::putText(img, buf, {bx, by + bh + 14}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1,
              cv::LINE_AA);
  cv::putText(img, title, {10, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1, cv::LINE_AA);
  return img;
}

void write_bspm_png(const std::filesystem::path& png, const cv::Mat& image) {
  if (!cv::imwrite(png.string(), image)) throw FileError(png, "cannot be written");
}

struct BspmMovie::Writer {
  cv::VideoWriter video;
};

BspmMovie::BspmMovie(const std::filesystem::path& avi, double fps)
    : file_(avi), fps_(fps), writer_(std::make_unique<Writer>()) {}

BspmMovie::~BspmMovie() = default;

void BspmMovie::add(const cv::Mat& frame) {
  if (!writer_->video.isOpened()) {
    writer_->video.open(file_.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps_,
                        frame.size());
    if (!writer_->video.isOpened()) throw FileError(file_, "cannot be written (Motion-JPEG AVI)");
  }
  writer_->video.write(frame);
  ++frames_;
}

} // namespace beatfield::ecg
