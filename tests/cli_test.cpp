// End to end: the beatfield program as a user runs it.
#include "core/io/opencarp.hpp"
#include "core/io/vtk_xml.hpp"
#include "core/io/xdmf.hpp"
#include "core/mesh_measures.hpp"
#include "ecg/ecg_csv.hpp"
#include "ecg/signal_filters.hpp"
#include "test_helpers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sstream>

namespace {

int run(const std::string& args, const std::filesystem::path& log) {
  const std::string cmd = std::string(BEATFIELD_EXE) + " " + args + " > " + log.string() + " 2>&1";
  return WEXITSTATUS(std::system(cmd.c_str()));
}

nlohmann::json json_of(const std::filesystem::path& f) {
  return nlohmann::json::parse(std::ifstream(f));
}

// One column of a run's CSV table, by its header name.
std::vector<double> csv_column(const std::filesystem::path& file, const std::string& column) {
  std::ifstream csv(file);
  std::string line, cell;
  std::getline(csv, line);
  long index = 0;
  for (std::istringstream h(line); std::getline(h, cell, ',') && cell != column;) ++index;
  std::vector<double> values;
  if (cell != column) {
    ADD_FAILURE() << file << " has no column " << column;
    return values;
  }
  while (std::getline(csv, line)) {
    std::istringstream r(line);
    for (long k = 0; k <= index; ++k) std::getline(r, cell, ',');
    values.push_back(std::strtod(cell.c_str(), nullptr));
  }
  return values;
}

} // namespace

TEST(Cli, HelpListsTheSubcommands) {
  const auto dir = beatfield::test::temp_dir("cli");
  ASSERT_EQ(run("--help", dir / "help.txt"), 0);
  const std::string help = beatfield::test::read_text(dir / "help.txt");
  for (const char* sub : {"beat", "mesh", "config", "bench"})
    EXPECT_NE(help.find(sub), std::string::npos) << sub;
  EXPECT_NE(run("nonsense", dir / "bad.txt"), 0);
}

