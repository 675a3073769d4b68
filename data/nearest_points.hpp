#pragma once
#include <Eigen/Core>
#include <memory>

namespace beatfield::data {

// Nearest-point queries on a fixed point cloud (CGAL kd-tree).
class NearestPoints {
public:
  explicit NearestPoints(const Eigen::Matrix3Xd& points);
  ~NearestPoints();
  int nearest(const Eigen::Vector3d& x) const; // index into the constructor's points

private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
};

} // namespace beatfield::data
