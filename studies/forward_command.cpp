#include "core/error.hpp"
#include "core/io/mesh_files.hpp"
#include "core/io/opencarp.hpp"
#include "core/io/vtk_xml.hpp"
#include "core/io/xdmf.hpp"
#include "core/run_folder.hpp"
#include "data/heart_model.hpp"
#include "ecg/ecg_csv.hpp"
#include "ecg/ecg_plot.hpp"
#include "ecg/forward_solver.hpp"
#include "ecg/leads.hpp"
#include "ecg/wfdb.hpp"
#include "studies/command_options.hpp"
#include "studies/commands.hpp"
#include "studies/torso_forward.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace beatfield {
namespace {

std::vector<double> numbers(const std::string& text, const std::string& what) {
  std::vector<double> v;
  std::istringstream in(text);
  for (std::string cell; std::getline(in, cell, ',');) {
    char* end;
    const double x = std::strtod(cell.c_str(), &end);
    if (cell.empty() || *end != '\0')
      throw Error(what + ": '" + cell + "' is not a number (in '" + text + "')");
    v.push_back(x);
  }
  return v;
}

std::map<int, double> parse_conductivities(const std::string& text) {
  std::map<int, double> m;
  std::istringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos)
      throw Error("--conductivity: expected LABEL=S_PER_M, got '" + item + "'");
    const auto label = numbers(item.substr(0, eq), "--conductivity label"),
               value = numbers(item.substr(eq + 1), "--conductivity value");
    if (!(value[0] > 0))
      throw Error("--conductivity: label " + item.substr(0, eq) + " needs a positive value");
    m[static_cast<int>(label[0])] = value[0];
  }
  return m;
}

// A Vm series on the model's EP mesh: XDMF series, a VTU (one frame) or openCARP .igb; the field
// is vm_mV, or the only scalar point field.
struct VmSeries {
  std::vector<double> times_ms;
  Eigen::MatrixXd vm_mV; // EP nodes x frames
};

Eigen::RowVectorXd scalar_field(const FieldMap& fields, const std::filesystem::path& file) {
  if (auto it = fields.find("vm_mV"); it != fields.end()) return it->second.row(0);
  const Eigen::MatrixXd* only = nullptr;
  for (const auto& [name, f] : fields)
    if (f.rows() == 1) {
      if (only) throw FileError(file, "several scalar point fields and none named vm_mV");
      only = &f;
    }
  if (!only) throw FileError(file, "no scalar point field (vm_mV) to read Vm from");
  return only->row(0);
}

VmSeries read_vm(const std::filesystem::path& file, int ep_nodes) {
  VmSeries v;
  const std::string ext = file.extension().string();
  if (ext == ".igb") {
    io::IgbSeries s = io::read_igb(file);
    v.times_ms = s.times_ms, v.vm_mV = std::move(s.values);
  } else if (ext == ".xdmf") {
    const io::XdmfSeries s = io::read_xdmf(file);
    v.times_ms = s.times;
    for (size_t k = 0; k < s.times.size(); ++k) {
      const Eigen::RowVectorXd f = scalar_field(s.point_fields[k], file);
      if (k == 0) v.vm_mV.resize(f.size(), static_cast<Eigen::Index>(s.times.size()));
      if (f.size() != v.vm_mV.rows()) throw FileError(file, "frames differ in size");
      v.vm_mV.col(static_cast<Eigen::Index>(k)) = f.transpose();
    }
  } else if (ext == ".vtu") {
    const TetMesh m = io::read_vtu(file);
    v.times_ms = {0};
    v.vm_mV = scalar_field(m.point_data, file).transpose();
  } else {
    throw FileError(file, "Vm series must be .xdmf, .vtu or .igb");
  }
  if (v.vm_mV.rows() != ep_nodes)
    throw FileError(file, "Vm has " + std::to_string(v.vm_mV.rows()) +
                              " nodes, the model's EP mesh " + std::to_string(ep_nodes));
  if (v.times_ms.empty()) throw FileError(file, "no frames");
  return v;
}

