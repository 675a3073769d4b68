#include "studies/circulation_settings.hpp"

#include <string>

namespace beatfield {
namespace {

using mechanics::CirculationParams;
using mechanics::Compartment;

struct CompartmentKey {
  const char* stem;
  const char* what;
  Compartment CirculationParams::*member;
};
constexpr CompartmentKey kCompartments[] = {
    {"sys_ar", "systemic arteries", &CirculationParams::sys_ar},
    {"sys_ven", "systemic veins", &CirculationParams::sys_ven},
    {"pul_ar", "pulmonary arteries", &CirculationParams::pul_ar},
    {"pul_ven", "pulmonary veins", &CirculationParams::pul_ven}};

std::string key(const CompartmentKey& c, const char* quantity) {
  return std::string("circulation.") + c.stem + "_" + quantity;
}

} // namespace

void add_circulation_settings(Schema& s) {
  const CirculationParams d;
  for (const CompartmentKey& c : kCompartments) {
    const Compartment& v = d.*c.member;
    s.add(number_setting(key(c, "resistance_mmHg_s_per_mL"), v.resistance, "mmHg s/mL", 1e-6, 1e6,
                         std::string(c.what) + ": resistance to their outflow"));
    s.add(number_setting(key(c, "compliance_mL_per_mmHg"), v.compliance, "mL/mmHg", 1e-6, 1e6,
                         std::string(c.what) + ": compliance"));
    s.add(number_setting(key(c, "inertance_mmHg_s2_per_mL"), v.inertance, "mmHg s^2/mL", 0, 1e3,
                         std::string(c.what) + ": inertance of their outflow"));
  }
  s.add(number_setting("circulation.sys_ven_initial_mmHg", d.initial_sys_ven_mmHg, "mmHg", 0, 200,
                       "systemic venous pressure of the initial state, which sets the total "
                       "blood volume (the coupled beat's arteries start from the 0D loop's "
                       "periodic state with it)"));
  s.add(number_setting("circulation.valve_open_mmHg_s_per_mL", d.valve_open, "mmHg s/mL", 1e-6, 1e3,
                       "resistance of an open valve"));
  s.add(number_setting("circulation.valve_closed_mmHg_s_per_mL", d.valve_closed, "mmHg s/mL", 1,
                       1e9, "resistance of a closed valve"));
  s.add(number_setting("circulation.valve_transition_mmHg", d.valve_transition_mmHg, "mmHg", 1e-4,
                       100,
                       "pressure difference over which a valve's log resistance moves 82% of the "
                       "way between open and closed"));
}

CirculationParams circulation_params(const Config& cfg) {
  CirculationParams p;
  p.period_ms = cfg.get_double("beat.cycle_length_ms");
  for (const CompartmentKey& c : kCompartments) {
    Compartment& v = p.*c.member;
    v.resistance = cfg.get_double(key(c, "resistance_mmHg_s_per_mL"));
    v.compliance = cfg.get_double(key(c, "compliance_mL_per_mmHg"));
    v.inertance = cfg.get_double(key(c, "inertance_mmHg_s2_per_mL"));
  }
  p.initial_sys_ven_mmHg = cfg.get_double("circulation.sys_ven_initial_mmHg");
  p.valve_open = cfg.get_double("circulation.valve_open_mmHg_s_per_mL");
  p.valve_closed = cfg.get_double("circulation.valve_closed_mmHg_s_per_mL");
  p.valve_transition_mmHg = cfg.get_double("circulation.valve_transition_mmHg");
  return p;
}

} // namespace beatfield
