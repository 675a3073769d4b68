// Flip repair of tangled tets: a 3-2 flip with an exact answer, and where nothing can be flipped.
#include "torso/layer_flips.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <gtest/gtest.h>
#include <map>

using namespace beatfield;
using torso::Tet;

namespace {

double signed_volume(const Eigen::Matrix3Xd& x, const Tet& t) {
  return (x.col(t[1]) - x.col(t[0]))
             .dot((x.col(t[2]) - x.col(t[0])).cross(x.col(t[3]) - x.col(t[0]))) /
         6.0;
}

// Faces that belong to one tet of the set, as sorted triples.
std::vector<std::array<int, 3>> boundary(const std::vector<Tet>& tets) {
  std::map<std::array<int, 3>, int> count;
  for (const Tet& t : tets)
    for (int f = 0; f < 4; ++f) {
      std::array<int, 3> k{};
      for (int i = 0, n = 0; i < 4; ++i)
        if (i != f) k[static_cast<size_t>(n++)] = t[static_cast<size_t>(i)];
      std::sort(k.begin(), k.end());
      ++count[k];
    }
  std::vector<std::array<int, 3>> out;
  for (const auto& [k, n] : count)
    if (n == 1) out.push_back(k);
  return out;
}

// Triangle a, b, c in z = 0 (counter-clockwise seen from +z), d above and e below it.
Eigen::Matrix3Xd bipyramid(double apex_x) {
  Eigen::Matrix3Xd x(3, 5);
  x.col(0) << 1, 0, 0;
  x.col(1) << -0.5, 0.8660254037844386, 0;
  x.col(2) << -0.5, -0.8660254037844386, 0;
  x.col(3) << apex_x, 0, 1;
  x.col(4) << apex_x, 0, -1;
  return x;
}

} // namespace

TEST(LayerFlips, ThreeTetsAroundAnEdgeOutsideTheirRingBecomeTheTwoOfTheBipyramid) {
  // The apexes' edge passes beyond vertex a (x = 1.2 > 1), outside the ring: two of the three
  // tets around it are inverted; the two tets on the triangle abc fill the same bipyramid and are
  // both valid.
  const Eigen::Matrix3Xd x = bipyramid(1.2);
  std::vector<Tet> tets{{3, 4, 1, 0}, {3, 4, 2, 1}, {3, 4, 0, 2}};
  double before = 0;
  int inverted = 0;
  for (const Tet& t : tets) before += signed_volume(x, t), inverted += signed_volume(x, t) <= 0;
  ASSERT_EQ(inverted, 2); // those on the ring edges a-b and c-a, beside which the edge passes
  const std::vector<std::array<int, 3>> faces = boundary(tets);

  const torso::FlipReport r = torso::repair_by_flips(x, tets, 1.0, 10);
  EXPECT_EQ(r.flips, 1);
  EXPECT_EQ(r.bad_left, 0);
  ASSERT_EQ(tets.size(), 2u);
  double after = 0;
  for (const Tet& t : tets) {
    EXPECT_GT(signed_volume(x, t), 0);
    after += signed_volume(x, t);
  }
  // The bipyramid's volume: the triangle's area (3 sqrt(3) / 4) times its height 2, over 3.
  EXPECT_NEAR(after, 3 * std::sqrt(3.0) / 4 * 2 / 3, 1e-14);
  EXPECT_NEAR(after, before, 1e-14);
  EXPECT_EQ(boundary(tets), faces);
}

TEST(LayerFlips, ValidTetsAreLeftAndAnUnflippableOneIsReported) {
  // Valid already (the apexes' edge inside the triangle): nothing to do.
  const Eigen::Matrix3Xd inside = bipyramid(0.1);
  std::vector<Tet> ring{{3, 4, 1, 0}, {3, 4, 2, 1}, {3, 4, 0, 2}};
  const std::vector<Tet> unchanged = ring;
  torso::FlipReport r = torso::repair_by_flips(inside, ring, 1.0, 10);
  EXPECT_EQ(r.flips, 0);
  EXPECT_EQ(ring, unchanged);
  // One inverted tet alone has only boundary faces and edges: it stays, and is counted.
  std::vector<Tet> lone{{0, 2, 1, 3}};
  r = torso::repair_by_flips(inside, lone, 1.0, 10);
  EXPECT_EQ(r.flips, 0);
  EXPECT_EQ(r.bad_left, 1);
}
