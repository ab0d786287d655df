// groundstar: plan, simulate and benchmark ground-vehicle missions.

#include <spdlog/spdlog.h>

#include <iostream>

#include "commands.hpp"
#include "groundstar/common/error.hpp"
#include "groundstar/common/files.hpp"
#include "groundstar/common/temp_files.hpp"

int main(int argc, char** argv) {
  using namespace groundstar::cli;
  groundstar::install_temp_file_cleanup();
  // Errors are one line whatever a library put in them.
  const auto line = [](const char* what) { return groundstar::files::echo(what, 4000); };
  CLI::App app{"groundstar: 3D path planning for ground vehicles, checked by physics"};
  app.require_subcommand(1);
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "Log details to stderr");
  const Runner plan = add_plan_command(app);
  const Runner bench = add_bench_command(app);
  const Runner sim = add_sim_command(app);
  const Runner calibrate = add_calibrate_command(app);
  const Runner validate = add_validate_command(app);
  const Runner render = add_render_command(app);
  const Runner sweep = add_sweep_command(app);
  const Runner exporter = add_export_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::cerr << "error: " << e.what() << " (see groundstar --help)\n";
    return kExitBadInput;
  }
  spdlog::set_level(verbose ? spdlog::level::debug : spdlog::level::warn);
  spdlog::set_pattern("%^%l%$: %v");
  try {
    if (app.got_subcommand("plan")) return plan();
    if (app.got_subcommand("bench")) return bench();
    if (app.got_subcommand("sim")) return sim();
    if (app.got_subcommand("calibrate")) return calibrate();
    if (app.got_subcommand("validate")) return validate();
    if (app.got_subcommand("render")) return render();
    if (app.got_subcommand("sweep")) return sweep();
    if (app.got_subcommand("export")) return exporter();
  } catch (const groundstar::InputError& e) {
    std::cerr << "error: " << line(e.what()) << "\n";
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory (the map, the search or the sweep is too large for this "
                 "machine; a coarser map resolution shrinks the first two)\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    // Backstop: a library error we did not turn into an InputError is still one clear line.
    std::cerr << "error: " << line(e.what()) << "\n";
    return kExitBadInput;
  }
  return kExitBadInput;
}