// Mode (a): bring-your-own Vm on a model: 12 leads (CSV, WFDB, PNG) and the BSPM (XDMF).
void forward_on_model(const std::filesystem::path& dir, const std::filesystem::path& vm_file,
                      const CommandOptions& opts) {
  const Config cfg = opts.resolve();
  RunFolder run("forward", opts.out, command_line());
  run.set_config(cfg);
  const data::HeartModel model = data::read_model(dir);
  const VmSeries vm = read_vm(vm_file, model.ep.num_points());
  const double sigma_m[2] = {cfg.get_double("forward.monodomain_along_S_per_m"),
                             cfg.get_double("forward.monodomain_across_S_per_m")};
  const double atrial[2] = {cfg.get_double("forward.atrial_monodomain_along_S_per_m"),
                            cfg.get_double("forward.atrial_monodomain_across_S_per_m")};
  const TorsoForward forward(model, cfg, bidomain_from_monodomain(sigma_m[0], sigma_m[1]),
                             bidomain_from_monodomain(atrial[0] > 0 ? atrial[0] : sigma_m[0],
                                                      atrial[1] > 0 ? atrial[1] : sigma_m[1]));
  io::XdmfWriter bspm(run.file("bspm.xdmf"), forward.body_surface().points,
                      forward.body_surface().triangles, forward.body_surface().labels, false);
  ecg::EcgRecord leads;
  const int frames = static_cast<int>(vm.times_ms.size());
  leads.fs_hz = frames > 1 ? 1000.0 / (vm.times_ms[1] - vm.times_ms[0]) : 1000;
  leads.leads.assign(ecg::kTwelveLeads.begin(), ecg::kTwelveLeads.end());
  leads.mV.resize(frames, 12);
  leads.source = vm_file.string();
  const auto t0 = std::chrono::steady_clock::now();
  Eigen::VectorXd peak_frame;
  double peak_rms = -1, peak_ms = 0;
  for (int k = 0; k < frames; ++k) {
    const TorsoForward::Frame f = forward.solve(vm.vm_mV.col(k));
    leads.mV.row(k) = ecg::twelve_leads(f.electrodes_mV).transpose();
    bspm.write_frame(vm.times_ms[k], {{"phi_mV", f.bspm_mV.transpose()}});
    if (const double rms = f.bspm_mV.norm(); rms > peak_rms)
      peak_rms = rms, peak_frame = f.bspm_mV, peak_ms = vm.times_ms[k];
  }
  // The body-surface potentials of the frame with the largest surface RMS, as CSV.
  std::ofstream csv(run.file("surface_potentials.csv"));
  csv << "node,x,y,z,phi_mV\n";
  csv.precision(10);
  const SurfaceMesh& body = forward.body_surface();
  for (int i = 0; i < body.num_points(); ++i)
    csv << i << ',' << body.points(0, i) << ',' << body.points(1, i) << ',' << body.points(2, i)
        << ',' << peak_frame[i] << '\n';
  run.set_metric("surface_csv_time_ms", peak_ms);
  const double solve_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  leads.t0_ms = vm.times_ms[0];
  ecg::write_ecg_csv(run.file("leads.csv"), leads);
  ecg::write_wfdb(run.file("leads"), leads);
  ecg::plot_twelve_leads(run.file("ecg.png"), {{&leads, vm_file.filename().string()}},
                         "beatfield forward: 12-lead ECG of " + vm_file.filename().string());
  run.add_stage_time("forward_setup", forward.setup_seconds());
  run.add_stage_time("forward_solves", solve_s);
  run.set_metrics({{"frames", frames}, {"forward_ms_per_frame", 1e3 * solve_s / frames}});
  run.finish("completed");
  if (!opts.quiet)
    std::printf("%d frames: leads.csv, leads.hea/.dat, ecg.png, bspm.xdmf in %s\n", frames,
                run.path().string().c_str());
}

} // namespace

