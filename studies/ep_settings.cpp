#include "studies/ep_settings.hpp"

namespace beatfield {

ep::MonodomainSettings monodomain_settings(const Config& c) {
  ep::MonodomainSettings s;
  s.dt_ms = c.get_double("ep.dt_ms");
  s.rest_dt_ms = c.get_double("ep.rest_dt_ms");
  s.rest_rate_mV_per_ms = c.get_double("ep.rest_rate_mV_per_ms");
  s.theta = c.get_double("ep.theta");
  s.splitting = c.get_string("ep.splitting");
  s.lumped_mass = c.get_bool("ep.lumped_mass");
  s.chi_per_mm = c.get_double("ep.chi_per_mm");
  s.cm_uF_per_cm2 = c.get_double("ep.cm_uF_per_cm2");
  s.solver = {c.get_string("ep.linear_solver"), c.get_double("ep.relative_tolerance"),
              static_cast<int>(c.get_int("solver.max_iterations"))};
  return s;
}

} // namespace beatfield
