#pragma once
#include <array>
#include <vector>

namespace beatfield::mechanics {

inline constexpr double kKpaPerMmHg = 0.133322; // 1 mmHg in kPa

// Time-varying elastance of a heart chamber: E(t) = passive + active * e(t), with e a raised
// cosine rising over the contraction and falling over the relaxation (Regazzoni et al. 2022,
// J Comput Phys 457:111083, Eq. 1). Times as fractions of the heart period.
struct ElastanceChamber {
  double active_mmHg_per_mL, passive_mmHg_per_mL, rest_volume_mL;
  double contraction_start, contraction_duration, relaxation_duration;
  double activation(double t_ms, double period_ms) const; // e(t) in [0, 1]
  double pressure_mmHg(double volume_mL, double t_ms, double period_ms) const;
};

// One Windkessel compartment: resistance, compliance, inertance (mmHg s/mL, mL/mmHg,
// mmHg s^2/mL as tabulated; converted to ms internally).
struct Compartment {
  double resistance, compliance, inertance;
};

// Parameters of Regazzoni et al. 2022 (their Table 3, the values of the authors' public
// circulation_closed_loop code), tuned where docs/mechanics.md says: the pulmonary arteries and
// veins, the RV's active elastance, and the systemic veins' resistance (0.26 -> 0.03, the
// arteries' 0.9 -> 1.05 keeping the total) so that the veins sit a few mmHg above the atria,
// as central veins do, instead of 20 mmHg: the finite-element atria are far stiffer than the 0D
// ones and cannot take the 0D venous return, and from veins at the atrial pressure the 0.26 mmHg
// s/mL starved the coupled beat's right heart. The systemic arteries (R 1.25, C 1.4) hold the
// coupled heart's 62-70 mL stroke volume at healthy pressures, and the 0D LV (active 2.2,
// passive 0.115 mmHg/mL; theirs 2.75, 0.08) ejects about as much into them, so that the coupled
// beat's arteries start near its own periodic state.
struct CirculationParams {
  double period_ms = 850;
  ElastanceChamber la{0.07, 0.09, 4, 0.80, 0.17, 0.17}, lv{2.2, 0.115, 5, 0.0, 0.34, 0.17},
      ra{0.06, 0.07, 4, 0.80, 0.17, 0.17}, rv{0.45, 0.05, 10, 0.0, 0.34, 0.17};
  double valve_open = 0.0075, valve_closed = 75006.2; // mmHg s/mL
  // Pressure difference over which log10 R moves 82% of the way (arctan Heaviside). Ours: 20 times
  // Regazzoni et al.'s 0.005 mmHg, which switches an AV valve within the 1e-4 mmHg that a coupled
  // FE step resolves and makes its Newton chatter at diastasis (pressures equal across the valve).
  double valve_transition_mmHg = 0.1;
  Compartment sys_ar{1.25, 1.4, 5e-3}, sys_ven{0.03, 60, 5e-4}, pul_ar{0.05, 4, 5e-4},
      pul_ven{0.03, 16, 5e-4};
  // Systemic venous pressure of the initial state (theirs 30): with the rest of that state it
  // sets the total blood volume (1,255 mL at 4 mmHg).
  double initial_sys_ven_mmHg = 4;
};

// Closed-loop lumped circulation: four chambers, systemic and pulmonary arteries and veins as
// RLC compartments, four valves as smooth diodes (a resistance switching on a log scale between
// open and closed with the pressure difference). Units mL, mmHg, ms. Total blood volume (chamber
// volumes plus C p of each compartment) is a linear invariant of the equations.
class ClosedLoopCirculation {
public:
  enum Chamber { LA, LV, RA, RV };
  enum State {
    VLa,
    VLv,
    VRa,
    VRv, // chamber volumes (mL)
    PSysAr,
    PSysVen,
    PPulAr,
    PPulVen, // compartment pressures (mmHg)
    QSysAr,
    QSysVen,
    QPulAr,
    QPulVen, // compartment outflows (mL/ms)
    kNumStates
  };
  using Pressures = std::array<double, 4>; // LA, LV, RA, RV (mmHg)
  struct ValveFlows {
    double mitral, aortic, tricuspid, pulmonary; // mL/ms
  };

  explicit ClosedLoopCirculation(CirculationParams p = {});
  const CirculationParams& params() const { return p_; }
  // Regazzoni et al.'s initial state (volumes 65, 120, 65, 145 mL; pressures 80, 30, 35, 24),
  // the systemic venous pressure from the parameters.
  std::vector<double> initial_state() const;
  // dy/dt for given chamber pressures; the chamber volumes change by inflow minus outflow.
  void rhs(const double* y, const Pressures& chambers, double* dydt) const;
  ValveFlows valve_flows(const double* y, const Pressures& chambers) const;
  // Chamber pressures of the 0D elastance model at time t.
  Pressures elastance_pressures(const double* y, double t_ms) const;
  double blood_volume_mL(const double* y) const;

private:
  CirculationParams p_;
};

} // namespace beatfield::mechanics
