#pragma once
#include "core/assembly.hpp"
#include "mechanics/solid_problem.hpp"

#include <Eigen/Core>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace beatfield {

// Per triangle: the cell that owns it and the position of each of its 6 nodes in that cell, so
// surface terms can be added through the cells' sparsity pattern. Throws naming `surface` when a
// triangle is not a face of any cell.
using TriangleOwners = std::vector<std::pair<int, Eigen::Matrix<int, 6, 1>>>;
TriangleOwners triangle_owners(const TetMesh& mesh, const IndexMatrix& triangles,
                               const std::string& surface);

// n da of a 6-node triangle at every quadrature point (degree 4, exact for the quadratic
// geometry): the area-weighted normal x,1 x x,2 times the weight, with the shape values.
struct SurfacePointData {
  Eigen::Matrix<double, 6, 1> N;
  Eigen::Vector3d normal_area; // (x,1 x x,2) w
  Eigen::Vector3d t1, t2;      // x,1 and x,2
  Eigen::Matrix<double, 6, 2> dN;
  double weight = 0;
};
std::vector<SurfacePointData> surface_points(const Eigen::Matrix<double, 3, 6>& x);

// A 6-node triangle's 18 x 18 displacement block as its owner cell's element matrix
// (kSolidDofs per node, zero elsewhere): surface terms go through the cells' sparsity pattern.
void scatter_triangle_block(const Eigen::Matrix<int, 6, 1>& local,
                            const Eigen::Matrix<double, 18, 18>& Kt, Eigen::MatrixXd& Ke);

// Follower pressure p (kPa) on the surface at current positions x: residual += p int N n da and,
// if K is given, its consistent (unsymmetric) tangent.
void add_pressure_load(const LoadedSurface& surface, const TriangleOwners& owners,
                       const Eigen::Matrix3Xd& x, double pressure_kPa,
                       const SparsityPattern& pattern, Eigen::VectorXd& residual, SparseMatrix* K);

// Linear spring and dashpot matrices of a Robin condition on the reference surface.
void add_robin_matrices(const TetMesh& mesh, const RobinCondition& robin,
                        const TriangleOwners& owners, const SparsityPattern& pattern,
                        SparseMatrix& stiffness, SparseMatrix& damping);

// Matrices and vectors below have kSolidDofs entries per node (surface terms touch the
// displacement only).

// Consistent P2 mass matrix with density(cell) in mg/mm^3.
SparseMatrix consistent_mass_matrix(const TetMesh& mesh, const SparsityPattern& pattern,
                                    const std::function<double(int cell)>& density);

} // namespace beatfield