TEST(Cli, DiffusionRunsThePipelineAndWritesTheRunFolder) {
  const auto dir = beatfield::test::temp_dir("cli");
  const auto out = dir / "run";
  ASSERT_EQ(run("diffusion --quiet --set diffusion.duration_ms=2 --set slab.order=2 --set "
                "slab.resolution_mm=1 --out " +
                    out.string(),
                dir / "log.txt"),
            0)
      << beatfield::test::read_text(dir / "log.txt");
  const auto metrics = json_of(out / "metrics.json");
  // The implicit scheme with consistent mass conserves the integral of V exactly: round-off only.
  EXPECT_LT(metrics["charge_drift_rel"].get<double>(), 1e-12);
  EXPECT_NEAR(metrics["mesh_volume_mm3"].get<double>(), 20.0 * 7.0 * 3.0, 1e-9);
  EXPECT_NEAR(metrics["boundary_area_mm2"].get<double>(), 2 * (20 * 7 + 7 * 3 + 20 * 3), 1e-9);
  EXPECT_EQ(metrics["frames_written"].get<int>(), 3);
  const auto manifest = json_of(out / "manifest.json");
  EXPECT_EQ(manifest["config"]["slab"]["order"], 2);
  EXPECT_EQ(manifest["config"]["diffusion"]["duration_ms"], 2.0);
  EXPECT_TRUE(manifest["stage_seconds"].contains("factorization"));
  EXPECT_NE(manifest["status"].get<std::string>().find("completed"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(out / "potential.xdmf"));
  EXPECT_TRUE(std::filesystem::exists(out / "mesh.vtu"));
  // The echoed study file reproduces the run's configuration.
  ASSERT_EQ(run("config --study " + (out / "study.toml").string(), dir / "echo.txt"), 0);
  EXPECT_EQ(beatfield::test::read_text(dir / "echo.txt"),
            beatfield::test::read_text(out / "study.toml"));
}

TEST(Cli, BadSettingIsAClearErrorNamingTheKey) {
  const auto dir = beatfield::test::temp_dir("cli");
  EXPECT_EQ(run("beat --set slab.order=3 --out " + (dir / "r").string(), dir / "log.txt"), 1);
  const std::string log = beatfield::test::read_text(dir / "log.txt");
  EXPECT_NE(log.find("slab.order"), std::string::npos) << log;
  EXPECT_NE(log.find("out of range"), std::string::npos) << log;
}

TEST(Cli, MeshBoxConvertAndInfo) {
  const auto dir = beatfield::test::temp_dir("cli");
  ASSERT_EQ(
      run("mesh box " + (dir / "b.msh").string() + " --size 2 1 1 --cells 4 2 2", dir / "1.txt"),
      0);
  ASSERT_EQ(run("mesh convert " + (dir / "b.msh").string() + " " + (dir / "b.vtu").string() +
                    " --quadratic",
                dir / "2.txt"),
            0);
  ASSERT_EQ(run("mesh info " + (dir / "b.vtu").string() + " --out " + (dir / "info").string(),
                dir / "3.txt"),
            0);
  const auto metrics = json_of(dir / "info" / "metrics.json");
  EXPECT_NEAR(metrics["volume_label_1_mm3"].get<double>(), 2.0, 1e-12);
  EXPECT_EQ(metrics["inverted_cells"].get<int>(), 0);
  EXPECT_NE(beatfield::test::read_text(dir / "3.txt").find("P2 tet mesh"), std::string::npos);
}

TEST(Cli, ValidateGivesROfOneForAResampledShiftedCopyOfTheMeasuredBeat) {
  const auto measured =
      std::filesystem::path(BEATFIELD_SHARED_DATA) / "measured/ptbxl_cinc2021/HR06004";
  if (!std::filesystem::exists(measured.string() + ".hea")) GTEST_SKIP() << "no shared data";
  const auto dir = beatfield::test::temp_dir("cli");
  ASSERT_EQ(run("ecg median-beat --quiet --measured " + measured.string() + " --out " +
                    (dir / "median").string(),
                dir / "1.txt"),
            0)
      << beatfield::test::read_text(dir / "1.txt");
  // The "simulation": the median beat resampled from 500 to 1000 Hz and delayed by 37 ms.
  const beatfield::ecg::EcgRecord beat = beatfield::ecg::read_ecg_csv(dir / "median/leads.csv");
  beatfield::ecg::EcgRecord sim = beat;
  const Eigen::MatrixXd up = beatfield::ecg::resample(beat.mV, beat.fs_hz, 1000);
  sim.fs_hz = 1000;
  sim.mV.resize(up.rows(), up.cols());
  for (Eigen::Index k = 0; k < up.rows(); ++k)
    sim.mV.row(k) = up.row(std::max<Eigen::Index>(0, k - 37));
  std::filesystem::create_directories(dir / "sim");
  beatfield::ecg::write_ecg_csv(dir / "sim/leads.csv", sim);
  ASSERT_EQ(run("validate --measured " + measured.string() + " --sim " + (dir / "sim").string() +
                    " --out " + (dir / "v").string(),
                dir / "2.txt"),
            0)
      << beatfield::test::read_text(dir / "2.txt");
  const auto m = json_of(dir / "v/metrics.json");
  EXPECT_NEAR(m["alignment_lag_ms"].get<double>(), -37, 1);
  for (const auto& lead : beatfield::ecg::kTwelveLeads)
    EXPECT_GT(m["r_" + lead].get<double>(), 0.9999) << lead;
  EXPECT_GT(m["r_mean_9"].get<double>(), 0.9999);
  EXPECT_NEAR(m["qt_diff_II_ms"].get<double>(), 0, 2);
  EXPECT_NEAR(m["measured_hr_bpm"].get<double>(),
              json_of(dir / "median/metrics.json")["measured_hr_bpm"].get<double>(), 1e-9);
  EXPECT_GE(m["measured_beats_used"].get<int>(), 8);
  for (const char* f :
       {"report.md", "metrics.csv", "overlay.png", "aligned_beats.csv", "manifest.json"})
    EXPECT_TRUE(std::filesystem::exists(dir / "v" / f)) << f;
  // Run against run: identical beats correlate perfectly with no lag.
  ASSERT_EQ(run("validate --ref " + (dir / "sim").string() + " --sim " + (dir / "sim").string() +
                    " --out " + (dir / "rr").string(),
                dir / "3.txt"),
            0)
      << beatfield::test::read_text(dir / "3.txt");
  const auto rr = json_of(dir / "rr/metrics.json");
  EXPECT_NEAR(rr["r_mean_12"].get<double>(), 1.0, 1e-12);
  EXPECT_EQ(rr["alignment_lag_ms"].get<double>(), 0.0);
  // Exactly one reference is required.
  EXPECT_NE(run("validate --sim " + (dir / "sim").string(), dir / "4.txt"), 0);
}

TEST(Cli, ForwardDipoleAtTheCentreOfASphere) {
  // Closed form for a dipole at the centre of an insulated sphere: phi = 3 p cos(theta) / (4 pi
  // sigma R^2).
  const auto dir = beatfield::test::temp_dir("cli");
  ASSERT_EQ(run("mesh sphere " + (dir / "s.vtu").string() +
                    " --radii 50 --subdivisions 3 --max-volume 25",
                dir / "1.txt"),
            0)
      << beatfield::test::read_text(dir / "1.txt");
  ASSERT_EQ(run("forward --quiet --mesh " + (dir / "s.vtu").string() +
                    " --conductivity 1=0.2 --dipole 0,0,0,0,0,1e-5 --out " + (dir / "f").string(),
                dir / "2.txt"),
            0)
      << beatfield::test::read_text(dir / "2.txt");
  std::ifstream csv(dir / "f/surface_potentials.csv");
  std::string line;
  std::getline(csv, line);
  double num = 0, den = 0;
  int rows = 0;
  while (std::getline(csv, line)) {
    double node, x, y, z, phi;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf", &node, &x, &y, &z, &phi), 5);
    const double r = std::sqrt(x * x + y * y + z * z);
    const double exact = 1e3 * 3 * 1e-5 * (z / r) / (4 * M_PI * 0.2 * std::pow(50e-3, 2)); // mV
    num += (phi - exact) * (phi - exact), den += exact * exact, ++rows;
  }
  EXPECT_GT(rows, 600);
  EXPECT_LT(std::sqrt(num / den), 0.07); // P1 direct point source, h ~ 5 mm: 4.5% measured
  // A label without conductivity is refused, naming it.
  EXPECT_EQ(run("forward --mesh " + (dir / "s.vtu").string() +
                    " --conductivity 2=0.2 --dipole 0,0,0,0,0,1 --out " + (dir / "g").string(),
                dir / "3.txt"),
            1);
  EXPECT_NE(beatfield::test::read_text(dir / "3.txt").find("label 1"), std::string::npos);
}

TEST(Cli, AFailedRunIsMarkedInItsManifest) {
  const auto dir = beatfield::test::temp_dir("cli");
  // A dipole outside the conductor fails after the run folder exists.
  ASSERT_EQ(run("mesh sphere " + (dir / "s.vtu").string() + " --radii 10 --subdivisions 1",
                dir / "1.txt"),
            0);
  EXPECT_EQ(run("forward --mesh " + (dir / "s.vtu").string() +
                    " --conductivity 1=0.2 --dipole 50,0,0,0,0,1 --out " + (dir / "f").string(),
                dir / "2.txt"),
            1);
  EXPECT_NE(beatfield::test::read_text(dir / "2.txt").find("outside the conductor"),
            std::string::npos);
  EXPECT_NE(json_of(dir / "f/manifest.json")["status"].get<std::string>().find("failed"),
            std::string::npos);
  // A mesh label without a conductivity is an error naming the label.
  EXPECT_NE(run("forward --mesh " + (dir / "s.vtu").string() +
                    " --conductivity 2=0.2 --dipole 0,0,0,0,0,1 --out " + (dir / "g").string(),
                dir / "3.txt"),
            0);
  EXPECT_NE(beatfield::test::read_text(dir / "3.txt").find("label 1"), std::string::npos)
      << beatfield::test::read_text(dir / "3.txt");
}

TEST(Cli, ModelBuildWritesMeshesPreviewAndMetrics) {
  const auto dir = beatfield::test::temp_dir("cli");
  const auto out = dir / "model";
  ASSERT_EQ(run("model build --preset coarse --quiet --out " + out.string(), dir / "log.txt"), 0)
      << beatfield::test::read_text(dir / "log.txt");
  for (const char* f : {"conductor.vtu", "ep.vtu", "mechanics.vtu", "electrodes.csv", "model.json",
                        "preview.png", "manifest.json"})
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  const auto m = json_of(out / "metrics.json");
  EXPECT_GT(m["lv_cavity_ml"].get<double>(), 110);
  EXPECT_LT(m["lv_cavity_ml"].get<double>(), 150);
  EXPECT_GT(m["ra_cavity_ml"].get<double>(), 60);
  EXPECT_EQ(m["inverted_cells"].get<int>(), 0);
  EXPECT_GT(m["ep_nodes"].get<int>(), 1000);
  EXPECT_GT(m["mech_nodes"].get<int>(), m["mech_tets"].get<int>()); // P2: more nodes than tets
  EXPECT_GT(m["conductor_nodes"].get<int>(), m["ep_nodes"].get<int>());
  // The quality bar: every cell of every mesh has its dihedral angles above 5 deg.
  EXPECT_GE(m["min_dihedral_deg"].get<double>(), beatfield::kQualityBarDeg);
  for (const std::string mesh : {"conductor", "ep", "mech"}) {
    EXPECT_EQ(m[mesh + "_cells_under_5_deg"].get<int>(), 0) << mesh;
    EXPECT_GE(m[mesh + "_min_dihedral_deg"].get<double>(), beatfield::kQualityBarDeg) << mesh;
  }
  EXPECT_EQ(m["la_openings"].get<int>(), 3); // the left veins share an ostium (model_test)
}

TEST(Cli, ModelImportOfTheStrocchiHeartGivesAValidModel) {
  const std::filesystem::path s =
      std::filesystem::path(BEATFIELD_SHARED_DATA) / "anatomy/strocchi2020_case01_four_chamber";
  if (!std::filesystem::exists(s)) GTEST_SKIP() << "no shared anatomy data at " << s;
  const auto dir = beatfield::test::temp_dir("cli");
  const std::string walls =
      "lv_myocardium=" + (s / "extracted_regions_left_ventricle.vtk").string() +
      ",rv_myocardium=" + (s / "extracted_regions_right_ventricle.vtk").string() +
      ",la_myocardium=" + (s / "extracted_regions_left_atrium.vtk").string() +
      ",ra_myocardium=" + (s / "extracted_regions_right_atrium.vtk").string();
  // The Strocchi walls are open (epicardium and endocardium with holes at the valves): without
  // --close-holes that is an error naming the file.
  ASSERT_NE(run("model import --quiet --surfaces " + walls + " --out " + (dir / "open").string(),
                dir / "open.txt"),
            0);
  const std::string open_log = beatfield::test::read_text(dir / "open.txt");
  EXPECT_NE(open_log.find("extracted_regions_left_ventricle.vtk"), std::string::npos) << open_log;
  EXPECT_NE(open_log.find("open"), std::string::npos) << open_log;
  // With holes closed, at a crude resolution that keeps the test short.
  const auto out = dir / "model";
  ASSERT_EQ(run("model import --quiet --close-holes --surfaces " + walls +
                    " --set model.preset=coarse --set model.heart_mm=5 --set model.torso_mm=40 "
                    "--set model.mech_mm=10 --out " +
                    out.string(),
                dir / "log.txt"),
            0)
      << beatfield::test::read_text(dir / "log.txt");
  const auto m = json_of(out / "metrics.json");
  EXPECT_EQ(m["inverted_cells"].get<int>(), 0);
  // Myocardial volumes of the patient: all four walls meshed (LV about 170 mL at 2 mm).
  EXPECT_NEAR(m["lv_myocardium_ml"].get<double>(), 170, 25);
  for (const char* w : {"rv_myocardium_ml", "la_myocardium_ml", "ra_myocardium_ml", "lv_blood_ml"})
    EXPECT_GT(m[w].get<double>(), 10) << w;
  // The LV cavity from the mechanics mesh agrees with the conductor's blood pool.
  EXPECT_NEAR(m["lv_cavity_ml"].get<double>() / m["lv_blood_ml"].get<double>(), 1, 0.05);
  EXPECT_GT(m["ep_nodes"].get<int>(), 1000);
}

TEST(Cli, BeatOnTheCoarseModelGivesAPhysiologicalQrs) {
  // Whole-heart EP (sinus node, 120 ms AV delay, endocardial root sites) and the torso forward
  // problem every millisecond, on the coarse built-in model with its fixed geometry.
  const auto dir = beatfield::test::temp_dir("cli");
  const auto out = dir / "beat";
  const std::string cache = BEATFIELD_TEST_CACHE;
  ASSERT_EQ(
      run("beat --fixed-geometry --quiet --set model.preset=coarse --set model.cache_dir=" + cache +
              " --set ep.cache_dir=" + cache +
              " --set beat.output_every_ms=1 --set beat.duration_ms=220 --out " + out.string(),
          dir / "log.txt"),
      0)
      << beatfield::test::read_text(dir / "log.txt");
  for (const char* f : {"leads.csv", "leads.hea", "leads.dat", "ecg.png", "bspm.xdmf", "bspm.avi",
                        "vm.xdmf", "maps.vtu"})
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  EXPECT_GT(std::filesystem::file_size(out / "bspm.avi"), 10000u); // 45 Motion-JPEG frames
  int maps = 0; // the QRS peak (this run stops before the T wave)
  for (const auto& e : std::filesystem::directory_iterator(out))
    maps += e.path().filename().string().rfind("bspm_", 0) == 0 && e.path().extension() == ".png";
  EXPECT_EQ(maps, 1);
  const auto m = json_of(out / "metrics.json");
  // Every ventricular node activates; total ventricular activation of a healthy heart takes
  // 60-110 ms (Durrer et al. 1970), which bounds the QRS.
  EXPECT_EQ(m["ventricular_activated_fraction"].get<double>(), 1.0);
  EXPECT_EQ(m["atrial_activated_fraction"].get<double>(), 1.0);
  // Atria first (sinus node at t = 0), ventricles after the 120 ms AV delay: their first node
  // fires within the 2 ms stimulus.
  EXPECT_LT(m["atrial_activation_first_ms"].get<double>(), 2.0);
  EXPECT_LT(m["atrial_activation_end_ms"].get<double>(), 120.0);
  EXPECT_GE(m["ventricular_activation_first_ms"].get<double>(), 120.0);
  EXPECT_LT(m["ventricular_activation_first_ms"].get<double>(), 122.0);
  EXPECT_GT(m["ventricular_activation_duration_ms"].get<double>(), 60);
  EXPECT_LT(m["ventricular_activation_duration_ms"].get<double>(), 120);
  // Normal axis and R progression: QRS upright in II and V5, mainly negative in aVR and V1.
  const auto ecg = beatfield::ecg::read_ecg_csv(out / "leads.csv");
  auto qrs_extreme = [&](const char* lead, bool max) {
    const int c = ecg.lead_index(lead);
    double v = max ? -1e300 : 1e300;
    for (int k = 120; k < std::min(ecg.num_samples(), 220); ++k) // QRS window after the AV delay
      v = max ? std::max(v, ecg.mV(k, c)) : std::min(v, ecg.mV(k, c));
    return v;
  };
  EXPECT_GT(qrs_extreme("II", true), -qrs_extreme("II", false));
  EXPECT_GT(qrs_extreme("V5", true), -qrs_extreme("V5", false));
  EXPECT_GT(-qrs_extreme("aVR", false), qrs_extreme("aVR", true));
  EXPECT_GT(-qrs_extreme("V1", false), qrs_extreme("V1", true));
  EXPECT_GT(qrs_extreme("II", true), 0.2); // mV

  // forward --model --vm with the beat's own Vm snapshots (every 5 ms) and conductivities gives
  // the beat's leads at those instants; the same Vm as float32 openCARP .igb to float round-off.
  const std::string model_dir = json_of(out / "manifest.json")["model"]["folder"];
  const std::string sigma = " --set forward.monodomain_along_S_per_m=" +
                            std::to_string(m["sigma_m_along_S_per_m"].get<double>()) +
                            " --set forward.monodomain_across_S_per_m=" +
                            std::to_string(m["sigma_m_across_S_per_m"].get<double>()) +
                            " --set forward.atrial_monodomain_along_S_per_m=" +
                            std::to_string(m["sigma_m_atrial_along_S_per_m"].get<double>()) +
                            " --set forward.atrial_monodomain_across_S_per_m=" +
                            std::to_string(m["sigma_m_atrial_across_S_per_m"].get<double>());
  ASSERT_EQ(run("forward --quiet --model " + model_dir + " --vm " + (out / "vm.xdmf").string() +
                    sigma + " --out " + (dir / "fwd").string(),
                dir / "fwd.txt"),
            0)
      << beatfield::test::read_text(dir / "fwd.txt");
  const auto again = beatfield::ecg::read_ecg_csv(dir / "fwd" / "leads.csv");
  const std::string surface_csv =
      beatfield::test::read_text(dir / "fwd" / "surface_potentials.csv");
  EXPECT_EQ(surface_csv.rfind("node,x,y,z,phi_mV\n", 0), 0u);
  EXPECT_GT(std::count(surface_csv.begin(), surface_csv.end(), '\n'), 1000);
  ASSERT_EQ(again.num_samples(), 45);
  const double scale = ecg.mV.cwiseAbs().maxCoeff();
  for (int k = 0; k < again.num_samples(); ++k)
    for (int c = 0; c < 12; ++c)
      ASSERT_NEAR(again.mV(k, c), ecg.mV(5 * k, c), 1e-4 * scale)
          << "sample " << k << " lead " << c;
  const auto series = beatfield::io::read_xdmf(out / "vm.xdmf");
  beatfield::io::IgbSeries igb;
  igb.times_ms = series.times;
  igb.values.resize(series.point_fields[0].at("vm_mV").cols(),
                    static_cast<Eigen::Index>(series.times.size()));
  for (size_t k = 0; k < series.times.size(); ++k)
    igb.values.col(static_cast<Eigen::Index>(k)) =
        series.point_fields[k].at("vm_mV").row(0).transpose();
  beatfield::io::write_igb(dir / "vm.igb", igb);
  ASSERT_EQ(run("forward --quiet --model " + model_dir + " --vm " + (dir / "vm.igb").string() +
                    sigma + " --out " + (dir / "fwd_igb").string(),
                dir / "igb.txt"),
            0)
      << beatfield::test::read_text(dir / "igb.txt");
  const auto from_igb = beatfield::ecg::read_ecg_csv(dir / "fwd_igb" / "leads.csv");
  EXPECT_LT((from_igb.mV - again.mV).cwiseAbs().maxCoeff(), 1e-3 * scale);
  // A Vm that is not on the EP mesh is an error naming the file.
  beatfield::TetMesh wrong = beatfield::io::read_vtu(model_dir + "/conductor.vtu");
  wrong.point_data = {{"vm_mV", Eigen::RowVectorXd::Zero(wrong.num_points())}};
  beatfield::io::write_vtu(dir / "wrong.vtu", wrong);
  EXPECT_NE(run("forward --model " + model_dir + " --vm " + (dir / "wrong.vtu").string() +
                    " --out " + (dir / "bad").string(),
                dir / "bad.txt"),
            0);
  EXPECT_NE(beatfield::test::read_text(dir / "bad.txt").find("wrong.vtu"), std::string::npos);
  // A model whose electrode file lacks V3 names the missing electrode.
  const auto copy = dir / "model_without_v3";
  std::filesystem::copy(model_dir, copy, std::filesystem::copy_options::recursive);
  std::string csv = beatfield::test::read_text(copy / "electrodes.csv");
  const auto v3 = csv.find("\nV3,");
  csv.erase(v3 + 1, csv.find('\n', v3 + 1) - v3);
  beatfield::test::write_text(copy / "electrodes.csv", csv);
  EXPECT_NE(run("forward --model " + copy.string() + " --vm " + (out / "vm.xdmf").string() +
                    " --out " + (dir / "bad2").string(),
                dir / "bad2.txt"),
            0);
  EXPECT_NE(beatfield::test::read_text(dir / "bad2.txt").find("electrode V3"), std::string::npos)
      << beatfield::test::read_text(dir / "bad2.txt");
  EXPECT_NE(beatfield::test::read_text(dir / "bad.txt").find("EP mesh"), std::string::npos);
}

// `mech land --problem 1` end to end: metrics.json holds the benchmark figure within the spread
// of the converged codes of Land et al. 2015 (4.15-4.19 mm), and the deformation series exists.
TEST(MechLand, Problem1WritesTheTipWithinThePublishedSpread) {
  const auto dir = beatfield::test::temp_dir("mech-land");
  const auto out = dir / "run";
  ASSERT_EQ(run("mech land --problem 1 --steps 10 --quiet --out " + out.string(), dir / "log.txt"),
            0)
      << beatfield::test::read_text(dir / "log.txt");
  const auto metrics = json_of(out / "metrics.json");
  EXPECT_GT(metrics["tip_z_mm"].get<double>(), 4.15);
  EXPECT_LT(metrics["tip_z_mm"].get<double>(), 4.19);
  EXPECT_EQ(metrics["load_reached"].get<double>(), 1.0);
  EXPECT_TRUE(std::filesystem::exists(out / "deformation.xdmf"));
  EXPECT_NE(run("mech land --problem 4 --out " + (dir / "bad").string(), dir / "bad.txt"), 0);
}

// `mech circulation` end to end: the 0D loop becomes periodic, conserves blood, and writes the
// traces, figures and the beat metrics the coupled beat reports too.
TEST(MechCirculation, ZeroDLoopWritesTracesFiguresAndMetrics) {
  const auto dir = beatfield::test::temp_dir("mech-circ");
  const auto out = dir / "run";
  ASSERT_EQ(run("mech circulation --cl 800 --quiet --out " + out.string(), dir / "log.txt"), 0)
      << beatfield::test::read_text(dir / "log.txt");
  for (const char* f : {"circulation.csv", "pv_loops.png", "pressure_volume.png"})
    EXPECT_GT(std::filesystem::file_size(out / f), 1000u) << f;
  const auto m = json_of(out / "metrics.json");
  EXPECT_TRUE(m["converged"].get<bool>());
  EXPECT_LT(m["blood_volume_drift_ml"].get<double>(), 1e-10 * m["blood_volume_ml"].get<double>());
  // Stroke volumes of the two ventricles agree on a periodic beat (mass balance), within 0.5 mL.
  EXPECT_NEAR(m["lv_edv_ml"].get<double>() - m["lv_esv_ml"].get<double>(),
              m["rv_edv_ml"].get<double>() - m["rv_esv_ml"].get<double>(), 0.5);
  // The phases follow each other: isovolumic contraction, ejection, relaxation, filling.
  EXPECT_LT(m["phase_isovolumic_contraction_start_ms"].get<double>(),
            m["phase_ejection_start_ms"].get<double>());
  EXPECT_LT(m["phase_ejection_start_ms"].get<double>(),
            m["phase_isovolumic_relaxation_start_ms"].get<double>());
  EXPECT_LT(m["phase_isovolumic_relaxation_start_ms"].get<double>(),
            m["phase_filling_start_ms"].get<double>());
  const std::string csv = beatfield::test::read_text(out / "circulation.csv");
  EXPECT_EQ(csv.rfind("t_ms,v_la_ml,v_lv_ml", 0), 0u);
  EXPECT_NE(csv.find(",ejection\n"), std::string::npos);
}

// The [circulation] settings reach the loop: over a periodic beat the inertance's pressure
// averages out, so the mean drop across the systemic veins is their resistance times the mean
// flow, the stroke volume over the period (Ohm's law for the mean of an RLC compartment).
TEST(MechCirculation, CirculationSettingsSetTheVenousResistance) {
  const auto dir = beatfield::test::temp_dir("mech-circ");
  for (const double r : {0.26, 0.03}) { // mmHg s/mL: Regazzoni et al.'s, and a tenth of it
    const auto out = dir / ("r" + std::to_string(r));
    ASSERT_EQ(run("mech circulation --quiet --set circulation.sys_ven_resistance_mmHg_s_per_mL=" +
                      std::to_string(r) + " --set circulation.sys_ven_initial_mmHg=" +
                      (r > 0.1 ? "23" : "4") + " --out " + out.string(),
                  dir / "log.txt"),
              0)
        << beatfield::test::read_text(dir / "log.txt");
    const auto m = json_of(out / "metrics.json");
    ASSERT_TRUE(m["converged"].get<bool>());
    const auto t = csv_column(out / "circulation.csv", "t_ms"),
               ven = csv_column(out / "circulation.csv", "p_sysven_mmhg"),
               ra = csv_column(out / "circulation.csv", "p_ra_mmhg");
    // The last beat: 850 samples at 1 ms.
    ASSERT_GE(t.size(), 850u);
    double drop = 0;
    for (size_t k = t.size() - 850; k < t.size(); ++k) drop += ven[k] - ra[k];
    drop /= 850;
    EXPECT_NEAR(t.back() - t[t.size() - 850], 849, 1e-9);
    const double flow_mL_per_s =
        (m["lv_edv_ml"].get<double>() - m["lv_esv_ml"].get<double>()) / 0.85;
    // 1%: the beat is periodic to 1e-3 and the mean is a rectangle rule over 1 ms samples (the
    // two agree to 1e-4 here).
    EXPECT_NEAR(drop, r * flow_mL_per_s, 0.01 * r * flow_mL_per_s) << r;
  }
}

TEST(Cli, PaceWithStrongTroponinCouplingWritesTheCoupledTwitch) {
  const auto dir = beatfield::test::temp_dir("cli");
  const auto out = dir / "pace";
  ASSERT_EQ(run("ep pace --quiet --model ord-endo --cl 1000 --max-beats 3 --integrator rush-larsen "
                "--dt 0.02 --tension land2017 --strong-coupling --out " +
                    out.string(),
                dir / "log.txt"),
            0)
      << beatfield::test::read_text(dir / "log.txt");
  const auto m = json_of(out / "metrics.json");
  // Land's troponin (Ca50 0.805 uM, Hill 2) binds less calcium than ORd's buffer (K_d 0.5 uM)
  // over the transient: a higher free calcium peak; the action potential barely changes.
  EXPECT_GT(m["strong_peak_cai_mM"].get<double>(), 1.1 * m["peak_cai_mM"].get<double>());
  EXPECT_NEAR(m["strong_apd90_ms"].get<double>(), m["apd90_ms"].get<double>(),
              0.1 * m["apd90_ms"].get<double>());
  EXPECT_GT(m["peak_tension_kPa"].get<double>(), 1.0);
  const auto states = json_of(out / "states.json");
  EXPECT_EQ(states["troponin_coupling"], "strong");
  std::ifstream csv(out / "twitch.csv");
  std::string header, line, last;
  std::getline(csv, header);
  EXPECT_EQ(header, "t_ms,cai_mM,tension_kPa");
  int rows = 0;
  while (std::getline(csv, line)) last = line, ++rows;
  EXPECT_EQ(rows, 50000); // one beat of 0.02 ms steps
}

// The shipped coarse dynamic study from the inflation through the first 26 ms (the sinus node
// fires at 0 ms): the heart solid and circulation, the moving conductor (carried layer, kept
// factorization) and the outputs, end to end from the command line; an ECG and BSPM frame every
// 4 ms (none at the last step, 26 ms, off that grid). Then a restart from the checkpoint at 26 ms
// to 34 ms, whose ECG goes on on the same grid (28 and 32 ms) after the first run's frames, with
// the torso's frames on a second thread (the default) and in turn. A regression of the pipeline,
// not of a whole beat (that takes half an hour here).
TEST(Cli, DynamicBeatOnTheCoarseModelMovesTheConductorEveryFrame) {
  const auto dir = beatfield::test::temp_dir("cli");
  const auto out = dir / "dynamic";
  const std::string cache = BEATFIELD_TEST_CACHE;
  // The shipped study with `settings` into `folder`; its log beside the folders.
  auto coarse_beat = [&](const std::string& settings, const std::filesystem::path& folder,
                         const std::filesystem::path& log) {
    return run("beat --quiet --study " + std::string(BEATFIELD_SOURCE_DIR) +
                   "/docs/studies/dynamic-coarse.toml --set model.cache_dir=" + cache +
                   " --set ep.cache_dir=" + cache + " " + settings + " --out " + folder.string(),
               log);
  };
  ASSERT_EQ(coarse_beat("--set beat.duration_ms=26", out, dir / "log.txt"), 0)
      << beatfield::test::read_text(dir / "log.txt");
  const auto m = json_of(out / "metrics.json");
  EXPECT_EQ(m["step_cuts"].get<int>(), 0);
  EXPECT_EQ(m["coupling_steps"].get<int>(), 13);
  // The unloaded reference: the diastatic pressures inflate it back to the imaged ventricles. A
  // mean nodal error under 0.1 mm over about 10^4 mm^2 of endocardium is under 1 mL (< 1%); the
  // soft passive law takes more than 5% of volume to 7.3 mmHg (14% from the imaged heart).
  EXPECT_EQ(m["unloading_converged"].get<double>(), 1.0);
  for (const std::string v : {"lv", "rv"}) {
    const double imaged = m[v + "_imaged_volume_ml"].get<double>();
    EXPECT_NEAR(m[v + "_diastatic_volume_ml"].get<double>(), imaged, 0.01 * imaged) << v;
    EXPECT_LT(m[v + "_reference_volume_ml"].get<double>(), 0.95 * imaged) << v;
  }
  // The smallest det F is the run's, at one of its steps, so never above the last step's.
  EXPECT_GT(m["min_det_F"].get<double>(), 0.0);
  EXPECT_LE(m["min_det_F"].get<double>(), m["final_min_det_F"].get<double>());
  EXPECT_GE(m["min_det_F_ms"].get<double>(), 0.0);
  EXPECT_LE(m["min_det_F_ms"].get<double>(), 26.0);
  EXPECT_GE(m["layer_kept_frames"].get<int>(), 1);
  EXPECT_GT(m["forward_solve_iterations_mean"].get<double>(), 1.0); // kept factors were used
  for (const char* f : {"heart.xdmf", "vm_frames.xdmf", "circulation.csv", "ecg.png"})
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  const beatfield::io::XdmfReader bspm(out / "bspm.xdmf");
  ASSERT_EQ(bspm.frames(), 7); // 0, 4, ... 24 ms
  EXPECT_NEAR(bspm.times().back(), 24.0, 1e-9);
  const auto ecg = beatfield::ecg::read_ecg_csv(out / "leads.csv");
  ASSERT_EQ(ecg.num_samples(), 7);
  EXPECT_EQ(ecg.t0_ms, 0.0);
  // The P wave from the sinus node in the superior right atrium: its vector points down and to
  // the left (normal P axis 0-75 deg), so I and II rise positive and aVR negative as the atria
  // activate, II the largest.
  const int I = ecg.lead_index("I"), II = ecg.lead_index("II"), aVR = ecg.lead_index("aVR");
  for (int k = 1; k < ecg.num_samples(); ++k) {
    EXPECT_GT(ecg.mV(k, II), ecg.mV(k - 1, II)) << k;
    EXPECT_GT(ecg.mV(k, I), 0) << k;
    EXPECT_LT(ecg.mV(k, aVR), 0) << k;
  }
  EXPECT_GT(ecg.mV(6, II), 0.1);
  EXPECT_GT(ecg.mV(6, II), ecg.mV(6, I));

  // Into its own folder the restart would truncate the frames it continues: refused before the
  // folder is touched.
  const std::string restart = "--set beat.restart_from=" + (out / "checkpoint.h5").string();
  EXPECT_NE(coarse_beat(restart + " --set beat.duration_ms=34", out, dir / "log_in_place.txt"), 0);
  EXPECT_NE(beatfield::test::read_text(dir / "log_in_place.txt").find("another folder"),
            std::string::npos);
  EXPECT_EQ(json_of(out / "manifest.json")["status"], "completed");

  const auto again = dir / "restarted";
  ASSERT_EQ(coarse_beat(restart + " --set beat.duration_ms=34", again, dir / "log_restart.txt"), 0)
      << beatfield::test::read_text(dir / "log_restart.txt");
  // The restarted run's series and ECG cover the whole beat: the first run's frames before 26 ms
  // copied (the BSPM and leads through 24 ms, the same values), its own from there on.
  const beatfield::io::XdmfReader bspm_again(again / "bspm.xdmf");
  ASSERT_EQ(bspm_again.frames(), 9);
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(bspm_again.times()[k], 4.0 * k, 1e-9) << k;
  EXPECT_EQ((bspm_again.field(6, "phi_mV") - bspm.field(6, "phi_mV")).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(beatfield::io::XdmfReader(again / "vm_frames.xdmf").frames(), 9);
  const auto ecg_again = beatfield::ecg::read_ecg_csv(again / "leads.csv");
  ASSERT_EQ(ecg_again.num_samples(), 9);
  EXPECT_EQ(ecg_again.t0_ms, 0.0);
  EXPECT_NEAR(1000.0 / ecg_again.fs_hz, 4.0, 1e-9);
  for (int k = 0; k < 7; ++k)
    for (int l = 0; l < 12; ++l) EXPECT_NEAR(ecg_again.mV(k, l), ecg.mV(k, l), 1e-6) << k << l;
  // The P wave still rising in II from where the first run left it.
  EXPECT_GT(ecg_again.mV(7, II), ecg.mV(6, II));
  EXPECT_GT(ecg_again.mV(8, II), ecg_again.mV(7, II));
  const beatfield::io::XdmfReader heart(out / "heart.xdmf"), heart_again(again / "heart.xdmf");
  ASSERT_GT(heart_again.frames(), heart.frames());
  EXPECT_NEAR(heart_again.times().back(), 34.0, 1e-9);
  for (int k = 0; k + 1 < heart.frames(); ++k) {
    EXPECT_EQ(heart_again.times()[k], heart.times()[k]) << k;
    EXPECT_EQ((heart_again.geometry(k) - heart.geometry(k)).cwiseAbs().maxCoeff(), 0.0) << k;
  }
  EXPECT_NEAR(heart_again.times()[heart.frames() - 1], 26.0, 1e-9); // its own first frame

  // The torso's frames on the beat's own thread, one after the other, to the first frame (28
  // ms): the same body-surface potentials to round-off (nothing of the torso feeds back into the
  // beat; the two only share the cores, and BLAS threads split the factorizations differently).
  const auto in_turn = dir / "in_turn";
  ASSERT_EQ(coarse_beat(restart + " --set beat.duration_ms=28 --set beat.overlap_torso=false",
                        in_turn, dir / "log_in_turn.txt"),
            0)
      << beatfield::test::read_text(dir / "log_in_turn.txt");
  const beatfield::io::XdmfReader bspm_in_turn(in_turn / "bspm.xdmf");
  ASSERT_EQ(bspm_in_turn.frames(), 8);
  const Eigen::MatrixXd phi = bspm_again.field(7, "phi_mV");
  EXPECT_LE((bspm_in_turn.field(7, "phi_mV") - phi).cwiseAbs().maxCoeff(),
            1e-9 * phi.cwiseAbs().maxCoeff());

  // The inflation's cache holds no circulation: stiffer arteries start from the same inflated
  // heart (the cache taken, the same LV volume) and from their own 0D start, a higher systemic
  // resistance holding the aorta higher (the cached 0D state carried over gave the same start).
  const auto resistive = dir / "resistive";
  ASSERT_EQ(coarse_beat("--no-torso --set beat.duration_ms=2 "
                        "--set circulation.sys_ar_resistance_mmHg_s_per_mL=1.5",
                        resistive, dir / "log_resistive.txt"),
            0)
      << beatfield::test::read_text(dir / "log_resistive.txt");
  EXPECT_EQ(json_of(resistive / "metrics.json")["reload_from_cache"].get<double>(), 1.0);
  EXPECT_EQ(csv_column(resistive / "circulation.csv", "v_lv_ml").at(0),
            csv_column(out / "circulation.csv", "v_lv_ml").at(0));
  EXPECT_GT(csv_column(resistive / "circulation.csv", "p_aorta_mmhg").at(0),
            csv_column(out / "circulation.csv", "p_aorta_mmhg").at(0) + 5);
}
