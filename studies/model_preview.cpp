#include "studies/model_preview.hpp"

#include "core/error.hpp"
#include "core/surface.hpp"
#include "data/model_labels.hpp"

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace beatfield {
namespace {

cv::Scalar region_colour(int label) { // BGR
  using namespace data;
  switch (label) {
  case kLvMyocardium:
    return {60, 60, 200};
  case kRvMyocardium:
    return {90, 110, 230};
  case kLaMyocardium:
    return {150, 90, 200};
  case kRaMyocardium:
    return {190, 120, 220};
  case kValvePlane:
    return {200, 200, 200};
  case kVesselWall:
    return {90, 160, 220};
  case kEpicardialFat:
    return {120, 220, 240};
  case kLeftLung:
  case kRightLung:
    return {230, 200, 170};
  case kLiver:
    return {80, 110, 150};
  default:
    return {180, 180, 180};
  }
}

struct View {
  Eigen::Vector3d right, up, toward_viewer;
  std::string title;
};

void draw_view(cv::Mat& img, const data::HeartModel& model, const LabelledFaces& faces,
               const View& v, int x0) {
  const auto& p = model.conductor.points;
  const int w = img.rows * 2 / 3, h = img.rows;
  double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
  for (Eigen::Index i = 0; i < p.cols(); ++i) {
    umin = std::min(umin, p.col(i).dot(v.right)), umax = std::max(umax, p.col(i).dot(v.right));
    vmin = std::min(vmin, p.col(i).dot(v.up)), vmax = std::max(vmax, p.col(i).dot(v.up));
  }
  const double scale = 0.9 * std::min(w / (umax - umin), (h - 40) / (vmax - vmin));
  auto pixel = [&](const Eigen::Vector3d& x) {
    return cv::Point(x0 + static_cast<int>(w / 2 + scale * (x.dot(v.right) - 0.5 * (umin + umax))),
                     static_cast<int>(h / 2 + 20 - scale * (x.dot(v.up) - 0.5 * (vmin + vmax))));
  };
  struct Face {
    double depth;
    int f;
  };
  std::vector<Face> order;
  for (int f = 0; f < faces.size(); ++f) {
    const int a = faces.owner_label[f], b = faces.neighbour_label[f];
    const bool heart_skin = data::is_heart(a) != data::is_heart(b);
    const bool organ = (a == data::kLeftLung || a == data::kRightLung || a == data::kLiver) !=
                       (b == data::kLeftLung || b == data::kRightLung || b == data::kLiver);
    if (b == -1 || heart_skin || organ) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (int k = 0; k < 3; ++k) c += p.col(faces.triangles(k, f));
      order.push_back({c.dot(v.toward_viewer), f});
    }
  }
  // Body surface wireframe first (behind everything), then shaded organs far to near.
  std::stable_sort(order.begin(), order.end(), [&](const Face& a, const Face& b) {
    const bool sa = faces.neighbour_label[a.f] == -1, sb = faces.neighbour_label[b.f] == -1;
    return sa != sb ? sa : a.depth < b.depth;
  });
  for (const auto& [depth, f] : order) {
    cv::Point tri[3];
    Eigen::Vector3d x[3];
    for (int k = 0; k < 3; ++k) {
      x[k] = p.col(faces.triangles(k, f));
      tri[k] = pixel(x[k]);
    }
    const int a = faces.owner_label[f], b = faces.neighbour_label[f];
    if (b == -1) { // body surface: wireframe only
      cv::polylines(img, std::vector<cv::Point>(tri, tri + 3), true, {215, 215, 215}, 1,
                    cv::LINE_AA);
      continue;
    }
    const int region =
        data::is_heart(a)
            ? a
            : (data::is_heart(b)
                   ? b
                   : (b == data::kLeftLung || b == data::kRightLung || b == data::kLiver ? b : a));
    const Eigen::Vector3d n = (x[1] - x[0]).cross(x[2] - x[0]).normalized();
    const double shade = 0.35 + 0.65 * std::abs(n.dot(v.toward_viewer));
    const cv::Scalar c = region_colour(region) * shade;
    cv::fillConvexPoly(img, tri, 3, c, cv::LINE_AA);
  }
  for (const auto& e : model.electrodes) {
    const cv::Point q = pixel(e.position_mm);
    cv::circle(img, q, 6, {0, 0, 230}, -1, cv::LINE_AA);
    cv::putText(img, e.name, q + cv::Point(8, -6), cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 120}, 1,
                cv::LINE_AA);
  }
  cv::putText(img, v.title, {x0 + 15, 28}, cv::FONT_HERSHEY_SIMPLEX, 0.7, {40, 40, 40}, 2,
              cv::LINE_AA);
}

} // namespace

void write_model_preview(const std::filesystem::path& png, const data::HeartModel& model) {
  const LabelledFaces faces = extract_labelled_faces(model.conductor);
  const int h = 900, w = h * 2 / 3;
  cv::Mat img(h, 2 * w, CV_8UC3, cv::Scalar(255, 255, 255));
  // LPS frame: the frontal view looks from the front (-y), patient's left on the image's right.
  draw_view(img, model, faces, {{1, 0, 0}, {0, 0, 1}, {0, -1, 0}, "frontal"}, 0);
  draw_view(img, model, faces, {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}, "left lateral (anterior left)"},
            w);
  if (!cv::imwrite(png.string(), img)) throw FileError(png, "cannot be written");
}

} // namespace beatfield
