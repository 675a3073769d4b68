#include "core/error.hpp"
#include "core/io/mesh_files.hpp"
#include "core/mesh_measures.hpp"
#include "core/run_folder.hpp"
#include "data/imported_heart.hpp"
#include "data/model_labels.hpp"
#include "studies/command_options.hpp"
#include "studies/commands.hpp"
#include "studies/model_cache.hpp"
#include "studies/model_preview.hpp"

#include <chrono>
#include <cstdio>
#include <map>
#include <sstream>

namespace beatfield {
namespace {

// Sizes, volumes, quality and cavity volumes of a model: printed and stored as metrics.
void report_model(const data::HeartModel& m, RunFolder& run, bool quiet) {
  nlohmann::json metrics;
  auto say = [quiet](const char* fmt, auto... args) {
    if (!quiet) std::printf(fmt, args...);
  };
  const std::pair<const char*, const TetMesh*> meshes[] = {
      {"conductor", &m.conductor}, {"ep", &m.ep}, {"mech", &m.mechanics}};
  double min_dihedral = 180;
  size_t inverted = 0;
  for (const auto& [name, mesh] : meshes) {
    const MeshQuality q = mesh_quality(*mesh);
    say("%-9s P%d: %8d nodes %9d tets, min dihedral %.2f deg, %zu inverted\n", name, mesh->order(),
        mesh->num_points(), mesh->num_cells(), q.min_dihedral_deg, q.inverted_cells.size());
    // Where the cells under the quality bar are (docs/model.md, "Known limits").
    std::map<int, int> slivers_per_label;
    for (int c : q.slivers) ++slivers_per_label[mesh->labels[c]];
    if (!q.slivers.empty()) {
      say("          %zu cells under %g deg:", q.slivers.size(), kQualityBarDeg);
      for (const auto& [label, count] : slivers_per_label)
        say(" %s %d", data::label_name(label).c_str(), count);
      say("\n");
    }
    metrics[std::string(name) + "_nodes"] = mesh->num_points();
    metrics[std::string(name) + "_tets"] = mesh->num_cells();
    metrics[std::string(name) + "_min_dihedral_deg"] = q.min_dihedral_deg;
    metrics[std::string(name) + "_cells_under_5_deg"] = q.slivers.size();
    min_dihedral = std::min(min_dihedral, q.min_dihedral_deg);
    inverted += q.inverted_cells.size();
  }
  metrics["min_dihedral_deg"] = min_dihedral;
  metrics["inverted_cells"] = inverted;
  say("volumes per region (conductor):\n");
  for (const auto& [label, v] : volume_per_label(m.conductor)) {
    say("  %-20s %10.1f mL\n", data::label_name(label).c_str(), v * 1e-3);
    metrics[data::label_name(label) + "_ml"] = v * 1e-3;
  }
  say("cavities (mechanics mesh, openings closed by lids):\n");
  for (const auto& c : m.cavities) {
    const double v = c.volume_mm3(m.mechanics.points) * 1e-3;
    say("  %s %7.1f mL, %zu openings\n", c.name.c_str(), v, c.lid_rims.size());
    metrics[c.name + "_cavity_ml"] = v;
    metrics[c.name + "_openings"] = c.lid_rims.size();
  }
  for (const auto& [name, nodes] : m.node_sets) metrics["node_set_" + name] = nodes.size();
  run.set_metrics(metrics);
  run.set_info("meshes", {{"conductor", {m.conductor.num_points(), m.conductor.num_cells()}},
                          {"ep", {m.ep.num_points(), m.ep.num_cells()}},
                          {"mechanics", {m.mechanics.num_points(), m.mechanics.num_cells()}}});
}

// Writes a built or imported model into the run folder and reports it.
void finish_model(const data::HeartModel& m, RunFolder& run, double seconds, bool quiet) {
  {
    RunFolder::Stage stage(run, "write");
    data::write_model(m, run.path());
    write_model_preview(run.file("preview.png"), m);
  }
  run.set_metric("build_seconds", seconds);
  run.set_info("model_hash", m.hash);
  report_model(m, run, quiet);
  if (!quiet)
    std::printf("built %s in %.1f s -> %s (conductor.vtu, ep.vtu, mechanics.vtu, "
                "electrodes.csv, model.json, preview.png)\n",
                m.name.c_str(), seconds, run.path().string().c_str());
  run.finish("completed");
}

// "name=FILE,name=FILE" -> map.
std::map<std::string, std::filesystem::path> named_files(const std::string& list) {
  std::map<std::string, std::filesystem::path> out;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
      throw Error("--surfaces: expected LABEL_NAME=FILE, got '" + item + "'");
    out[item.substr(0, eq)] = item.substr(eq + 1);
  }
  return out;
}

} // namespace

