#pragma once
#include "core/tet_mesh.hpp"

#include <Eigen/Core>
#include <utility>
#include <vector>

namespace beatfield {

// A closed cavity surface of 6-node triangles oriented out of the cavity. Node ids below
// num_mesh_points are mesh nodes; the others are virtual lid nodes, each a weighted mean of mesh
// nodes (lid centre and spoke midpoints), so the lids move with their rims.
struct CavitySurface {
  IndexMatrix triangles;
  int num_mesh_points = 0;
  std::vector<std::vector<std::pair<int, double>>> virtual_nodes;
};

// 6-node triangles with the opposite orientation.
IndexMatrix reversed_triangles(const IndexMatrix& triangles);

// The wall (6-node triangles oriented out of the cavity) closed by one flat fan lid per boundary
// loop, centred at the mean of the loop's vertices.
CavitySurface close_cavity(const IndexMatrix& wall, int num_mesh_points);
// The same with the openings given: per opening its rim as (from, to, midpoint) columns, the
// wall's directed boundary edges (needed where two openings touch at a vertex, which the loop
// search of the overload above cannot separate).
CavitySurface close_cavity(const IndexMatrix& wall, int num_mesh_points,
                           const std::vector<IndexMatrix>& rims);

// Positions of the mesh nodes followed by the virtual nodes.
Eigen::Matrix3Xd cavity_points(const CavitySurface& cavity, const Eigen::Matrix3Xd& x);

// Enclosed volume (mm^3) V = 1/3 int x.n da, exact for the quadratic geometry (degree 4
// quadrature). dV_dx (optional, 3 per mesh node) receives dV/dx = int N n da, pulled back from the
// virtual nodes to the mesh nodes.
double cavity_volume_mm3(const CavitySurface& cavity, const Eigen::Matrix3Xd& x,
                         Eigen::VectorXd* dV_dx = nullptr);

} // namespace beatfield
