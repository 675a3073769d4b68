// When Newton gives up, on residual sequences (mN over a 1 mN tolerance) that the coarse heart's
// unloading printed (December 2026): two load increments that diverged and three solves that
// converged after the residual rose.
#include "mechanics/newton_progress.hpp"

#include <gtest/gtest.h>
#include <vector>

namespace beatfield {
namespace {

// The iteration at which `progress` stops on `residuals` (-1 if it never does before the end or
// convergence), and why.
std::pair<int, std::string> stop_of(NewtonProgress progress, const std::vector<double>& residuals) {
  for (int it = 0; it < static_cast<int>(residuals.size()); ++it) {
    const std::string why = progress.update(it, residuals[it]);
    if (residuals[it] <= 1) return {-1, ""};
    if (!why.empty()) return {it, why};
  }
  return {-1, ""};
}

const NewtonProgress kDefault(8, 10, 3);

TEST(NewtonProgress, DivergingIncrementsStopAtTheirThirdIterationAboveTenTimesTheLowest) {
  // The full increment 0.75 -> 1 of the diastatic pressures: each repeated value is a stale step
  // refused and the same point refactorized.
  const std::vector<double> full = {138,  138,     8277,    8277,    7239,
                                    7239, 4.081e5, 4.081e5, 3.282e5, 3.282e5};
  const auto [at, why] = stop_of(kDefault, full);
  EXPECT_EQ(at, 4);
  EXPECT_NE(why.find("diverging"), std::string::npos) << why;
  // Without the divergence test only the stall ends it, five iterations (three factorizations)
  // later.
  const auto [stalled_at, stalled] = stop_of(NewtonProgress(8, 10, 1000), full);
  EXPECT_EQ(stalled_at, 9);
  EXPECT_NE(stalled.find("stalled"), std::string::npos) << stalled;
  const std::vector<double> half = {46.90, 46.90, 2744,  2744,  1010,
                                    1010,  350.1, 255.2, 255.2, 94.33};
  EXPECT_EQ(stop_of(kDefault, half).first, 4);
}

TEST(NewtonProgress, SolvesThatRoseAndConvergedGoOn) {
  for (const std::vector<double>& converged : std::vector<std::vector<double>>{
           {15.92, 15.92, 30.95, 30.95, 10.42, 6.336, 4.579, 2.824, 2.329, 1.964, 0.979},
           {69.40, 4.895, 2.381, 2.381, 2.232, 1.787, 1.258, 0.600},
           {3.769, 8.520, 6.970, 1.201, 1.201, 0.1045}})
    EXPECT_EQ(stop_of(kDefault, converged).first, -1) << converged.front();
}

TEST(NewtonProgress, EightIterationsWithoutHalvingStall) {
  // Halved at iteration 2 (40 < 100 / 2), then never below 20: stalled at 2 + 8.
  std::vector<double> cycling = {500, 100, 40, 39, 38, 37, 36, 35, 34, 33, 32, 31};
  const auto [at, why] = stop_of(kDefault, cycling);
  EXPECT_EQ(at, 10);
  EXPECT_NE(why.find("stalled"), std::string::npos) << why;
  // The start does not count: a coupled step starts low and its first step loads it.
  EXPECT_EQ(stop_of(kDefault, {2, 500, 200, 90, 40, 0.5}).first, -1);
}

} // namespace
} // namespace beatfield
