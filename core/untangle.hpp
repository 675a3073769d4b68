#pragma once
#include "core/tet_mesh.hpp"

#include <Eigen/Core>
#include <vector>

namespace beatfield {

struct UntangleReport {
  int sweeps = 0;           // passes that changed something
  int nodes_changed = 0;    // distinct nodes whose displacement was replaced
  double max_change_mm = 0; // largest replacement
  int flat_cells_left = 0;  // still below the volume ratio after the sweeps, but not inverted
  int smoothings = 0;       // untangle_or_smooth: neighbourhoods smoothed (0: sweeps sufficed)
};

// A cell below this fraction of its reference volume counts as flat.
constexpr double kFlatVolumeRatio = 0.02;

// A displacement interpolated from another mesh (coarser, or meeting this one only near its
// boundary) can flip slivers of a fine P1 mesh that no smooth motion would flip. Where a checked
// cell's moved volume falls below `min_volume_ratio` of its reference volume, the displacement of
// its movable vertices is replaced by the value at the vertex of the least-squares affine fit to
// their neighbours' displacements (exact for affine motions, and an affine motion with det F > 0
// keeps every cell's orientation), sweep after sweep; a cell still flat after three sweeps (a flat
// cell across a kink of the motion, whose corners each sit at their own fits) gets one affine fit
// of its whole neighbourhood at all its movable corners. Cells still flat after `max_sweeps` are
// left (and counted) when they keep a positive volume; Error naming the cell and its label when
// one stays inverted.
UntangleReport untangle_displacement(const TetMesh& mesh, const std::vector<int>& checked_cells,
                                     const std::vector<char>& movable, Eigen::Matrix3Xd& u_mm,
                                     double min_volume_ratio = kFlatVolumeRatio,
                                     int max_sweeps = 30);

// untangle_displacement (at kFlatVolumeRatio), and where a cell stays inverted after
// `max_sweeps`, its neighbourhood smoothed (smooth_displacement over 2, 4, 8, ... node rings
// about the inverted cells' corners) and untangled again, up to `smoothings` times: the sweeps'
// single-node fits can chase each other around a crumpled patch of the motion. Error naming the
// cell when one stays inverted after the last.
UntangleReport untangle_or_smooth(const TetMesh& mesh, const std::vector<int>& checked_cells,
                                  const std::vector<char>& movable, Eigen::Matrix3Xd& u_mm,
                                  int smoothings = 3, int max_sweeps = 30);

// The displacement of the movable nodes within `rings` node rings (through `cells`) of `seeds`
// replaced, in `sweeps` Gauss-Seidel passes, by the value at each node of the least-squares
// affine fit to its neighbours': affine motions are left alone, a fold of the motion narrower
// than the region is smoothed out, the nodes outside hold the region's boundary values.
UntangleReport smooth_displacement(const TetMesh& mesh, const std::vector<int>& cells,
                                   const std::vector<char>& movable, const std::vector<int>& seeds,
                                   int rings, Eigen::Matrix3Xd& u_mm, int sweeps = 10);

} // namespace beatfield
