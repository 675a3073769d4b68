// Which nodes of the heart's solid the ventricular unloading moves.
#include "core/tet_mesh.hpp"
#include "data/model_labels.hpp"
#include "studies/heart_inflation.hpp"

#include <gtest/gtest.h>

namespace beatfield {
namespace {

// A P2 block whose cells left of x = 1.5 are LV myocardium and the rest LA myocardium: a node
// moves exactly when no LA cell touches it.
TEST(HeartInflation, VentricularNodesAreThoseNoAtrialCellTouches) {
  TetMesh m = make_quadratic(make_box_mesh(3, 1, 1, 3, 1, 1));
  m.labels.resize(m.num_cells());
  std::vector<char> touches_atrium(m.num_points(), 0);
  for (int c = 0; c < m.num_cells(); ++c) {
    double x = 0;
    for (int a = 0; a < 4; ++a) x += 0.25 * m.points(0, m.cells(a, c));
    m.labels[c] = x < 1.5 ? data::kLvMyocardium : data::kLaMyocardium;
    if (m.labels[c] == data::kLaMyocardium)
      for (int a = 0; a < 10; ++a) touches_atrium[m.cells(a, c)] = 1;
  }
  const std::vector<char> moves = ventricular_nodes(m);
  int moving = 0;
  for (int i = 0; i < m.num_points(); ++i) {
    EXPECT_EQ(moves[i], !touches_atrium[i]) << i;
    moving += moves[i];
  }
  EXPECT_GT(moving, 0);
  EXPECT_LT(moving, m.num_points());
  for (int i = 0; i < m.num_points(); ++i) // the shared plane x = 1 is held, x = 0 moves
    if (m.points(0, i) < 1e-9) EXPECT_TRUE(moves[i]) << i;
}

} // namespace
} // namespace beatfield
