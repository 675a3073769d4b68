#include "mechanics/point_locator.hpp"

#include "core/error.hpp"
#include "core/shape_functions.hpp"

#include <CGAL/AABB_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/property_map.h>
#include <Eigen/Dense>
#include <algorithm>
#include <limits>

namespace beatfield::mechanics {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
struct Cell {
  K::Tetrahedron_3 tet;
  int index;
};
using Iterator = std::vector<Cell>::const_iterator;
// Property maps of the AABB primitive: the cell's tetrahedron and one of its points.
struct TetMap {
  using key_type = Iterator;
  using value_type = K::Tetrahedron_3;
  using reference = const K::Tetrahedron_3&;
  using category = boost::readable_property_map_tag;
  friend reference get(TetMap, key_type it) { return it->tet; }
};
struct PointMap {
  using key_type = Iterator;
  using value_type = K::Point_3;
  using reference = const K::Point_3&;
  using category = boost::readable_property_map_tag;
  friend reference get(PointMap, key_type it) { return it->tet.vertex(0); }
};
using Primitive =
    CGAL::AABB_primitive<Iterator, TetMap, PointMap, CGAL::Tag_false, CGAL::Tag_false>;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

Eigen::Vector4d barycentric_of(const TetMesh& m, int c, const Eigen::Vector3d& x) {
  Eigen::Matrix3d A;
  const Eigen::Vector3d p0 = m.points.col(m.cells(0, c));
  for (int k = 0; k < 3; ++k) A.col(k) = m.points.col(m.cells(k + 1, c)) - p0;
  const Eigen::Vector3d l = A.partialPivLu().solve(x - p0);
  return {1 - l.sum(), l(0), l(1), l(2)};
}

} // namespace

struct PointLocator::Tree {
  const TetMesh* mesh;
  std::vector<Cell> cells;
  AabbTree tree;
};

PointLocator::PointLocator(const TetMesh& mesh, const std::vector<int>& labels)
    : tree_(std::make_unique<Tree>()) {
  tree_->mesh = &mesh;
  auto point = [&](int node) {
    const auto p = mesh.points.col(node);
    return K::Point_3(p(0), p(1), p(2));
  };
  for (int c = 0; c < mesh.num_cells(); ++c) {
    if (!labels.empty() && std::find(labels.begin(), labels.end(), mesh.labels[c]) == labels.end())
      continue;
    tree_->cells.push_back({K::Tetrahedron_3(point(mesh.cells(0, c)), point(mesh.cells(1, c)),
                                             point(mesh.cells(2, c)), point(mesh.cells(3, c))),
                            c});
  }
  if (tree_->cells.empty()) throw Error("point location: no cell with the requested labels");
  tree_->tree.insert(tree_->cells.cbegin(), tree_->cells.cend());
  tree_->tree.build();
}

PointLocator::~PointLocator() = default;

PointLocation PointLocator::locate(const Eigen::Vector3d& x, double search_mm) const {
  const TetMesh& m = *tree_->mesh;
  const K::Point_3 q(x(0), x(1), x(2));
  std::vector<Iterator> hits;
  tree_->tree.all_intersected_primitives(q, std::back_inserter(hits));
  PointLocation best;
  double best_min = -std::numeric_limits<double>::infinity();
  for (const Iterator& it : hits) {
    const Eigen::Vector4d l = barycentric_of(m, it->index, x);
    if (l.minCoeff() > best_min) best_min = l.minCoeff(), best = {it->index, l, 0.0};
  }
  if (best.cell >= 0) return best;
  // Outside every cell: the nearest cell among those whose boxes reach within search_mm.
  const CGAL::Bbox_3 box(x(0) - search_mm, x(1) - search_mm, x(2) - search_mm, x(0) + search_mm,
                         x(1) + search_mm, x(2) + search_mm);
  tree_->tree.all_intersected_primitives(box, std::back_inserter(hits));
  double best_d2 = search_mm * search_mm;
  for (const Iterator& it : hits) {
    const double d2 = CGAL::squared_distance(q, it->tet);
    if (d2 <= best_d2) best_d2 = d2, best.cell = it->index;
  }
  if (best.cell < 0) return best;
  Eigen::Vector4d l = barycentric_of(m, best.cell, x).cwiseMax(0.0);
  best.barycentric = l / l.sum();
  best.distance_mm = std::sqrt(best_d2);
  return best;
}

Eigen::VectorXd shape_values(const TetMesh& mesh, const PointLocation& at) {
  return tet_shape(mesh.order(), at.barycentric.tail<3>());
}

Eigen::MatrixXd shape_gradients(const TetMesh& mesh, const PointLocation& at) {
  const Eigen::MatrixXd dxi = tet_shape_gradients(mesh.order(), at.barycentric.tail<3>());
  // Straight-sided cell: dX/dxi from the vertices, constant over the cell.
  Eigen::Matrix3d J;
  const Eigen::Vector3d p0 = mesh.points.col(mesh.cells(0, at.cell));
  for (int k = 0; k < 3; ++k) J.col(k) = mesh.points.col(mesh.cells(k + 1, at.cell)) - p0;
  return dxi * J.inverse();
}

} // namespace beatfield::mechanics