void register_model_command(CLI::App& app) {
  CLI::App* model = app.add_subcommand("model", "build or import a heart-in-torso model");
  model->require_subcommand(1);

  auto opts = std::make_shared<CommandOptions>();
  auto preset = std::make_shared<std::string>();
  CLI::App* build = model->add_subcommand(
      "build", "build the built-in four-chamber heart in a torso (meshes, fibres, electrodes)");
  build->add_option("--preset", *preset, "coarse, default or fine (sets model.preset)")
      ->check(CLI::IsMember({"coarse", "default", "fine"}));
  opts->add_to(*build);
  build->callback([=] {
    CommandOptions o = *opts;
    if (!preset->empty()) o.sets.push_back("model.preset=" + *preset);
    const Config config = o.resolve();
    RunFolder run("model-build", o.out, command_line());
    run.set_config(config);
    const auto start = std::chrono::steady_clock::now();
    data::HeartModel m;
    {
      RunFolder::Stage stage(run, "build");
      m = data::build_model(model_settings(config), [&](const std::string& line) {
        if (!o.quiet) std::printf("%s\n", line.c_str());
      });
    }
    finish_model(m, run,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                 o.quiet);
  });

  struct Import {
    CommandOptions opts;
    std::string preset, surfaces;
    std::filesystem::path mesh;
    double annulus_mm = 0;
    bool close_holes = false;
  };
  auto im = std::make_shared<Import>();
  CLI::App* import = model->add_subcommand(
      "import", "build the model structure around your own heart: closed chamber surfaces or a "
                "labelled volume mesh, placed in the parametric torso");
  import->add_option("--surfaces", im->surfaces,
                     "closed surfaces (STL/PLY/VTK/VTP) as LABEL=FILE,...: lv_myocardium, "
                     "rv_myocardium, la_myocardium, ra_myocardium (walls), lv_blood ... ra_blood");
  import
      ->add_option("--mesh", im->mesh,
                   "labelled volume mesh (.vtu .msh) in model labels: 1-4 LV RV LA RA "
                   "myocardium, 11-14 their blood pools")
      ->check(CLI::ExistingFile);
  import->add_option("--preset", im->preset, "mesh sizes: coarse, default or fine")
      ->check(CLI::IsMember({"coarse", "default", "fine"}));
  import->add_option("--annulus-mm", im->annulus_mm,
                     "atrial tissue this close to a ventricle becomes passive annulus (default "
                     "1.6 element sizes)");
  import->add_flag("--close-holes", im->close_holes,
                   "fill the holes of open surfaces and drop stray fragments (walls given as "
                   "epicardium + endocardium; their inner part becomes the blood pool)");
  im->opts.add_to(*import);
  import->callback([im] {
    if (im->surfaces.empty() == im->mesh.empty())
      throw Error("model import: give either --surfaces or --mesh");
  CommandOptions o = im->opts;
  if (!im->preset.empty()) o.sets.push_back("model.preset=" + im->preset);
  const Config config = o.resolve();
  RunFolder run("model-import", o.out, command_line());
  run.set_config(config);
  const auto start = std::chrono::steady_clock::now();
  data::HeartSurfaces heart =
      im->mesh.empty()
          ? data::read_heart_surfaces(named_files(im->surfaces))
          : data::heart_surfaces_from_mesh(io::read_tet_mesh(im->mesh), im->mesh.string());
  heart.close_holes = im->close_holes;
  const data::ModelSettings s = model_settings(config);
  const data::ImportedGeometry g(heart, s.geometry.torso, s.placement, s.geometry.layer_mm,
                                 s.geometry.shell_mm,
                                 im->annulus_mm > 0 ? im->annulus_mm : 1.6 * s.heart_mm);
  data::HeartModel m;
  {
    RunFolder::Stage stage(run, "build");
    m = data::build_model(g, s, "imported", "imported-" + data::model_hash(s),
                          [&](const std::string& line) {
                            if (!o.quiet) std::printf("%s\n", line.c_str());
                          });
  }
  finish_model(m, run,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
               o.quiet);
});
} // namespace beatfield

} // namespace beatfield
