#include "test_helpers.hpp"

#include "studies/model_cache.hpp"
#include "studies/study_schema.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

namespace beatfield::test {

const data::HeartModel& coarse_model() {
  static const data::HeartModel model =
      cached_model(Config::resolve(study_schema(), "",
                                   {"model.preset=coarse",
                                    std::string("model.cache_dir=") + BEATFIELD_TEST_CACHE}),
                   true);
  return model;
}

ep::CellTrace rice_test_calcium(double peak_uM) {
  ep::CellTrace beat;
  const double t1 = 20.0, t2 = 110.0, t_peak = std::log(t2 / t1) * t1 * t2 / (t2 - t1);
  const double norm = std::exp(-t_peak / t2) - std::exp(-t_peak / t1);
  for (int k = 0; k <= 10000; ++k) {
    const double t = 0.1 * k, s = std::max(t - 5.0, 0.0);
    const double ca = 0.09 + (peak_uM - 0.09) * (std::exp(-s / t2) - std::exp(-s / t1)) / norm;
    beat.t_ms.push_back(t), beat.v_mV.push_back(0), beat.cai_mM.push_back(1e-3 * ca);
  }
  return beat;
}

std::filesystem::path temp_dir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string id = info ? std::string(info->test_suite_name()) + "." + info->name() : "test";
  const auto dir = std::filesystem::temp_directory_path() / "beatfield-tests" / (id + "-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TetMesh perturbed_box(int n, double fraction, unsigned seed) {
  TetMesh m = make_box_mesh(1, 1, 1, n, n, n);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-fraction / n, fraction / n);
  for (int i = 0; i < m.num_points(); ++i)
    for (int d = 0; d < 3; ++d)
      if (m.points(d, i) > 1e-12 && m.points(d, i) < 1 - 1e-12) m.points(d, i) += u(rng);
  return m;
}

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
}

double point_triangle_distance(const Eigen::Vector3d& x, const Eigen::Vector3d& a,
                               const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  // Minimise |a + s (b - a) + t (c - a) - x| over the triangle: the unconstrained minimum when
  // it lies inside, else the nearest of the three edges.
  const Eigen::Vector3d e0 = b - a, e1 = c - a, d = a - x;
  Eigen::Matrix2d G;
  G << e0.dot(e0), e0.dot(e1), e0.dot(e1), e1.dot(e1);
  const Eigen::Vector2d st = G.ldlt().solve(Eigen::Vector2d(-e0.dot(d), -e1.dot(d)));
  if (st.minCoeff() >= 0 && st.sum() <= 1) return (d + st[0] * e0 + st[1] * e1).norm();
  auto segment = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
    const double t = std::clamp((x - p).dot(q - p) / (q - p).squaredNorm(), 0.0, 1.0);
    return (p + t * (q - p) - x).norm();
  };
  return std::min({segment(a, b), segment(b, c), segment(c, a)});
}

} // namespace beatfield::test
