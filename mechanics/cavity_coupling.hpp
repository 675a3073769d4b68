#pragma once
#include "core/io/state_file.hpp"
#include "mechanics/cavity_volume.hpp"
#include "mechanics/closed_loop_circulation.hpp"
#include "mechanics/hemodynamics.hpp"
#include "mechanics/solid_solver.hpp"

#include <vector>

namespace beatfield::mechanics {

// A heart chamber of the finite-element model: its closed cavity surface and the solver's
// pressure surface (endocardium) that its blood pressure loads.
struct FeChamber {
  ClosedLoopCirculation::Chamber chamber;
  CavitySurface cavity;
  int pressure_surface;
};

// The dynamic solid's cavities coupled to the closed-loop circulation. Each step solves the FE
// chambers' pressures P together with the displacement (SolidSolver::advance_with_volumes) so
// that their cavity volumes after the Newmark step equal the 0D volumes after the same step (the
// 0D integrated by CVODE with P held over the step; dV_0D/dP by finite differences of it).
// Chambers outside the FE model follow their elastance. The 0D volumes of the FE chambers start
// at the FE volumes.
class CavityCirculationCoupling {
public:
  CavityCirculationCoupling(SolidSolver& solid, std::vector<FeChamber> chambers,
                            ClosedLoopCirculation loop, double t0_ms = 0,
                            std::vector<double> initial_state = {}); // 0D; published if empty
  struct StepReport {
    bool converged = false;
    int iterations = 0;            // Newton iterations of the coupled step
    double volume_mismatch_mL = 0; // largest |V_FE - V_0D| at the end
    double circulation_s = 0;      // wall time of the 0D steps within it
    std::string failure;
  };
  // One step of dt; on failure the solid and the circulation are left at the step's start.
  StepReport step(double dt_ms, double tolerance_mL = 1e-3);

  // The whole coupled state (solid, circulation, pressures), to retry a sequence of steps.
  struct Snapshot {
    SolidSolver::DynamicState solid;
    std::vector<double> y, p;
    double t_ms;
  };
  Snapshot snapshot() const { return {solid_.dynamic_state(), y_, p_, t_}; }
  void restore(const Snapshot& s);
  // The snapshot as arrays named prefix.*, to restart a run on the same mesh (the solid must be
  // in dynamics with the same Newmark options).
  void save_state(io::StateArrays& out, const std::string& prefix) const;
  void load_state(const io::StateArrays& in, const std::string& prefix);

  double time_ms() const { return t_; }
  const std::vector<double>& circulation_state() const { return y_; }
  // A new 0D state (compartments and elastance chambers); the FE chambers keep their volumes.
  void set_circulation_state(std::vector<double> y);
  ClosedLoopCirculation::Pressures chamber_pressures() const; // mmHg, FE and elastance chambers
  double fe_volume_mL(int k) const;                           // k-th FE chamber
  HemodynamicSample sample() const;

private:
  ClosedLoopCirculation::Pressures pressures_with(const std::vector<double>& y, double t,
                                                  const std::vector<double>& fe_p) const;
  std::vector<double> advance_0d(double dt, const std::vector<double>& fe_p) const;
  std::vector<double> fe_volumes() const;
  void load_solid(const std::vector<double>& fe_p);

  SolidSolver& solid_;
  std::vector<FeChamber> chambers_;
  ClosedLoopCirculation loop_;
  std::vector<double> y_, p_; // 0D state; FE pressures (mmHg)
  double t_ = 0;
};

} // namespace beatfield::mechanics
