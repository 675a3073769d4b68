#include "studies/study_schema.hpp"

#include "ep/ionic_model.hpp"
#include "ep/tension_model.hpp"
#include "studies/circulation_settings.hpp"

namespace beatfield {

const Schema& study_schema() {
  static const Schema schema = [] {
    Schema s;
    s.add(choice_setting("solver.linear", "cholmod", {"cholmod", "umfpack", "cg", "cg-ichol"},
                         "sparse linear solver for symmetric positive definite systems"));
    s.add(number_setting("solver.relative_tolerance", 1e-10, "", 1e-16, 1e-2,
                         "iterative solvers: stop when ||r||/||b|| is below this"));
    s.add(integer_setting("solver.max_iterations", 10000, 1, 10000000,
                          "iterative solvers: iteration limit"));
    // The slab of the Niederer et al. 2011 benchmark (20 x 7 x 3 mm) is the default test geometry.
    s.add(number_setting("slab.length_mm", 20.0, "mm", 0.1, 1000, "slab extent along x"));
    s.add(number_setting("slab.width_mm", 7.0, "mm", 0.1, 1000, "slab extent along y"));
    s.add(number_setting("slab.height_mm", 3.0, "mm", 0.1, 1000, "slab extent along z"));
    s.add(number_setting("slab.resolution_mm", 0.5, "mm", 0.01, 100,
                         "edge length of the structured tet mesh"));
    s.add(integer_setting("slab.order", 1, 1, 2, "finite-element order (1: P1, 2: P2)"));
    s.add(number_setting("diffusion.sigma_S_per_m", 0.1, "S/m", 1e-6, 100,
                         "isotropic tissue conductivity"));
    s.add(number_setting("diffusion.chi_per_mm", 140.0, "1/mm", 1e-3, 1e5,
                         "membrane surface-to-volume ratio"));
    s.add(number_setting("diffusion.cm_uF_per_cm2", 1.0, "uF/cm^2", 1e-3, 100,
                         "membrane capacitance"));
    s.add(number_setting("diffusion.dt_ms", 0.1, "ms", 1e-5, 100,
                         "implicit (backward Euler) time step"));
    s.add(number_setting("diffusion.duration_ms", 20.0, "ms", 0, 1e6, "simulated time"));
    s.add(number_setting("diffusion.output_every_ms", 1.0, "ms", 1e-5, 1e6,
                         "interval between written frames"));
    s.add(number_setting("diffusion.initial_mV", 100.0, "mV", -1e4, 1e4,
                         "initial potential inside the corner sphere (0 elsewhere)"));
    s.add(number_setting("diffusion.initial_radius_mm", 1.5, "mm", 0, 1000,
                         "radius of the initial sphere at the origin corner"));
    s.add(choice_setting("ep.model", "ord-epi", ep::ionic_model_ids(),
                         "ventricular ionic model (O'Hara-Rudy with Dutta's sodium current, as "
                         "the reference study); for a family with cell types (tt2006-*, ord-*, "
                         "ord-original-*) endo cells fill the ventricular endo layer and epi "
                         "cells the rest"));
    std::vector<std::string> atrial = ep::ionic_model_ids();
    atrial.insert(atrial.begin(), "ventricular");
    s.add(choice_setting("ep.atrial_model", "courtemanche", atrial,
                         "ionic model of the atria (ventricular: the ventricles' epi cell)"));
    s.add(number_setting("ep.apex_apd_shortening", 0.17, "", 0, 0.9,
                         "APD90 shortening at the apex against the base, by a gKs factor linear "
                         "in the height above the apex (0: none)"));
    s.add(integer_setting("ep.prepace_max_beats", 500, 0, 100000,
                          "single-cell pacing to the limit cycle at beat.cycle_length_ms before "
                          "the tissue starts (0: the models' published initial states)"));
    s.add(number_setting("ep.prepace_tolerance", 1e-4, "", 1e-12, 1,
                         "limit cycle reached when no state changes by more than this (relative) "
                         "from one beat to the next"));
    s.add(number_setting("ep.activation_threshold_mV", -20.0, "mV", -80, 40,
                         "whole-heart activation time: first upward crossing of this potential "
                         "(atrial cells in tissue overshoot 0 mV by a few mV only)"));
    s.add(number_setting("ep.dt_ms", 0.05, "ms", 1e-4, 1,
                         "monodomain time step (the coarse beat's leads at 0.02 ms correlate with "
                         "these at r >= 0.9994, docs/ep.md)"));
    s.add(number_setting("ep.rest_dt_ms", 0.5, "ms", 0, 10,
                         "monodomain step while the tissue rests (no node's potential changing "
                         "faster than ep.rest_rate_mV_per_ms or above ep.activation_threshold_mV, "
                         "no stimulus within the step); at most ep.dt_ms: always ep.dt_ms"));
    s.add(number_setting("ep.rest_rate_mV_per_ms", 0.05, "mV/ms", 0, 10,
                         "fastest potential change over a step that counts as rest (the coarse "
                         "beat's nodes settle below 0.03 mV/ms 40 ms after repolarising)"));
    s.add(number_setting("ep.theta", 0.5, "", 0.5, 1,
                         "diffusion time scheme: 0.5 Crank-Nicolson, 1 backward Euler"));
    s.add(choice_setting("ep.splitting", "godunov", {"godunov", "strang"},
                         "operator splitting of reaction and diffusion"));
    s.add(flag_setting("ep.lumped_mass", false,
                       "lumped (row-sum) mass matrix in the diffusion step"));
    s.add(number_setting("ep.chi_per_mm", 140.0, "1/mm", 1e-3, 1e5,
                         "membrane surface-to-volume ratio"));
    s.add(number_setting("ep.cm_uF_per_cm2", 1.0, "uF/cm^2", 1e-3, 100, "membrane capacitance"));
    s.add(number_setting("ep.relative_tolerance", 1e-6, "", 1e-14, 1e-3,
                         "iterative diffusion solves: ||r||/||b|| target (1e-6 of ~85 mV is 1e-4 "
                         "mV; P8 and APD unchanged vs 1e-8)"));
    s.add(choice_setting("ep.linear_solver", "cg", {"cholmod", "umfpack", "cg", "cg-ichol"},
                         "solver of the diffusion step (cg: Jacobi-preconditioned, warm-started)"));
    s.add(number_setting("ep.cv_along_mm_per_s", 800.0, "mm/s", 10, 10000,
                         "target conduction velocity along fibres"));
    s.add(number_setting("ep.cv_across_mm_per_s", 550.0, "mm/s", 10, 10000,
                         "target conduction velocity across fibres"));
    s.add(
        number_setting("ep.fast_endocardial_cv_mm_per_s", 0.0, "mm/s", 0, 10000,
                       "Purkinje-like fast endocardial layer: the ventricular cells with a "
                       "face on the LV or RV endocardium conduct isotropically at about this "
                       "velocity (conductivity scaled by its square over ep.cv_along_mm_per_s), "
                       "spreading the root sites' activation over the endocardium (0: no layer)"));
    s.add(number_setting("ep.fast_endocardial_height", 0.9, "", 0, 1,
                         "fast endocardial layer: up to this fraction of the ventricles' height "
                         "above the apex (the base above it activates last, Durrer et al. 1970)"));
    s.add(text_setting("ep.cache_dir", "runs/cache", "",
                       "folder of cached calibrations (conductivities per model, dx, dt)"));
    s.add(number_setting("beat.duration_ms", 850.0, "ms", 1, 1e5,
                         "simulated time of the beat (one cycle by default)"));
    s.add(flag_setting("beat.overlap_torso", true,
                       "dynamic beat: each ECG frame's torso work (conductor move, layer remesh, "
                       "forward solve) runs on a second thread while EP and mechanics go on to "
                       "the next frame; the same leads, less wall time where either side leaves "
                       "a core idle (single-threaded solves, TetGen, METIS)"));
    s.add(
        integer_setting("beat.overlap_blas_threads", 1, 0, 1024,
                        "dynamic beat with overlap_torso: the BLAS's threads (OpenBLAS) while the "
                        "two threads run, whose waiting workers otherwise take cycles from the "
                        "other thread (coarse restart 200-260 ms on 2 cores: 3.3 min at 1 against "
                        "3.6 at 2); 0: the BLAS's own count"));
    s.add(flag_setting("beat.reload_cache", true,
                       "reuse the state after the passive inflation from ep.cache_dir/reload when "
                       "the model, EP, mechanics and beat settings are the same (the inflation "
                       "takes minutes)"));
    s.add(number_setting("beat.output_every_ms", 4.0, "ms", 0.01, 1000,
                         "interval of ECG samples and BSPM frames (the moving heart: a remesh "
                         "and forward solve each)"));
    s.add(number_setting("beat.vm_every_ms", 5.0, "ms", 0.01, 1e5, "interval of Vm snapshots"));
    s.add(text_setting(
        "beat.bspm_map_times_ms", "auto", "ms",
        "instants of the BSPM maps, comma-separated, or auto (peaks of the surface RMS in the "
        "QRS and after it)"));
    s.add(number_setting("beat.movie_every_ms", 5.0, "ms", 0.01, 1e5,
                         "interval of BSPM movie frames"));
    s.add(number_setting("beat.cycle_length_ms", 850.0, "ms", 100, 1e4,
                         "cycle length of the sinus rhythm"));
    s.add(integer_setting("beat.beats", 1, 1, 1000,
                          "number of sinus beats (stimuli repeat every cycle)"));
    s.add(number_setting("beat.periodic_volume_ml", 1.0, "mL", 0, 1e3,
                         "a beat counts as periodic when no ventricular EDV or ESV changed by "
                         "more than this from the beat before (metric periodic_from_beat)"));
    s.add(number_setting("beat.periodic_pressure_mmhg", 1.0, "mmHg", 0, 1e3,
                         "a beat counts as periodic when, besides its volumes "
                         "(beat.periodic_volume_ml), no arterial systolic or diastolic or "
                         "ventricular peak pressure changed by more than this"));
    s.add(number_setting("beat.av_delay_ms", 120.0, "ms", 0, 1000,
                         "sinus-node stimulus to the first ventricular root site"));
    s.add(number_setting("beat.stimulus_uA_per_cm3", 100000.0, "uA/cm^3", 0, 1e8,
                         "strength of the sinus-node and root-site stimuli (2 ms)"));
    add_circulation_settings(s);
    s.add(number_setting("mech.dt_ms", 2.0, "ms", 0.01, 50,
                         "electromechanical coupling step: one mechanics step, EP sub-steps "
                         "inside (4 ms fails in isovolumic relaxation, docs/mechanics.md)"));
    s.add(choice_setting("mech.linear_solver", "umfpack",
                         {"umfpack", "umfpack-gmres", "block", "symmetric"},
                         "linear solver of the heart's Newton iterations (umfpack-gmres: GMRES "
                         "preconditioned by an earlier LU, refactorized when it slows down)"));
    s.add(number_setting("mech.newton_reuse_contraction", 0.85, "", 0.01, 0.99,
                         "modified Newton: a step on the last factorization is kept while it "
                         "shrinks the residual to this fraction or less; otherwise the tangent "
                         "is factorized anew (the cost of tens of stale iterations on the coarse "
                         "heart)"));
    s.add(integer_setting("mech.newton_anderson_depth", 5, 0, 50,
                          "modified Newton: each step on the last factorization is combined with "
                          "up to this many earlier ones (Anderson acceleration) so that the modes "
                          "the old tangent misses converge without a new factorization (0: off)"));
    s.add(integer_setting("mech.newton_krylov_rescue", 0, 0, 1000,
                          "modified Newton of the beat: when the stale steps stop contracting, "
                          "GMRES on the current tangent preconditioned by the kept factorization, "
                          "within this many iterations, before a new factorization (0: the "
                          "factorization at once; one costs about a hundred GMRES iterations on "
                          "the coarse heart)"));
    s.add(integer_setting("mech.newton_stale_iterations_per_factorization", 30, 0, 10000,
                          "modified Newton of the beat: the tangent is factorized anew once the "
                          "steps on the last factorization have taken this many iterations more "
                          "than the fewest of them (0: only when a stale step stops contracting)"));
    s.add(number_setting("mech.newton_tolerance_mN", 0.1, "mN", 1e-12, 1e3,
                         "Newton of the heart stops when the residual norm is below this (or 1e-6 "
                         "of its first value); through the step's tangent (mass / (beta dt^2) and "
                         "Rayleigh damping, above 10 mN/mm per node for dt <= 2 ms) that is a "
                         "displacement error below 1e-2 mm (the coarse beat to 420 ms: EF, "
                         "volumes and pressures as at 0.01 mN to four digits, 24% fewer Newton "
                         "iterations)"));
    s.add(integer_setting("mech.gmres_max_iterations", 40, 2, 1000,
                          "umfpack-gmres and block: GMRES iteration cap; a quarter of it used "
                          "makes the next Newton iteration refactorize"));
    s.add(number_setting("mech.gmres_tolerance", 1e-8, "", 1e-14, 0.5,
                         "umfpack-gmres and block: GMRES relative residual per Newton step (an "
                         "inexact Newton step contracts the residual by about this factor)"));
    s.add(choice_setting("mech.tension_model", "land2017", ep::tension_model_ids(),
                         "active tension model at the ventricular EP nodes"));
    s.add(choice_setting("mech.atrial_tension_model", "rice2008", ep::tension_model_ids(),
                         "active tension model at the atrial EP nodes (the reference study: Rice "
                         "2008 with rat parameters)"));
    s.add(choice_setting("mech.troponin_coupling", "strong", {"weak", "strong"},
                         "ventricular troponin C: the ionic model's own buffer (weak coupling), "
                         "or Land 2017's troponin binding in its place (strong, as the reference "
                         "study; needs ep.model ord-* and mech.tension_model land2017)"));
    s.add(number_setting("mech.newmark_gamma", 0.6, "", 0.5, 1,
                         "Newmark gamma, beta = (gamma + 1/2)^2 / 4; above 1/2 the scheme damps "
                         "the highest frequencies, which the trapezoidal rule (0.5) leaves to "
                         "ring when the valves switch"));
    s.add(choice_setting("mech.tension_stretch_rate", "zero", {"mechanics", "implicit", "zero"},
                         "velocity dependence of the tension: zero (none), mechanics (the "
                         "mechanics' fibre stretch rate one step behind: on the coarse atria it "
                         "reached 0.09 1/ms and Rice 2008 then 223 kPa), or implicit (Land's "
                         "distortions respond to the step's own stretch change inside the "
                         "mechanics' Newton; models without them, Rice 2008, see zero)"));
    s.add(
        choice_setting("mech.rayleigh_stiffness", "reference", {"step", "reference"},
                       "stiffness of the Rayleigh damping: the unloaded tangent at the "
                       "reference (positive semi-definite: it only dissipates), or the tangent at "
                       "each step's start (follower pressure and compressive stress can make it "
                       "indefinite; the coarse heart's atrial systole then stalled at 68.5 ms)"));
    s.add(number_setting("mech.rayleigh_stiffness_ms", 40.0, "ms", 0, 1000,
                         "stiffness-proportional Rayleigh damping beta_R (the reference study's "
                         "0.04 s)"));
    s.add(number_setting("mech.rayleigh_mass_per_ms", 0.1, "1/ms", 0, 100,
                         "mass-proportional Rayleigh damping alpha_R (the reference study's "
                         "100 1/s)"));
    s.add(integer_setting("mech.reload_steps", 4, 1, 1000,
                          "load steps of the passive inflation to the diastatic pressures"));
    s.add(choice_setting("mech.reference", "unloaded", {"unloaded", "imaged"},
                         "the solid's stress-free reference: unloaded (Sellier's backward "
                         "displacement, so that the diastatic pressures inflate it to the imaged "
                         "heart) or the imaged heart itself (then inflated beyond it)"));
    s.add(number_setting("mech.unloading_tolerance_mm", 1.0, "mm", 1e-6, 10,
                         "unloading: at convergence the inflated reference lies within this of "
                         "the imaged heart at every node the last update moved in full, and "
                         "within a tenth of it on average (on the coarse heart a few fat nodes "
                         "stay 0.9 mm off while the mean falls to 0.003 mm)"));
    s.add(choice_setting("mech.unloaded_part", "ventricles", {"ventricles", "heart"},
                         "unloading: the nodes moved to their unloaded positions, those of the "
                         "ventricles, valve plane and fat off the atria (the atria keep their "
                         "imaged reference: on the coarse heart the fixed point diverges in their "
                         "thin walls), or every node"));
    s.add(integer_setting("mech.unloading_max_iterations", 12, 1, 100,
                          "unloading: fixed-point iterations (an inflation each) at most; the "
                          "beat then starts from the last reference inflated"));
    s.add(
        choice_setting("mech.pericardium", "robin", {"contact", "robin", "robin-contact", "none"},
                       "the pericardium: penalty contact of the epicardium with the sac, normal "
                       "springs and dashpots on the epicardium (Pfaller et al. 2019; the default), "
                       "both (the springs, and the sac stops the heart mech.contact_clearance_mm "
                       "short of it), or none"));
    s.add(number_setting("mech.contact_penalty_kPa_per_mm", 200.0, "kPa/mm", 1e-6, 1e6,
                         "pericardium contact: penalty of the epicardium against the sac"));
    s.add(number_setting("mech.contact_smoothing_mm", 0.05, "mm", 1e-4, 10,
                         "pericardium contact: width over which the contact force ramps in "
                         "(quadratically), either side of touching"));
    s.add(number_setting("mech.contact_clearance_mm", 1.5, "mm", 0, 100,
                         "pericardium contact: the heart is stopped this far from the sac (or at "
                         "its reference gap where that is smaller), so that the torso's "
                         "pericardial layer keeps a thickness"));
    s.add(number_setting("mech.robin_normal_kPa_per_mm", 1.0, "kPa/mm", 0, 1e6,
                         "pericardium robin: normal spring stiffness per epicardial area"));
    s.add(choice_setting("mech.robin_extent", "epicardium", {"epicardium", "apex-to-base"},
                         "pericardium robin: springs on the whole epicardium facing the sac, or "
                         "on the ventricles' only, scaled from 1 at the apex to 0 at the valve "
                         "plane (Strocchi et al. 2020)"));
    s.add(number_setting("mech.robin_damping_kPa_ms_per_mm", 5.0, "kPa ms/mm", 0, 1e6,
                         "pericardium robin: normal dashpot per epicardial area"));
    s.add(number_setting("beat.checkpoint_every_ms", 10.0, "ms", 0, 1e5,
                         "coupled beat: interval at which checkpoint.h5 (the whole coupled state) "
                         "is rewritten in the run folder; 0: never"));
    s.add(text_setting(
        "beat.restart_from", "", "",
        "coupled beat: a checkpoint.h5 of an earlier run of the same model and settings to "
        "continue from (its passive inflation and the steps before are not repeated; the new "
        "run's frames start there, its traces and metrics cover the whole beat)"));
    s.add(choice_setting("mech.vessel_tether", "springs", {"held", "springs"},
                         "where the great vessels join the heart: springs on the join faces "
                         "(normal and tangential, mech.vessel_spring_kPa_per_mm), or the nodes "
                         "held (the cells next to a held ring were crushed, some inverted)"));
    s.add(number_setting("mech.vessel_spring_kPa_per_mm", 10.0, "kPa/mm", 1e-6, 1e6,
                         "vessel tether springs: stiffness per join area of the veins"));
    s.add(number_setting("mech.arterial_spring_kPa_per_mm", 10.0, "kPa/mm", 1e-6, 1e6,
                         "vessel tether springs: the same where the aorta and pulmonary trunk "
                         "leave the heart (they move with the AV plane)"));
    s.add(choice_setting("mech.springs_rest_at", "reference", {"reference", "image"},
                         "where the pericardial and tether springs are at rest: the solid's "
                         "(unloaded) reference, so that they carry part of the diastatic load, "
                         "or the imaged heart, so that the myocardium carries all of it"));
    s.add(number_setting("mech.tether_beat_scale", 1.0, "", 0, 1e3,
                         "vessel and arterial tether springs in the beat: their stiffness for the "
                         "motion from the inflated heart on, as a fraction of the inflation's "
                         "(the diastatic force is kept as a preload)"));
    s.add(number_setting("mech.robin_beat_scale", 5.0, "", 0, 1e3,
                         "the same for the pericardial Robin springs (with the apex-to-base "
                         "profile: at the apex; 5 holds the coarse heart's apex within 2 mm)"));
    s.add(choice_setting("mech.robin_beat_profile", "apex-to-base", {"uniform", "apex-to-base"},
                         "pericardial Robin springs in the beat (with mech.robin_extent = "
                         "epicardium): mech.robin_beat_scale everywhere, or on the ventricles "
                         "times a profile falling from 1 at the apex to 0 at the valve plane, so "
                         "that the apex is held and the base descends (Strocchi et al. 2020), "
                         "the atria's springs as in the inflation, which keeps uniform springs; "
                         "the diastatic force is kept"));
    s.add(number_setting("mech.tension_dt_ms", 0.25, "ms", 0, 10,
                         "the tension models' step: once per this much EP time, on its mean "
                         "calcium (at most an EP step: after every EP sub-step; a coupling step "
                         "ends with one)"));
    s.add(number_setting("mech.tension_reference_stretch", 1.1, "", 0.5, 2,
                         "fibre stretch of the solid's reference as the tension models see it "
                         "(their 1 is the slack sarcomere; the unloaded reference lies only 10% "
                         "below the imaged heart; at 1 the coarse beat ejects 43%, "
                         "docs/mechanics.md)"));
    s.add(number_setting("mech.ventricular_t_ref_kPa", 600.0, "kPa", 0, 1e4,
                         "reference tension of the ventricles' tension model (Land 2017: 120; "
                         "with it the coupled heart ejects about 9%, at 480 its rhythm 49%, at "
                         "600 51%, docs/mechanics.md)"));
    s.add(number_setting("mech.atrial_t_ref_kPa", 360.0, "kPa", 0, 1e4,
                         "reference tension of the atria's tension model (Rice 2008: 120; with "
                         "it atrial contraction adds 5.5% to the coarse LV against the reference "
                         "study's 11%, with 360 9%, docs/mechanics.md)"));
    s.add(number_setting("mech.active_sheet_fraction", 0.0, "", 0, 1,
                         "myocardium: active stress along the sheet (transmural) as a fraction "
                         "of the fibre tension"));
    s.add(number_setting("mech.active_normal_fraction", 0.4, "", 0, 1,
                         "myocardium: active stress along the sheet-normal (in the wall, across "
                         "the fibres) as a fraction of the fibre tension (Lin & Yin 1998 measured "
                         "about 0.4)"));
    s.add(choice_setting("mech.myocardium_law", "usyk", {"usyk", "guccione", "holzapfel-ogden"},
                         "passive law of the myocardium with its published parameters: Usyk et "
                         "al. 2000 with Gurev et al. 2015's (the reference study's), Guccione et "
                         "al. 1991 (canine, transversely isotropic) or Holzapfel & Ogden 2009"));
    s.add(number_setting("mech.myocardium_stiffness_scale", 1.0, "", 1e-3, 1e3,
                         "factor on the myocardium's passive stress parameters (C of Usyk and "
                         "Guccione, the a's of Holzapfel-Ogden): softer tissue unloads to a "
                         "smaller reference that the diastatic pressures stretch further"));
    s.add(number_setting("mech.valve_mu_kPa", 50.0, "kPa", 1e-3, 1e5,
                         "shear modulus of the valve plane and annulus (neo-Hookean)"));
    s.add(number_setting("mech.fat_mu_kPa", 2.0, "kPa", 1e-3, 1e5,
                         "shear modulus of the epicardial fat (neo-Hookean)"));
    s.add(number_setting("mech.fat_bulk_kPa", 1000.0, "kPa", 1e-3, 1e6,
                         "bulk modulus of the epicardial fat (the tissues' 1000 kPa: nearly "
                         "incompressible)"));
    s.add(choice_setting("mech.epicardial_fat", "conductor", {"conductor", "solid"},
                         "the epicardial fat: left out of the solid, so that the pericardial "
                         "springs act on the myocardium beneath it and the conductor's fat follows "
                         "the harmonic extension of the myocardium's motion, or solved with the "
                         "heart (neo-Hookean, mech.fat_mu_kPa; the soft P2 fat folds in "
                         "contraction, docs/mechanics.md)"));
    s.add(number_setting("mech.output_every_ms", 5.0, "ms", 0.01, 1e5,
                         "interval of the deforming-heart frames"));
    for (const char* v : {"enddiastatic", "enddiastolic", "endsystolic"})
      s.add(number_setting(std::string("study.") + v + "_ms", -1.0, "ms", -1, 1e5,
                           std::string("study static-vs-dynamic: time of the ") + v +
                               " frame (-1: from the dynamic beat's LV volume curve)"));
    s.add(choice_setting("forward.passive_tissue_motion", "harmonic", {"harmonic", "solid"},
                         "moving heart: the conductor's valve plane and fat follow the harmonic "
                         "extension of the myocardium's motion, or the solid's own P2 "
                         "displacement (exact, but it carries the coarse solid's crumpling of "
                         "the fat into the conductor's surface)"));
    s.add(number_setting("forward.sac_clearance_mm", 2.0, "mm", 0, 20,
                         "moving heart: passive heart tissue (fat, valves, vessel stubs) that the "
                         "harmonic extension would bring nearer the cavity wall than this (or "
                         "than its imaged gap where that is smaller) slides on the wall at that "
                         "distance, frictionless, as the pericardium holds the fat in; 0: off. "
                         "About the surface's edge length, so that no triangle between held nodes "
                         "cuts a ridge of the wall (at 1 mm the coarse beat at 600 kPa crossed "
                         "one at 288 ms)"));
    s.add(number_setting("forward.layer_min_dihedral_deg", 0.3, "deg", 0, 30,
                         "moving heart: a remeshed or carried pericardial layer with a smaller "
                         "dihedral angle is rejected (the surfaces are kept, so their triangles "
                         "bound it); a carried one is then remeshed"));
    s.add(integer_setting("forward.layer_max_flips", 1000, 0, 1000000,
                          "moving heart: a carried pericardial layer's inverted or flat tets are "
                          "first mended by up to this many flips of its interior faces and edges "
                          "(where the heart slides along the wall), its surfaces kept; a remesh "
                          "follows only if some are left (0: no flips)"));
    s.add(integer_setting("forward.max_held_frames", 3, 0, 1000000,
                          "moving heart: a frame whose conductor cannot be built (a cell the "
                          "untangling leaves inverted, a layer that fails) is solved on the last "
                          "frame's conductor, counted in conductor_held_frames, up to this many "
                          "frames in a row; then the beat stops with the error (0: stop at once). "
                          "A static variant takes the nearest heart frame within this many that "
                          "can be built (static_frames_moved in manifest.json)"));
    s.add(integer_setting("forward.kept_factor_iterations", 20, 0, 10000,
                          "moving heart: a frame whose layer was carried along keeps the last "
                          "factorization as the preconditioner of CG on its conductor, until a "
                          "solve takes more than this many iterations (a factorization costs "
                          "about 40 solves on the coarse torso; 0: factorize every frame)"));
    s.add(
        choice_setting("forward.layer_update", "keep", {"keep", "remesh"},
                       "moving heart: carry the last remeshed pericardial layer along while "
                       "its tets stay valid (none inverted, above forward.layer_min_dihedral_deg; "
                       "no TetGen, the conductor's sparsity and symbolic factorization kept), or "
                       "remesh it every frame"));
    s.add(number_setting("forward.monodomain_along_S_per_m", 0.1334, "S/m", 1e-6, 100,
                         "forward --model: myocardial monodomain conductivity along fibres (the "
                         "Niederer et al. 2011 harmonic mean); sigma_i and sigma_e follow from the "
                         "benchmark's ratios"));
    s.add(number_setting("forward.monodomain_across_S_per_m", 0.0176, "S/m", 1e-6, 100,
                         "forward --model: the same across fibres"));
    s.add(number_setting("forward.atrial_monodomain_along_S_per_m", 0.0, "S/m", 0, 100,
                         "forward --model: atrial monodomain conductivity along fibres (0: the "
                         "ventricular value)"));
    s.add(number_setting("forward.atrial_monodomain_across_S_per_m", 0.0, "S/m", 0, 100,
                         "forward --model: the same across fibres (0: the ventricular value)"));
    s.add(choice_setting("model.preset", "default", {"coarse", "default", "fine"},
                         "built-in heart-in-torso resolution (coarse: tests and CI)"));
    s.add(number_setting("model.heart_mm", 0.0, "mm", 0, 50,
                         "element size of the myocardium = EP resolution (0: preset)"));
    s.add(number_setting("model.torso_mm", 0.0, "mm", 0, 200,
                         "element size of the torso (0: preset)"));
    s.add(number_setting("model.mech_mm", 0.0, "mm", 0, 50,
                         "element size of the quadratic mechanics mesh (0: preset)"));
    s.add(number_setting("model.layer_mm", 3.0, "mm", 0.5, 30,
                         "pericardial layer between the epicardium and the cavity wall"));
    s.add(number_setting("model.azimuth_deg", 45.0, "deg", 0, 90,
                         "long axis: angle from the sagittal plane toward the left"));
    s.add(number_setting("model.elevation_deg", 30.0, "deg", 0, 90,
                         "long axis: angle below the transverse plane"));
    s.add(number_setting("model.endo_helix_deg", 60.0, "deg", -90, 90,
                         "helix angle at the endocardium"));
    s.add(number_setting("model.epi_helix_deg", -60.0, "deg", -90, 90,
                         "helix angle at the epicardium"));
    s.add(text_setting("model.cache_dir", "runs/cache", "",
                       "folder of built models, one per settings hash"));
    // Passive-tissue conductivities at low frequency (the myocardium uses the EP tensors).
    const std::pair<const char*, std::pair<double, const char*>> sigma[] = {
        {"blood", {0.67, "Geddes and Baker 1967"}},
        {"lungs", {0.04, "Gabriel et al. 1996, inflated lung"}},
        {"liver", {0.03, "Gabriel et al. 1996"}},
        {"bone", {0.011, "Akhtari et al. 2002, cancellous and cortical combined"}},
        {"fat", {0.025, "Gabriel et al. 1996"}},
        {"torso", {0.2, "common bulk value of ECG torso models: muscle, fat, connective tissue"}},
        {"pericardial_layer", {0.2, "pericardial fluid and connective tissue, taken as torso"}},
        {"surrounding_tissue", {0.2, "mediastinal connective tissue, taken as torso"}},
        {"valve_plane", {0.2, "fibrous annulus, taken as connective tissue"}},
        {"vessel_wall", {0.2, "connective tissue"}},
    };
    for (const auto& [name, v] : sigma)
      s.add(number_setting(std::string("conductivity.") + name + "_S_per_m", v.first, "S/m", 1e-6,
                           100, std::string("conductivity (") + v.second + ")"));
    s.add(choice_setting(
        "validate.alignment", "xcorr", {"xcorr", "qrs-onset"},
        "align by the best mean correlation within the lag window, or by QRS onset"));
    s.add(number_setting("validate.max_lag_ms", 150.0, "ms", 0, 2000,
                         "xcorr: lag window around QRS-onset alignment"));
    s.add(choice_setting("validate.normalisation", "lead-II-R", {"lead-II-R", "zscore", "none"},
                         "scale traces by the lead-II R peak (as Moss et al. 2021), z-score each "
                         "lead, or not at all"));
    s.add(number_setting("validate.notch_hz", 50.0, "Hz", 0, 1000,
                         "power-line notch on measured signals (0: off)"));
    s.add(flag_setting("validate.baseline_removal", true,
                       "remove baseline wander from measured signals (median filters)"));
    return s;
  }();
  return schema;
}

} // namespace beatfield
