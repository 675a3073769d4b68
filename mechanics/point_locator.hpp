#pragma once
#include "core/tet_mesh.hpp"

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace beatfield::mechanics {

// Where a point lies in a tet mesh: its cell and barycentric coordinates (of the cell's four
// vertices; the mesh is straight-sided in the configuration it was built from).
struct PointLocation {
  int cell = -1;
  Eigen::Vector4d barycentric = Eigen::Vector4d::Zero();
  double distance_mm = 0; // 0 inside; else the distance to the nearest cell
};

// Point location in the cells of a tet mesh (P1 or P2) with a CGAL AABB tree over the cells,
// optionally restricted to cells with the given labels. Built once; queries are thread-safe.
class PointLocator {
public:
  explicit PointLocator(const TetMesh& mesh, const std::vector<int>& labels = {});
  ~PointLocator();
  // The cell containing x (the one with the largest smallest barycentric where cells share a
  // face); a point outside every cell takes the nearest cell within search_mm, its barycentrics
  // clamped to [0, 1] and renormalised. Cell -1 when nothing lies within search_mm.
  PointLocation locate(const Eigen::Vector3d& x, double search_mm) const;

private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
};

// Values of the mesh's shape functions at a location: 4 or 10 values.
Eigen::VectorXd shape_values(const TetMesh& mesh, const PointLocation& at);
// Gradients dN/dX (nodes_per_cell x 3) at a location, in the mesh's coordinates.
Eigen::MatrixXd shape_gradients(const TetMesh& mesh, const PointLocation& at);

} // namespace beatfield::mechanics
