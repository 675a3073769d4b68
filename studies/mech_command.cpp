// `beatfield mech land` (the Land et al. 2015 benchmark problems) and `beatfield mech
// circulation` (the stand-alone 0D circulation loop).
#include "core/error.hpp"
#include "core/io/xdmf.hpp"
#include "core/run_folder.hpp"
#include "mechanics/hemodynamics.hpp"
#include "mechanics/land_benchmark.hpp"
#include "mechanics/solid_solver.hpp"
#include "studies/circulation_settings.hpp"
#include "studies/command_options.hpp"
#include "studies/commands.hpp"
#include "studies/hemodynamics_report.hpp"

#include <cmath>
#include <cstdio>
#include <optional>

namespace beatfield {

void register_mech_command(CLI::App& app) {
  CLI::App* mech =
      app.add_subcommand("mech", "solid mechanics and circulation: benchmarks, 0D loop");
  mech->require_subcommand(1);
  struct Args {
    CommandOptions opts;
    int problem = 1, refine = 1, steps = 0;
    double bulk_modulus_kPa = 0;
    std::string linear_solver; // empty: the problem's fastest
  };
  auto a = std::make_shared<Args>();
  CLI::App* land = mech->add_subcommand(
      "land", "Land et al. 2015 benchmark: 1 beam, 2 passive ellipsoid, 3 active ellipsoid");
  land->add_option("--problem", a->problem, "problem number")
      ->check(CLI::IsMember({1, 2, 3}))
      ->capture_default_str();
  land->add_option("--refine", a->refine, "mesh refinement factor per direction")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  land->add_option("--steps", a->steps,
                   "load steps (default: 100 for problem 1, 10 for 2, 20 for 3)");
  land->add_option("--bulk-modulus", a->bulk_modulus_kPa,
                   "volumetric penalty in kPa (default: 1000 times the law's C)");
  land->add_option("--linear-solver", a->linear_solver,
                   "umfpack, umfpack-gmres, block (CHOLMOD + GMRES) or symmetric (CHOLMOD LDL'); "
                   "default: umfpack-gmres for problem 1, umfpack for 2 and 3")
      ->check(CLI::IsMember({"umfpack", "umfpack-gmres", "block", "symmetric"}));
  a->opts.add_to(*land, false);
  land->callback([a] {
    RunFolder run("mech-land", a->opts.out, command_line());
    const double C_kPa = a->problem == 2 ? 10.0 : 2.0;
    const double kappa = a->bulk_modulus_kPa > 0 ? a->bulk_modulus_kPa : 1000.0 * C_kPa;
    LandProblem p;
    {
      RunFolder::Stage s(run, "mesh");
      p = make_land_problem(a->problem, a->refine, kappa);
    }
    const int steps = a->steps > 0 ? a->steps : p.load_steps;
    NewtonOptions newton;
    newton.linear_solver = a->linear_solver.empty() ? p.linear_solver : a->linear_solver;
    newton.verbose = !a->opts.quiet;
    SolidSolver solver(p.solid, newton);
    run.set_info("mesh", {{"p2_tets", p.solid.mesh.num_cells()},
                          {"nodes", p.solid.mesh.num_points()},
                          {"dofs", solver.num_dofs()}});
    run.set_info("bulk_modulus_kPa", kappa);
    run.set_info("load_steps", steps);
    const double v0 =
        p.cavity.triangles.cols() ? cavity_volume_mm3(p.cavity, p.solid.mesh.points) : 0;
    io::XdmfWriter xdmf(run.file("deformation.xdmf"), p.solid.mesh, true);
    auto write_frame = [&](double load) {
      const Eigen::Matrix3Xd x = solver.current_points();
      xdmf.write_frame(load, {{"displacement_mm", x - p.solid.mesh.points}}, {}, &x);
    };
    write_frame(0);
    LoadPathReport rep;
    {
      RunFolder::Stage s(run, "solve");
      int step = 0;
      rep = solver.solve_load_path(
          [&](double load) {
            solver.set_pressure(0, load * p.pressure_kPa);
            solver.set_active_tension(load * p.active_tension_kPa);
            if (!a->opts.quiet) std::fprintf(stderr, "load %.4f (step %d)\n", load, ++step);
          },
          steps);
    }
    write_frame(rep.reached);
    const Eigen::Matrix3Xd x = solver.current_points();
    nlohmann::json m;
    if (a->problem == 1) {
      m["tip_z_mm"] = x(2, p.probe_nodes[0]);
    } else {
      m["apex_endo_z_mm"] = x(2, p.probe_nodes[0]);
      m["apex_epi_z_mm"] = x(2, p.probe_nodes[1]);
      m["cavity_volume_reference_ml"] = v0 * 1e-3;
      m["cavity_volume_ml"] = cavity_volume_mm3(p.cavity, x) * 1e-3;
    }
    m["load_reached"] = rep.reached;
    m["load_increments"] = rep.increments;
    m["step_cuts"] = rep.cuts;
    m["newton_iterations"] = rep.newton_iterations;
    m["factorizations"] = rep.factorizations;
    m["krylov_iterations"] = rep.krylov_iterations;
    m["assembly_s"] = rep.assembly_seconds;
    m["linear_solve_s"] = rep.solve_seconds;
    m["min_jacobian"] = solver.min_jacobian().det_F;
    run.set_metrics(m);
    if (!rep.completed) {
      run.finish("failed: " + rep.failure);
      throw Error("land problem " + std::to_string(a->problem) + ": " + rep.failure +
                  " (outputs so far in " + run.path().string() + ")");
    }
    run.finish("completed");
    std::printf("Land problem %d (refine %d, %d P2 tets, kappa %g kPa): %s\n", a->problem,
                a->refine, p.solid.mesh.num_cells(), kappa, m.dump().c_str());
    std::printf("run folder: %s\n", run.path().string().c_str());
  });

  struct CircArgs {
    CommandOptions opts;
    std::optional<double> cl_ms;
    double tolerance = 1e-3;
    int max_beats = 50;
  };
  auto c = std::make_shared<CircArgs>();
  CLI::App* circ = mech->add_subcommand(
      "circulation", "closed-loop lumped circulation with time-varying-elastance chambers (0D)");
  circ->add_option("--cl", c->cl_ms, "heart period in ms (default: beat.cycle_length_ms)");
  circ->add_option("--max-beats", c->max_beats, "give up after this many beats")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  circ->add_option("--tolerance", c->tolerance,
                   "periodic when volumes and pressures change by less than this (relative) "
                   "from one beat to the next")
      ->capture_default_str();
  c->opts.add_to(*circ);
  circ->callback([c] {
    const Config cfg = c->opts.resolve();
    RunFolder run("mech-circulation", c->opts.out, command_line());
    run.set_config(cfg);
    mechanics::CirculationParams params = circulation_params(cfg);
    if (c->cl_ms) params.period_ms = *c->cl_ms;
    const mechanics::ClosedLoopCirculation loop(params);
    const mechanics::ElastanceLoopRun r =
        mechanics::run_elastance_loop(loop, c->max_beats, c->tolerance);
    const auto per_beat = static_cast<std::ptrdiff_t>(std::lround(params.period_ms));
    const std::vector<mechanics::HemodynamicSample> last(r.samples.end() - per_beat,
                                                         r.samples.end());
    report_hemodynamics(run, r.samples, last);
    run.set_metrics({{"beats", r.beats},
                     {"converged", r.converged},
                     {"blood_volume_ml", r.blood_volume_mL},
                     {"blood_volume_drift_ml", r.blood_volume_drift_mL}});
    run.finish(r.converged ? "completed" : "completed (not periodic)");
    const mechanics::BeatMetrics m = mechanics::beat_metrics(last);
    std::printf("0D circulation at %g ms: %s after %d beats; aorta %.0f/%.0f, PA %.0f/%.0f mmHg, "
                "LVEF %.2f, RVEF %.2f; blood volume %.1f mL (drift %.2g mL)\n",
                params.period_ms, r.converged ? "periodic" : "NOT periodic", r.beats,
                m.aortic_sys_mmhg, m.aortic_dia_mmhg, m.pa_sys_mmhg, m.pa_dia_mmhg, m.lv_ef,
                m.rv_ef, r.blood_volume_mL, r.blood_volume_drift_mL);
    std::printf("run folder: %s\n", run.path().string().c_str());
  });
}

} // namespace beatfield
