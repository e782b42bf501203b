// glassfuse: one executable, one subcommand per job. Exit codes: 0 ok, 1 failure, 2 usage.
#include <exception>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "usage_check.hpp"
#include "version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"glassfuse: ToF + sonar glass detection for small drones"};
  app.require_subcommand(1);
  app.set_version_flag("--version", glassfuse::cli::version_text());
  glassfuse::cli::add_simulate_command(app);
  glassfuse::cli::add_process_command(app);
  glassfuse::cli::add_calibrate_command(app);
  glassfuse::cli::add_eval_command(app);
  glassfuse::cli::add_node_command(app);
  glassfuse::cli::add_replay_command(app);
  glassfuse::cli::add_echo_command(app);
  glassfuse::cli::add_record_command(app);
  glassfuse::cli::add_param_command(app);
  glassfuse::cli::add_foxglove_command(app);
  glassfuse::cli::add_import_command(app);
  glassfuse::cli::add_export_command(app);
  glassfuse::cli::add_map_command(app);
  glassfuse::cli::add_mapper_command(app);
  glassfuse::cli::add_shm_clean_command(app);
  glassfuse::cli::add_security_command(app);
  glassfuse::cli::add_demo_command(app);
  glassfuse::cli::add_info_command(app);
  if (const std::string error = glassfuse::cli::usage_error(app, argc, argv); !error.empty()) {
    std::cerr << error << "\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();  // a command that ran and failed; it printed why
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const std::exception& e) {
    // Values quoted from files are cut to 200 characters where quoted (io/echoed.hpp); this is the
    // net under any message that still grew: a terminal never gets megabytes.
    std::string what = e.what();
    if (what.size() > 4000) what = what.substr(0, 4000) + "... (" + std::to_string(what.size()) + " bytes)";
    std::cerr << "glassfuse: " << what << "\n";
    return 1;
  }
  return 0;
}
