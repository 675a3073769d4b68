#pragma once
#include <CLI/CLI.hpp>

namespace beatfield {

// Each registers one subcommand (and its own subcommands) on the beatfield program.
void register_beat_command(CLI::App& app);
void register_mesh_command(CLI::App& app);
void register_model_command(CLI::App& app);
void register_config_command(CLI::App& app);
void register_bench_command(CLI::App& app);
void register_ep_command(CLI::App& app);
void register_forward_command(CLI::App& app);
void register_validate_command(CLI::App& app); // also `beatfield ecg`
void register_mech_command(CLI::App& app);
void register_study_command(CLI::App& app); // study static-vs-dynamic

} // namespace beatfield
