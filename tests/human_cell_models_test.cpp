#include "ep/ionic_model.hpp"
#include "ep/single_cell.hpp"

#include <cmath>
#include <gtest/gtest.h>

using namespace beatfield;

namespace {

// APD90 of beat `beats` at 1 Hz (Rush-Larsen at 0.02 ms): the APD settles within about 20 beats
// although the sodium concentration keeps creeping for hundreds (262 vs 261 ms after 400 vs 30
// beats for ord-endo).
double apd90_at_1hz(const std::string& id, int beats = 20) {
  auto m = ep::make_ionic_model(id);
  ep::PacingProtocol p;
  p.cycle_length_ms = 1000;
  p.beats = beats - 1;
  const std::vector<double> y = ep::pace_rush_larsen(*m, p, 0.02).final_state;
  p.beats = 1;
  return ep::action_potential_duration(ep::pace_rush_larsen(*m, p, 0.02, y, 5), 0, 1000, 0.9);
}

} // namespace

TEST(OHaraRudy2011, Apd90AtOneHertzPerCellTypeWithinThePublishedValues) {
  // O'Hara et al. 2011 (Fig. 2 and the APD rate-dependence figure, 1 Hz): endocardial APD90
  // about 270 ms, epicardial about 230 ms (shorter: more Ito, IKr, IKs), M cells markedly
  // longer (more ICaL and INaCa, less IKs). Bounds +/- about 6%; the M cell is still loading
  // calcium after 20 beats (about 370 ms, 333 ms after 400 beats), hence its wider band. The Dutta
  // variant changes only the fast sodium current, so the plateau and repolarisation (hence APD)
  // stay the same within a few ms.
  struct Case {
    const char* type;
    double lo, hi;
  };
  for (const Case c : {Case{"endo", 252, 288}, Case{"epi", 215, 245}, Case{"m", 315, 390}}) {
    const double original = apd90_at_1hz(std::string("ord-original-") + c.type);
    const double dutta = apd90_at_1hz(std::string("ord-") + c.type);
    std::printf("ORd %s APD90 at 1 Hz: original %.1f ms, Dutta INa %.1f ms\n", c.type, original,
                dutta);
    EXPECT_GT(original, c.lo) << c.type;
    EXPECT_LT(original, c.hi) << c.type;
    EXPECT_GT(dutta, c.lo) << c.type;
    EXPECT_LT(dutta, c.hi) << c.type;
    EXPECT_NEAR(dutta, original, 12.0) << c.type;
  }
}

TEST(OHaraRudy2011, RushLarsenAgreesWithCvodeOverOneBeat) {
  auto m = ep::make_ionic_model("ord-endo");
  ep::PacingProtocol p;
  p.cycle_length_ms = 1000;
  p.beats = 5;
  const std::vector<double> y0 = ep::pace_rush_larsen(*m, p, 0.01).final_state;
  p.beats = 1;
  const ep::CellTrace rl = ep::pace_rush_larsen(*m, p, 0.01, y0, 10);
  const ep::CellTrace cv = ep::pace_cvode(*m, p, 0.1, 1e-8, 1e-10, y0);
  const double apd_rl = ep::action_potential_duration(rl, 0, 1000, 0.9);
  const double apd_cv = ep::action_potential_duration(cv, 0, 1000, 0.9);
  std::printf("ord-endo APD90: Rush-Larsen %.2f ms, CVODE %.2f ms\n", apd_rl, apd_cv);
  EXPECT_NEAR(apd_rl, apd_cv, 0.01 * apd_cv);
  // Calcium transient: same peak within 2%.
  const double peak_rl = *std::max_element(rl.cai_mM.begin(), rl.cai_mM.end());
  const double peak_cv = *std::max_element(cv.cai_mM.begin(), cv.cai_mM.end());
  EXPECT_NEAR(peak_rl, peak_cv, 0.02 * peak_cv);
}

