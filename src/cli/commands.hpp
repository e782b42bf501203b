#pragma once
// Each `glassfuse` subcommand registers itself on the app and runs when selected.
#include <CLI/CLI.hpp>

namespace glassfuse::cli {

void add_demo_command(CLI::App& app);
void add_simulate_command(CLI::App& app);
void add_process_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_node_command(CLI::App& app);
void add_replay_command(CLI::App& app);
void add_echo_command(CLI::App& app);
void add_record_command(CLI::App& app);
void add_param_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);
void add_import_command(CLI::App& app);
void add_export_command(CLI::App& app);
void add_map_command(CLI::App& app);
void add_mapper_command(CLI::App& app);
void add_shm_clean_command(CLI::App& app);
void add_security_command(CLI::App& app);
void add_info_command(CLI::App& app);
void add_foxglove_command(CLI::App& app);

// --overwrite for commands that write a folder (io::prepare_output_dir says what it may empty).
inline void add_overwrite_flag(CLI::App& command, bool& overwrite) {
  command.add_flag("--overwrite", overwrite,
                   "Empty an existing output folder first, removing only what glassfuse wrote there (its .glassfuse-manifest); "
                   "refused if it holds anything else");
}

}  // namespace glassfuse::cli
