#pragma once
#include <Eigen/Core>
#include <array>
#include <vector>

namespace beatfield::torso {

using Tet = std::array<int, 4>; // node ids, positively oriented when valid

struct FlipReport {
  int flips = 0;    // flips applied
  int bad_left = 0; // tets still inverted or below the dihedral bound
};

// Mends inverted and flat tets of a tet set (the carried pericardial layer, where the heart slides
// along the wall) by flips that keep every face and edge of the set's boundary: 2-3 flips of
// interior faces and removals of interior edges (an edge whose ring of n = 3..7 tets is closed,
// replaced by the 2(n - 2) tets of a fan triangulation of the ring; n = 3 is the 3-2 flip). Each
// flip is taken only if it raises the smallest quality (signed volume over the cube of the rms
// edge, 1 for the regular tet) of the tets it touches, so it never makes the worst tet worse; a
// face or edge that exists elsewhere is never created. The nodes do not move and the total signed
// volume is unchanged (a flip's new tets fill the same polyhedron). At most `max_flips` flips.
FlipReport repair_by_flips(const Eigen::Matrix3Xd& points_mm, std::vector<Tet>& tets,
                           double min_dihedral_deg, int max_flips);

} // namespace beatfield::torso
