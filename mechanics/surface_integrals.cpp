#include "mechanics/surface_integrals.hpp"

#include "core/error.hpp"
#include "core/quadrature.hpp"
#include "core/shape_functions.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <omp.h>

namespace beatfield {
namespace {

Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& a) {
  Eigen::Matrix3d A;
  A << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return A;
}

} // namespace

void scatter_triangle_block(const Eigen::Matrix<int, 6, 1>& local,
                            const Eigen::Matrix<double, 18, 18>& Kt, Eigen::MatrixXd& Ke) {
  Ke.setZero(10 * kSolidDofs, 10 * kSolidDofs);
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b)
      Ke.block<3, 3>(kSolidDofs * local[a], kSolidDofs * local[b]) = Kt.block<3, 3>(3 * a, 3 * b);
}

TriangleOwners triangle_owners(const TetMesh& mesh, const IndexMatrix& tri,
                               const std::string& name) {
  std::vector<std::vector<int>> cells_of(mesh.num_points());
  for (int c = 0; c < mesh.num_cells(); ++c)
    for (int a = 0; a < 4; ++a) cells_of[mesh.cells(a, c)].push_back(c);
  if (tri.rows() != 6) throw Error("mechanics: surface '" + name + "' must have 6-node triangles");
  TriangleOwners owners(tri.cols());
  for (int t = 0; t < tri.cols(); ++t) {
    int owner = -1;
    for (int c : cells_of.at(tri(0, t))) {
      const auto col = mesh.cells.col(c);
      auto has = [&](int n) { return std::find(col.data(), col.data() + 4, n) != col.data() + 4; };
      if (has(tri(1, t)) && has(tri(2, t))) owner = c;
    }
    if (owner < 0)
      throw Error("mechanics: triangle " + std::to_string(t) + " of surface '" + name +
                  "' is not a face of the mesh");
    owners[t].first = owner;
    for (int a = 0; a < 6; ++a) {
      const auto col = mesh.cells.col(owner);
      const int* p = std::find(col.data(), col.data() + 10, tri(a, t));
      if (p == col.data() + 10)
        throw Error("mechanics: triangle " + std::to_string(t) + " of surface '" + name +
                    "' has a midpoint that is not its cell's");
      owners[t].second[a] = static_cast<int>(p - col.data());
    }
  }
  return owners;
}

std::vector<SurfacePointData> surface_points(const Eigen::Matrix<double, 3, 6>& x) {
  const QuadratureRule& rule = triangle_quadrature(4);
  std::vector<SurfacePointData> pts(rule.size());
  for (int q = 0; q < rule.size(); ++q) {
    const Eigen::Vector2d xi = rule.points[q].head<2>();
    SurfacePointData& p = pts[q];
    p.N = triangle_shape(2, xi);
    p.dN = triangle_shape_gradients(2, xi);
    p.t1 = x * p.dN.col(0);
    p.t2 = x * p.dN.col(1);
    p.weight = rule.weights[q];
    p.normal_area = p.t1.cross(p.t2) * p.weight;
  }
  return pts;
}

void add_pressure_load(const LoadedSurface& s, const TriangleOwners& owners,
                       const Eigen::Matrix3Xd& x, double p, const SparsityPattern& pattern,
                       Eigen::VectorXd& residual, SparseMatrix* K) {
  const int nt = static_cast<int>(s.triangles.cols());
  std::vector<Eigen::VectorXd> partial(omp_get_max_threads());
#pragma omp parallel
  {
    Eigen::VectorXd& r = partial[omp_get_thread_num()];
    r.setZero(residual.size());
    Eigen::MatrixXd Ke;
#pragma omp for schedule(static)
    for (int t = 0; t < nt; ++t) {
      Eigen::Matrix<double, 3, 6> xt;
      for (int a = 0; a < 6; ++a) xt.col(a) = x.col(s.triangles(a, t));
      Eigen::Matrix<double, 18, 18> Kt = Eigen::Matrix<double, 18, 18>::Zero();
      for (const SurfacePointData& q : surface_points(xt)) {
        for (int a = 0; a < 6; ++a)
          r.segment<3>(kSolidDofs * s.triangles(a, t)) += p * q.N[a] * q.normal_area;
        if (!K) continue;
        // d(x,1 x x,2)/dx_b = dN_b/dxi2 [x,1]x - dN_b/dxi1 [x,2]x
        for (int b = 0; b < 6; ++b) {
          const Eigen::Matrix3d dn =
              q.weight * (q.dN(b, 1) * cross_matrix(q.t1) - q.dN(b, 0) * cross_matrix(q.t2));
          for (int a = 0; a < 6; ++a) Kt.block<3, 3>(3 * a, 3 * b) += p * q.N[a] * dn;
        }
      }
      if (!K) continue;
      scatter_triangle_block(owners[t].second, Kt, Ke);
      pattern.add(*K, owners[t].first, Ke);
    }
  }
  for (const auto& r : partial) residual += r;
}

