#pragma once
// Subcommands of the vantage executable. Each add*Command() registers one CLI11 subcommand and
// returns the function that runs it after parsing. Run functions throw vantage::Error subclasses
// on failure (main() maps them to exit codes) and return 0 on success, or another code for an
// outcome that is not an error but should be visible to scripts.

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace vantage::cli {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command addConfigCommand(CLI::App& app);    // config_command.cc
Command addScenesCommand(CLI::App& app);    // scenes_command.cc
Command addRenderCommand(CLI::App& app);    // render_command.cc
Command addHullCommand(CLI::App& app);      // hull_command.cc
Command addBenchCommand(CLI::App& app);     // bench_command.cc
Command addSimulateCommand(CLI::App& app);  // simulate_command.cc
Command addCompareCommand(CLI::App& app);   // compare_command.cc
Command addExportCommand(CLI::App& app);    // export_command.cc
Command addPlanCommand(CLI::App& app);      // plan_command.cc
Command addIntegrateCommand(CLI::App& app); // integrate_command.cc
Command addNextCommand(CLI::App& app);      // next_command.cc
Command addSessionCommand(CLI::App& app);   // session_command.cc
Command addReportCommand(CLI::App& app);    // report_command.cc

}  // namespace vantage::cli
