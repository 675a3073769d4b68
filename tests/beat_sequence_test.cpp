// A run of several beats: split by the cycle, last complete beat reported, beat-to-beat change.
#include "core/error.hpp"
#include "mechanics/hemodynamics.hpp"
#include "studies/hemodynamics_report.hpp"
#include "test_helpers.hpp"

#include <cmath>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace beatfield {
namespace {

using mechanics::HemodynamicSample;

// Samples every 1 ms over 2.5 beats of 100 ms: the LV volume a cosine of amplitude 20 mL about
// 100 mL that shifts up by 0.5 mL each beat, the aortic pressure a sine of 20 mmHg about 100.
std::vector<HemodynamicSample> drifting_beats() {
  std::vector<HemodynamicSample> all;
  for (int t = 0; t <= 250; ++t) {
    HemodynamicSample s;
    s.t_ms = t;
    const int beat = t == 0 ? 0 : (t - 1) / 100;
    s.volume_mL = {60, 100 + 20 * std::cos(2 * M_PI * t / 100) + 0.5 * beat, 60, 110};
    s.pressure_mmHg = {8, 10, 4, 5};
    s.aortic_mmHg = 100 + 20 * std::sin(2 * M_PI * t / 100);
    s.pulmonary_artery_mmHg = 15;
    all.push_back(s);
  }
  return all;
}

TEST(BeatSequence, SplitsByTheCycleWithEachBoundaryInTheBeatItEnds) {
  const auto beats = mechanics::split_into_beats(drifting_beats(), 100);
  ASSERT_EQ(beats.size(), 3u);
  EXPECT_EQ(beats[0].size(), 101u); // t = 0 ... 100
  EXPECT_EQ(beats[1].size(), 100u); // 101 ... 200
  EXPECT_EQ(beats[2].size(), 50u);  // 201 ... 250, partial
  EXPECT_EQ(beats[1].front().t_ms, 101);
  EXPECT_EQ(beats[1].back().t_ms, 200);
  EXPECT_THROW(mechanics::split_into_beats(drifting_beats(), 0), Error);
}

TEST(BeatSequence, ReportsTheLastCompleteBeatAndTheChangeFromTheOneBefore) {
  const auto dir = test::temp_dir("beats");
  {
    RunFolder run("beats", dir / "run", {});
    report_beats(run, drifting_beats(), 100);
  }
  std::ifstream in(dir / "run" / "metrics.json");
  const nlohmann::json m = nlohmann::json::parse(in);
  EXPECT_EQ(m["beats_complete"].get<double>(), 2);
  // Beat 2 (101-200 ms): EDV at 200 ms, 100 + 20 + 0.5; ESV at 150 ms, 100 - 20 + 0.5.
  EXPECT_NEAR(m["lv_edv_ml"].get<double>(), 120.5, 1e-9);
  EXPECT_NEAR(m["lv_esv_ml"].get<double>(), 80.5, 1e-9);
  // From beat 1 to beat 2 every LV volume rises by 0.5 mL; the pressures repeat.
  EXPECT_NEAR(m["beat_change_volume_ml"].get<double>(), 0.5, 1e-9);
  EXPECT_NEAR(m["beat_change_pressure_mmhg"].get<double>(), 0, 1e-9);
  EXPECT_EQ(m["periodic_from_beat"].get<double>(), 2); // 0.5 mL within the default 1 mL
  std::ifstream csv(dir / "run" / "beats.csv");
  std::vector<std::string> lines;
  for (std::string line; std::getline(csv, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 3u); // header and the two complete beats
  EXPECT_EQ(lines[0].substr(lines[0].rfind(',', lines[0].rfind(',') - 1) + 1),
            "change_volume_ml,change_pressure_mmhg");
  EXPECT_EQ(lines[1].substr(lines[1].size() - 2), ",,"); // beat 1 has no beat before
  EXPECT_EQ(lines[2].substr(lines[2].rfind(',', lines[2].rfind(',') - 1) + 1), "0.5,0");
}

// The first beat within the criterion: beats whose volumes settle by halving changes.
TEST(BeatSequence, FirstPeriodicBeatIsTheFirstWithinBothBounds) {
  std::vector<mechanics::BeatMetrics> beats(5);
  const double volume_change[] = {0, 4, 2, 1, 0.5}, pressure_change[] = {0, 3, 0.5, 0.5, 0.2};
  for (size_t k = 1; k < beats.size(); ++k) {
    beats[k] = beats[k - 1];
    beats[k].lv_edv_ml += volume_change[k];
    beats[k].aortic_dia_mmhg -= pressure_change[k];
  }
  EXPECT_EQ(mechanics::first_periodic_beat(beats, 1.0, 1.0), 4);  // 1 mL from beat 3 to 4
  EXPECT_EQ(mechanics::first_periodic_beat(beats, 2.0, 0.4), 5);  // the pressure holds it
  EXPECT_EQ(mechanics::first_periodic_beat(beats, 0.25, 1.0), 0); // never
  EXPECT_EQ(mechanics::first_periodic_beat({beats[0]}, 1.0, 1.0), 0);
}

} // namespace
} // namespace beatfield
