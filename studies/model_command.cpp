#include "core/error.hpp"
#include "core/mesh_measures.hpp"
#include "core/run_folder.hpp"
#include "data/model_labels.hpp"
#include "studies/command_options.hpp"
#include "studies/commands.hpp"
#include "studies/model_cache.hpp"
#include "studies/model_preview.hpp"

#include <chrono>
#include <cstdio>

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
    metrics[std::string(name) + "_nodes"] = mesh->num_points();
    metrics[std::string(name) + "_tets"] = mesh->num_cells();
    metrics[std::string(name) + "_min_dihedral_deg"] = q.min_dihedral_deg;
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
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    {
      RunFolder::Stage stage(run, "write");
      data::write_model(m, run.path());
      write_model_preview(run.file("preview.png"), m);
    }
    run.set_metric("build_seconds", seconds);
    run.set_info("model_hash", m.hash);
    report_model(m, run, o.quiet);
    if (!o.quiet)
      std::printf("built %s in %.1f s -> %s (conductor.vtu, ep.vtu, mechanics.vtu, "
                  "electrodes.csv, model.json, preview.png)\n",
                  m.name.c_str(), seconds, run.path().string().c_str());
    run.finish("completed");
  });
}

} // namespace beatfield