void register_forward_command(CLI::App& app) {
  struct Args {
    CommandOptions opts;
    std::filesystem::path mesh, model, vm;
    std::string conductivity;
    std::vector<std::string> dipoles;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd =
      app.add_subcommand("forward", "extracellular forward problem on a labelled conductor mesh");
  cmd->add_option("--model", a->model, "(a) a model folder (beatfield model build/import)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--vm", a->vm, "(a) Vm on the model's EP mesh: .xdmf series, .vtu or .igb")
      ->check(CLI::ExistingFile);
  cmd->add_option("--mesh", a->mesh, "(b) labelled P1 tet mesh (.vtu, .msh, .pts/.elem, .xdmf)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--conductivity", a->conductivity,
                  "(b) LABEL=S_PER_M,... for every label of the mesh");
  cmd->add_option("--dipole", a->dipoles,
                  "(b) X,Y,Z,PX,PY,PZ: position (mm) and moment (A m); repeatable");
  a->opts.add_to(*cmd);
  cmd->callback([a] {
    if (!a->model.empty() || !a->vm.empty()) {
      if (a->model.empty() || a->vm.empty()) throw Error("forward: --model and --vm go together");
      forward_on_model(a->model, a->vm, a->opts);
      return;
    }
    if (a->mesh.empty() || a->conductivity.empty() || a->dipoles.empty())
      throw Error("forward: give --model and --vm, or --mesh, --conductivity and --dipole");
    RunFolder run("forward", a->opts.out, command_line());
    TetMesh mesh = io::read_tet_mesh(a->mesh);
    std::vector<Eigen::Vector3d> x, p;
    for (const auto& d : a->dipoles) {
      const auto v = numbers(d, "--dipole");
      if (v.size() != 6) throw Error("--dipole needs 6 numbers X,Y,Z,PX,PY,PZ, got '" + d + "'");
      x.emplace_back(v[0], v[1], v[2]), p.emplace_back(v[3], v[4], v[5]);
    }
    const std::map<int, double> sigma = parse_conductivities(a->conductivity);
    run.set_info(
        "mesh",
        {{"file", a->mesh.string()}, {"points", mesh.num_points()}, {"cells", mesh.num_cells()}});
    const auto t0 = std::chrono::steady_clock::now();
    const ecg::ForwardSolver solver(mesh, ecg::label_conductivity(mesh, sigma));
    const auto t1 = std::chrono::steady_clock::now();
    const Eigen::VectorXd phi = solver.dipoles_mV(x, p);
    const auto t2 = std::chrono::steady_clock::now();
    std::ofstream csv(run.file("surface_potentials.csv"));
    csv << "node,x,y,z,phi_mV\n";
    csv.precision(10);
    double lo = 1e300, hi = -1e300;
    for (int i : solver.surface_nodes()) {
      csv << i << "," << mesh.points(0, i) << "," << mesh.points(1, i) << "," << mesh.points(2, i)
          << "," << phi(i) << "\n";
      lo = std::min(lo, phi(i)), hi = std::max(hi, phi(i));
    }
    mesh.point_data["phi_mV"] = phi.transpose();
    io::write_vtu(run.file("potentials.vtu"), mesh);
    run.set_metric("surface_nodes", solver.surface_nodes().size());
    run.set_metric("surface_phi_min_mV", lo);
    run.set_metric("surface_phi_max_mV", hi);
    run.add_stage_time("assembly_and_factorisation",
                       std::chrono::duration<double>(t1 - t0).count());
    run.add_stage_time("solve", std::chrono::duration<double>(t2 - t1).count());
    run.finish("completed");
    std::printf("%zu surface nodes: phi in [%.4g, %.4g] mV; run folder %s\n",
                solver.surface_nodes().size(), lo, hi, run.path().string().c_str());
  });
}

} // namespace beatfield
