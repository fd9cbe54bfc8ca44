// vantage: the command-line frontend. The only code that talks to the operator.
//
// Exit codes: 0 ok; 2 usage or configuration error; 3 input error (a file missing, unreadable or
// malformed); 4 planning failure.

#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "core/error.h"

namespace {

constexpr int kExitUsage = 2;
constexpr int kExitInput = 3;
constexpr int kExitPlanning = 4;

}  // namespace

int main(int argc, char** argv) {
  using namespace vantage;
  CLI::App app{
      "Vantage: next-best-view exploration planner for drones.\n"
      "Plans where the camera should go next to reconstruct a structure in 3D (Palazzolo &\n"
      "Stachniss 2018), simulates whole explorations on scene meshes, and exports waypoint\n"
      "missions for QGroundControl, Mission Planner/ArduPilot, Litchi and DJI.",
      "vantage"};
  app.set_version_flag("--version", std::string("vantage ") + VANTAGE_VERSION);
  app.require_subcommand(1, 1);
  app.footer(
      "Exit codes: 0 ok, 2 usage or configuration error, 3 input error, 4 planning failure.\n"
      "Run 'vantage COMMAND --help' for the options of one command.");

  std::vector<cli::Command> commands;
  auto add = [&](cli::Command c) {
    if (c.app) commands.push_back(std::move(c));
  };
  add(cli::addSimulateCommand(app));
  add(cli::addCompareCommand(app));
  add(cli::addHullCommand(app));
  add(cli::addRenderCommand(app));
  add(cli::addExportCommand(app));
  add(cli::addConfigCommand(app));
  add(cli::addScenesCommand(app));
  add(cli::addBenchCommand(app));
  add(cli::addPlanCommand(app));
  add(cli::addIntegrateCommand(app));
  add(cli::addNextCommand(app));
  add(cli::addSessionCommand(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);  // 0
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints CLI11's message
    return kExitUsage;
  }

  try {
    for (const auto& c : commands)
      if (c.app->parsed()) return c.run();
    return kExitUsage;
  } catch (const ConfigError& e) {
    std::cerr << "vantage: error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const InputError& e) {
    std::cerr << "vantage: error: " << e.what() << "\n";
    return kExitInput;
  } catch (const PlanningError& e) {
    std::cerr << "vantage: error: " << e.what() << "\n";
    return kExitPlanning;
  } catch (const Error& e) {
    std::cerr << "vantage: error: " << e.what() << "\n";
    return kExitInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "vantage: error: out of memory\n";
    return kExitPlanning;
  }
}
