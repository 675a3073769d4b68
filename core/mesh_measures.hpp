#pragma once
#include "core/tet_mesh.hpp"

#include <map>
#include <vector>

namespace beatfield {

// Volume of one cell in mm^3; signed (negative when inverted). Quadratic cells are integrated
// exactly (det J is a cubic polynomial on a curved 10-node tet).
double cell_volume(const TetMesh& mesh, int cell);
std::map<int, double> volume_per_label(const TetMesh& mesh);

// Quality of the straight tet through the four vertices of a cell.
struct CellQuality {
  double min_dihedral_deg; // 70.53 for the regular tet, 0 for a flat one
  double radius_ratio;     // 3 * inradius / circumradius: 1 regular, 0 degenerate
};
CellQuality cell_quality(const TetMesh& mesh, int cell);
CellQuality tet_quality(const Eigen::Vector3d (&p)[4]); // the same for four points

// Mean length of the cells' six vertex-to-vertex edges (mm), each cell counting its own.
double mean_edge_mm(const TetMesh& mesh);

struct MeshQuality {
  double min_dihedral_deg = 0, mean_dihedral_deg = 0;
  double min_radius_ratio = 0, mean_radius_ratio = 0;
  std::vector<int> inverted_cells; // det J <= 0 at some quadrature point (all points for P2)
  std::vector<int> slivers;        // cells with a dihedral angle under `sliver_deg`
};
constexpr double kQualityBarDeg = 5; // the built-in model's bar on the minimum dihedral angle
MeshQuality mesh_quality(const TetMesh& mesh, double sliver_deg = kQualityBarDeg);

} // namespace beatfield