void add_robin_matrices(const TetMesh& mesh, const RobinCondition& robin,
                        const TriangleOwners& owners, const SparsityPattern& pattern,
                        SparseMatrix& stiffness, SparseMatrix& damping) {
  const auto& tri = robin.surface.triangles;
  Eigen::MatrixXd Ke;
  for (int t = 0; t < tri.cols(); ++t) {
    Eigen::Matrix<double, 3, 6> X;
    for (int a = 0; a < 6; ++a) X.col(a) = mesh.points.col(tri(a, t));
    Eigen::Matrix<double, 18, 18> Ks = Eigen::Matrix<double, 18, 18>::Zero(), Cs = Ks;
    for (const SurfacePointData& q : surface_points(X)) {
      const double dA = q.normal_area.norm();
      const Eigen::Vector3d Nn = q.normal_area / dA;
      const Eigen::Matrix3d nn = Nn * Nn.transpose(), tt = Eigen::Matrix3d::Identity() - nn;
      const Eigen::Matrix3d k =
          robin.normal_stiffness_kPa_per_mm * nn + robin.tangential_stiffness_kPa_per_mm * tt;
      const Eigen::Matrix3d c =
          robin.normal_damping_kPa_ms_per_mm * nn + robin.tangential_damping_kPa_ms_per_mm * tt;
      for (int a = 0; a < 6; ++a)
        for (int b = 0; b < 6; ++b) {
          Ks.block<3, 3>(3 * a, 3 * b) += dA * q.N[a] * q.N[b] * k;
          Cs.block<3, 3>(3 * a, 3 * b) += dA * q.N[a] * q.N[b] * c;
        }
    }
    scatter_triangle_block(owners[t].second, Ks, Ke);
    pattern.add(stiffness, owners[t].first, Ke);
    scatter_triangle_block(owners[t].second, Cs, Ke);
    pattern.add(damping, owners[t].first, Ke);
  }
}

SparseMatrix consistent_mass_matrix(const TetMesh& mesh, const SparsityPattern& pattern,
                                    const std::function<double(int)>& density) {
  const QuadratureRule& rule = tet_quadrature(4); // N_a N_b det(J) on curved cells
  std::vector<Eigen::VectorXd> N(rule.size());
  std::vector<Eigen::MatrixXd> dN(rule.size());
  for (int q = 0; q < rule.size(); ++q) {
    N[q] = tet_shape(2, rule.points[q]);
    dN[q] = tet_shape_gradients(2, rule.points[q]);
  }
  SparseMatrix M = pattern.zero_matrix();
  pattern.assemble(M, [&](int c, Eigen::MatrixXd& Me) {
    Eigen::Matrix<double, 3, 10> X;
    for (int a = 0; a < 10; ++a) X.col(a) = mesh.points.col(mesh.cells(a, c));
    const double rho = density(c);
    for (int q = 0; q < rule.size(); ++q) {
      const double w = rule.weights[q] * (X * dN[q]).determinant() * rho;
      for (int a = 0; a < 10; ++a)
        for (int b = 0; b < 10; ++b)
          for (int i = 0; i < 3; ++i)
            Me(kSolidDofs * a + i, kSolidDofs * b + i) += w * N[q][a] * N[q][b];
    }
  });
  return M;
}

} // namespace beatfield
