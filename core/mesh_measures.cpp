#include "core/mesh_measures.hpp"

#include "core/reference_values.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace beatfield {
namespace {

// det J at every point of the degree-3 rule: exact volume for P2 (det J is cubic).
template <class F> void for_each_det(const TetMesh& mesh, int cell, F f) {
  const auto& ref = tet_reference_values(mesh.order(), 3);
  const Eigen::MatrixX3d X = cell_coordinates(mesh, cell);
  for (int q = 0; q < ref.rule->size(); ++q) {
    const Eigen::Matrix3d J = X.transpose() * ref.dN[q];
    f(J.determinant(), ref.rule->weights[q]);
  }
}

} // namespace

double cell_volume(const TetMesh& mesh, int cell) {
  double v = 0;
  for_each_det(mesh, cell, [&](double det, double w) { v += det * w; });
  return v;
}

std::map<int, double> volume_per_label(const TetMesh& mesh) {
  std::map<int, double> v;
  for (int c = 0; c < mesh.num_cells(); ++c) v[mesh.labels[c]] += cell_volume(mesh, c);
  return v;
}

CellQuality cell_quality(const TetMesh& mesh, int cell) {
  Eigen::Vector3d p[4];
  for (int k = 0; k < 4; ++k) p[k] = mesh.points.col(mesh.cells(k, cell));
  return tet_quality(p);
}

CellQuality tet_quality(const Eigen::Vector3d (&p)[4]) {
  // Outward (for positive orientation) normals of the faces opposite each vertex.
  static constexpr int face[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  Eigen::Vector3d n[4];
  double area_sum = 0;
  for (int f = 0; f < 4; ++f) {
    n[f] = (p[face[f][1]] - p[face[f][0]]).cross(p[face[f][2]] - p[face[f][0]]);
    area_sum += 0.5 * n[f].norm();
  }
  const Eigen::Vector3d a = p[1] - p[0], b = p[2] - p[0], c = p[3] - p[0];
  const double vol6 = std::abs(a.dot(b.cross(c)));
  CellQuality q{0, 0};
  if (vol6 == 0 || area_sum == 0) return q;
  // The dihedral angle along the edge shared by faces i and j is pi minus the angle of their
  // normals.
  double min_angle = std::numbers::pi;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      const double cosv = std::clamp(-n[i].dot(n[j]) / (n[i].norm() * n[j].norm()), -1.0, 1.0);
      min_angle = std::min(min_angle, std::acos(cosv));
    }
  q.min_dihedral_deg = min_angle * 180.0 / std::numbers::pi;
  const double inradius = 3.0 * (vol6 / 6.0) / area_sum;
  const double circumradius =
      (a.squaredNorm() * b.cross(c) + b.squaredNorm() * c.cross(a) + c.squaredNorm() * a.cross(b))
          .norm() /
      (2.0 * vol6);
  q.radius_ratio = 3.0 * inradius / circumradius;
  return q;
}

MeshQuality mesh_quality(const TetMesh& mesh, double sliver_deg) {
  MeshQuality m;
  const int n = mesh.num_cells();
  if (n == 0) return m;
  double min_d = 180, min_r = 1, sum_d = 0, sum_r = 0;
  std::vector<char> inverted(n, 0), sliver(n, 0);
#pragma omp parallel for reduction(min : min_d, min_r) reduction(+ : sum_d, sum_r)
  for (int c = 0; c < n; ++c) {
    const CellQuality q = cell_quality(mesh, c);
    min_d = std::min(min_d, q.min_dihedral_deg);
    min_r = std::min(min_r, q.radius_ratio);
    sum_d += q.min_dihedral_deg;
    sum_r += q.radius_ratio;
    sliver[c] = q.min_dihedral_deg < sliver_deg;
    for_each_det(mesh, c, [&](double det, double) { inverted[c] |= det <= 0; });
  }
  m.min_dihedral_deg = min_d;
  m.min_radius_ratio = min_r;
  m.mean_dihedral_deg = sum_d / n;
  m.mean_radius_ratio = sum_r / n;
  for (int c = 0; c < n; ++c) {
    if (inverted[c]) m.inverted_cells.push_back(c);
    if (sliver[c]) m.slivers.push_back(c);
  }
  return m;
}

double mean_edge_mm(const TetMesh& m) {
  double sum = 0;
  for (int c = 0; c < m.num_cells(); ++c)
    for (const auto& e : kTetEdges)
      sum += (m.points.col(m.cells(e[0], c)) - m.points.col(m.cells(e[1], c))).norm();
  return m.num_cells() ? sum / (6.0 * m.num_cells()) : 0.0;
}

} // namespace beatfield