TEST(OHaraRudy2011, DuttaSodiumCurrentGivesAFasterUpstroke) {
  // The point of the Dutta change: the TP06 sodium current (14.838 mS/uF, m^3 h j) activates
  // harder than ORd's, so dV/dt max rises (ORd about 250 V/s in single cells).
  auto upstroke = [](const std::string& id) {
    auto m = ep::make_ionic_model(id);
    ep::PacingProtocol p;
    p.cycle_length_ms = 1000;
    p.beats = 1;
    const ep::CellTrace t = ep::pace_rush_larsen(*m, p, 0.005);
    double best = 0;
    for (size_t k = 1; k < t.v_mV.size(); ++k)
      best = std::max(best, (t.v_mV[k] - t.v_mV[k - 1]) / (t.t_ms[k] - t.t_ms[k - 1]));
    return best; // mV/ms = V/s
  };
  const double original = upstroke("ord-original-endo"), dutta = upstroke("ord-endo");
  std::printf("dV/dt max: ORd INa %.0f V/s, Dutta INa %.0f V/s\n", original, dutta);
  EXPECT_GT(original, 150);
  EXPECT_GT(dutta, original);
}

TEST(Courtemanche1998, AtrialActionPotentialAtOneHertz) {
  auto m = ep::make_ionic_model("courtemanche");
  ep::PacingProtocol p;
  p.cycle_length_ms = 1000;
  p.beats = 20;
  const ep::CellTrace t = ep::pace_rush_larsen(*m, p, 0.01, {}, 10);
  const double apd90 = ep::action_potential_duration(t, 19000, 20000, 0.9);
  const double rest = t.v_mV[t.v_mV.size() - 1];
  double peak = -100;
  for (size_t k = 0; k < t.t_ms.size(); ++k)
    if (t.t_ms[k] > 19000) peak = std::max(peak, t.v_mV[k]);
  std::printf("Courtemanche at 1 Hz: APD90 %.1f ms, rest %.2f mV, peak %.1f mV\n", apd90, rest,
              peak);
  // Courtemanche et al. 1998: rest -81 mV, overshoot about +20 mV, spike-and-dome AP with APD90
  // of about 300 ms at 1 Hz from the published initial state (measured human atrial APD90 at
  // 1 Hz: 200-400 ms).
  EXPECT_NEAR(rest, -81.0, 2.0);
  EXPECT_GT(peak, 10.0);
  EXPECT_LT(peak, 35.0);
  EXPECT_GT(apd90, 250.0);
  EXPECT_LT(apd90, 340.0);
}

TEST(Courtemanche1998, StimulusCarriedByPotassiumConservesCharge) {
  // With the stimulus in the potassium balance, the membrane charge equals the net ionic charge
  // moved into the cell: Cm dV = F Vi (dNa + dK + 2 dCa_total) over a beat, so V returns with
  // the concentrations and pacing finds a limit cycle. Check d(V) against the charge of the
  // concentration changes over 5 beats (buffered and SR calcium included).
  auto m = ep::make_ionic_model("courtemanche");
  ep::PacingProtocol p;
  p.cycle_length_ms = 1000;
  p.beats = 5;
  const std::vector<double> y0 = m->initial_state();
  const std::vector<double> y1 = ep::pace_rush_larsen(*m, p, 0.005, y0).final_state;
  auto total_calcium = [](const std::vector<double>& y) { // amount (mM x um^3) in all pools
    const double vcell = 20100, vi = 0.68 * vcell, vup = 0.0552 * vcell, vrel = 0.0048 * vcell;
    const double cai = y[18], up = y[19], rel = y[20];
    const double bound = 0.05 * cai / (cai + 0.00238) + 0.07 * cai / (cai + 0.0005);
    return vi * (cai + bound) + vup * up + vrel * (rel + 10.0 * rel / (rel + 0.8));
  };
  const double F = 96.4867, vi = 0.68 * 20100, cm = 100; // C/mmol, um^3, pF
  // Charge in fC: mM um^3 = 1e-18 mol -> x F (C/mmol = 1e3 C/mol) = 1e-15 C.
  const double ionic = F * (vi * (y1[16] - y0[16] + y1[17] - y0[17]) +
                            2.0 * (total_calcium(y1) - total_calcium(y0)));
  const double membrane = cm * (y1[0] - y0[0]); // pF x mV = fC
  const double stimulus = 5 * std::abs(p.stimulus_uA_per_uF) * p.stimulus_duration_ms * cm;
  std::printf("charge over 5 beats: ionic %.1f fC, membrane %.1f fC, stimulus %.0f fC\n", ionic,
              membrane, stimulus);
  // Without the stimulus in the potassium balance the two would differ by the whole stimulus
  // charge; what remains is the first-order splitting error of the buffered calcium pools.
  EXPECT_NEAR(ionic, membrane, 0.02 * stimulus);
}
