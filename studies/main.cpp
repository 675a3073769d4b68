// beatfield: ECG forward modelling with a deforming heart in a torso. One program, subcommands.
#include "beatfield_version.hpp"
#include "core/error.hpp"
#include "studies/command_options.hpp"
#include "studies/commands.hpp"

#include <iostream>

int main(int argc, char** argv) {
  beatfield::set_command_line(argc, argv);
  CLI::App app{"beatfield: ECG forward modelling with a deforming heart in a torso"};
  app.set_version_flag("--version",
                       std::string(beatfield::kVersion) + "+" + beatfield::kGitDescribe);
  app.require_subcommand(1);
  beatfield::register_beat_command(app);
  beatfield::register_mesh_command(app);
  beatfield::register_model_command(app);
  beatfield::register_config_command(app);
  beatfield::register_ep_command(app);
  beatfield::register_forward_command(app);
  beatfield::register_mech_command(app);
  beatfield::register_study_command(app);
  beatfield::register_validate_command(app);
  beatfield::register_bench_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const beatfield::Error& e) {
    std::cerr << "beatfield: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "beatfield: internal error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
