#pragma once
#include "mechanics/solid_solver.hpp"
#include "mechanics/unloading.hpp"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace beatfield {

// How the heart's solid reaches the diastatic pressures (kDiastaticPressures_mmHg).
struct InflationSettings {
  int load_steps = 4;     // static load steps
  double dt_ms = 2;       // Newmark step of the dynamic ramp
  NewmarkOptions newmark; // the beat's, started once inflated
  NewtonOptions newton;   // of every solver built here
  std::function<void(const std::string&)> say = [](const std::string&) {};
};

struct InflationReport {
  double static_fraction = 0; // of the pressures reached by the static load path
  int newton_iterations = 0;
};

// Inflates `solid` from its current displacement to the diastatic pressures: a static load path,
// and the rest, where it stops, as a Newmark ramp over 20 ms and 10 ms held (the mass term
// regularises what the static tangent cannot: soft fat and thin atrial wall near a limit point).
// Leaves the solver in dynamics (start_dynamics with the settings' Newmark options); throws an
// Error naming the fraction reached when the ramp fails too.
InflationReport inflate_to_diastasis(SolidSolver& solid, const InflationSettings& settings);

// The heart's unloaded reference: Sellier's fixed point (unload_reference) on `problem`, whose
// mesh holds the imaged (diastatic) geometry on entry and the reference on return; each iteration
// inflates the reference from zero (a warm start from the previous displacement was tried: on the
// coarse heart it stalled in the fat or inverted a cell). `solver` is the solid on the returned
// reference, inflated to the diastatic pressures and in dynamics: the beat's start.
struct HeartUnloading {
  UnloadingReport report;
  std::unique_ptr<SolidSolver> solver;
  int newton_iterations = 0;
};
// With `ventricles_only` just the nodes of the ventricles, valve plane and fat off the atria move
// (ventricular_nodes); the atria keep their imaged reference.
HeartUnloading unload_heart(SolidProblem& problem, const InflationSettings& settings,
                            double tolerance_mm, int max_iterations, bool ventricles_only);

// Per node of the heart's solid: every cell around it is ventricular myocardium, valve plane or
// epicardial fat.
std::vector<char> ventricular_nodes(const TetMesh& solid);

} // namespace beatfield
