#include "studies/beat_record.hpp"
#include "test_helpers.hpp"

#include <gtest/gtest.h>

using namespace beatfield;

// A checkpoint's record comes back as written (through HDF5): the samples with both activation
// flags, so that a restarted beat shades its phases as the uninterrupted one, and the motion
// and solver figures; a checkpoint written before the ventricular flag loads with it off.
TEST(BeatRecord, CheckpointRoundTripKeepsSamplesFlagsAndMotion) {
  BeatRecord r;
  for (int k = 0; k < 3; ++k) {
    mechanics::HemodynamicSample s;
    s.t_ms = 2.0 * k;
    s.volume_mL = {70.0 + k, 130.0 - k, 65.0, 132.0};
    s.pressure_mmHg = {7.3, 8.0 + k, 6.5, 6.6};
    s.aortic_mmHg = 97.5, s.pulmonary_artery_mmHg = 13.2;
    s.systemic_venous_mmHg = 6.5, s.pulmonary_venous_mmHg = 7.3;
    s.flows = {0.1 * k, 0, 0.2, 0};
    s.atria_active = k == 1;
    s.ventricles_active = k == 2;
    r.samples.push_back(s);
  }
  r.avpd_lv_mm = 6.35, r.twist_base_deg = -1.7, r.newton_iterations = 42;
  r.note_det_F(0.2, 17, 314);
  io::StateArrays state;
  r.save(state);
  const auto file = test::temp_dir("beat-record") / "checkpoint.h5";
  state.write(file);
  BeatRecord back;
  back.load(io::StateArrays::read(file));
  ASSERT_EQ(back.samples.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(back.samples[k].t_ms, r.samples[k].t_ms);
    EXPECT_EQ(back.samples[k].volume_mL, r.samples[k].volume_mL);
    EXPECT_EQ(back.samples[k].pressure_mmHg, r.samples[k].pressure_mmHg);
    EXPECT_EQ(back.samples[k].flows.mitral, r.samples[k].flows.mitral);
    EXPECT_EQ(back.samples[k].pulmonary_venous_mmHg, r.samples[k].pulmonary_venous_mmHg);
    EXPECT_EQ(back.samples[k].atria_active, r.samples[k].atria_active) << k;
    EXPECT_EQ(back.samples[k].ventricles_active, r.samples[k].ventricles_active) << k;
  }
  EXPECT_EQ(back.avpd_lv_mm, 6.35);
  EXPECT_EQ(back.twist_base_deg, -1.7);
  EXPECT_EQ(back.newton_iterations, 42);
  EXPECT_EQ(back.min_det_F_cell, 17);

  io::StateArrays older;
  for (const std::string& key : state.keys())
    if (key != "record.ventricles_active") older.put(key, state.get(key));
  BeatRecord old;
  old.load(older);
  ASSERT_EQ(old.samples.size(), 3u);
  EXPECT_FALSE(old.samples[2].ventricles_active);
  EXPECT_TRUE(old.samples[1].atria_active);
}
