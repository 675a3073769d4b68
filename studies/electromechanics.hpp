#pragma once
#include "ep/monodomain.hpp"
#include "ep/tension_model.hpp"
#include "mechanics/cavity_coupling.hpp"
#include "studies/em_mapping.hpp"

#include <string>
#include <vector>

namespace beatfield {

struct ElectromechanicsSettings {
  double dt_ms = 1.0;    // coupling step: one mechanics step, EP in its own sub-steps inside
  int max_step_cuts = 3; // a failed mechanics step is retried as 2, 4, 8 sub-steps
  double volume_tolerance_mL = 1e-3; // FE against 0D cavity volume
  // The tension models' velocity dependence: `lagged` gives them the fibre stretch rate of the
  // mechanics at the step's start (one step behind: mesh-scale wall motion can drive it to 30
  // times the physiological 1-3 1/s, and the tension follows); `implicit` steps them at zero rate
  // and hands the mechanics their tension's response to the step's stretch change (linear in it,
  // TensionModel::stretch_change_response), which the Newton of the step solves with and the
  // models' states then take (Land's distortions); `zero` leaves it out.
  enum class StretchRate { zero, lagged, implicit };
  StretchRate stretch_rate = StretchRate::lagged;
  // The tension models' fibre stretch at the solid's reference (their lambda = 1 is the slack
  // sarcomere; a reference above slack, e.g. one unloaded only part of the way, is above 1): they
  // see the solid's stretch and its rate times this.
  double reference_stretch = 1.0;
  // The tension models' own step (ms): they advance once per this much EP time, on the calcium
  // averaged over its sub-steps (their fastest rate, Land's troponin binding near peak calcium, is
  // about 1 /ms, against ORd's 0.02-0.05 ms steps); the strongly coupled cells take the binding
  // rate of the last tension step. At most an EP step (the default 0): after every EP sub-step.
  // A coupling step always ends with a tension step.
  double tension_dt_ms = 0;
};

struct ElectromechanicalStep {
  bool converged = false;
  int cuts = 0, newton_iterations = 0;
  double ep_s = 0, tension_s = 0, mechanics_s = 0, circulation_s = 0; // wall time of the parts
  std::string failure;
};

// The electromechanical heart beat as in the reference study: per step, the
// monodomain advances in its sub-steps and, after each or each tension step's worth of them, the
// tension model at every EP node, driven by the node's Ca_i and by the fibre stretch and stretch
// rate of the mechanics at the step's start (where the EP regions leave their troponin to the
// tension model, its binding rate goes back to the cells for the next sub-steps: strong
// coupling); the end-of-step tension goes to the
// mechanics Gauss points, and the Newmark step of the
// solid with its cavities coupled to the closed-loop circulation follows. A mechanics step that
// fails is retried as 2, 4, ... sub-steps with the same tension (EP is not repeated); the next
// steps start from the division that worked and return to whole steps one halving at a time after
// kStepsBeforeCoarsening steps in a row that needed no further cut.
class ElectromechanicalBeat {
public:
  // A tension model and the EP nodes it runs at.
  struct TensionRegion {
    const ep::TensionModel* model;
    std::vector<int> nodes;
  };
  // One tension model at every EP node.
  ElectromechanicalBeat(ep::MonodomainSolver& ep, const ep::TensionModel& tension,
                        const ElectromechanicalMapping& mapping, SolidSolver& solid,
                        mechanics::CavityCirculationCoupling& coupling,
                        ElectromechanicsSettings settings = {});
  // Tension models by region (e.g. ventricles and atria); every EP node in exactly one region.
  ElectromechanicalBeat(ep::MonodomainSolver& ep, std::vector<TensionRegion> regions,
                        const ElectromechanicalMapping& mapping, SolidSolver& solid,
                        mechanics::CavityCirculationCoupling& coupling,
                        ElectromechanicsSettings settings = {});

  ElectromechanicalStep step();
  double time_ms() const { return coupling_.time_ms(); }
  const Eigen::VectorXd& tension_kPa() const { return tension_; }             // per EP node
  const Eigen::VectorXd& fibre_stretch() const { return stretch_; }           // per EP node
  const Eigen::VectorXd& fibre_stretch_rate() const { return stretch_rate_; } // 1/ms
  mechanics::HemodynamicSample sample() const { return coupling_.sample(); }
  // The whole coupled state (EP, tension models, solid, circulation, the step division) as
  // arrays, to restart a beat from where it was saved.
  void save_state(io::StateArrays& out) const;
  void load_state(const io::StateArrays& in);

private:
  // The fibre stretch and its rate at the EP nodes from the solid's current state.
  void update_fibre_kinematics();
  // The tension models over dt_ms at the nodes' calcium `cai_mM` (and the kinematics of the
  // step's start); the strongly coupled cells' binding rate follows.
  void advance_tension(const Eigen::VectorXd& cai_mM, double dt_ms);
  // A region's model state (SoA over its nodes) and its inputs gathered per sub-step.
  struct Region {
    TensionRegion where;
    std::vector<double> states, cai, stretch, rate, tension;
  };
  ep::MonodomainSolver& ep_;
  std::vector<Region> regions_;
  const ElectromechanicalMapping& mapping_;
  SolidSolver& solid_;
  mechanics::CavityCirculationCoupling& coupling_;
  ElectromechanicsSettings settings_;
  Eigen::VectorXd tension_, stretch_, stretch_rate_; // per EP node
  Eigen::VectorXd tension_per_stretch_; // implicit rate: kPa per unit solid stretch, per EP node
  // Strong coupling (EP regions with external troponin): the troponin binding rate per EP node.
  bool strongly_coupled_ = false;
  Eigen::VectorXd troponin_rate_;
  static constexpr int kStepsBeforeCoarsening = 5;
  int first_cut_ = 0, steps_at_first_cut_ = 0; // mechanics steps start in 2^first_cut_ parts
};

} // namespace beatfield
