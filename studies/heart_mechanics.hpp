#pragma once
#include "data/heart_model.hpp"
#include "mechanics/cavity_coupling.hpp"
#include "mechanics/solid_problem.hpp"

#include <vector>

namespace beatfield {

// The solid of a heart model's mechanics mesh: Usyk 2000 myocardium (Gurev 2015 parameters) in
// the fibre/sheet/normal frame of each cell, neo-Hookean valves and vessel walls (50 kPa), fat
// (2 kPa) and surrounding tissue (5 kPa), the Dirichlet node set held, a pressure surface per
// cavity (its endocardium) and the four closed cavities as FE chambers (LV, RV, LA, RA).
struct HeartSolid {
  SolidProblem problem;
  std::vector<mechanics::FeChamber> chambers;
};
HeartSolid heart_solid(const data::HeartModel& model);

} // namespace beatfield
