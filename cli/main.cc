// vantage: the command-line frontend. The only code that talks to the operator.
//
// Exit codes: 0 ok; 2 usage or configuration error; 3 input error (a file missing, unreadable or
// malformed); 4 planning failure; 70 internal error (a bug: any other exception).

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
constexpr int kExitInternal = 70;  // EX_SOFTWARE

// A message as the terminal should show it: control characters (but tab) and bytes that are not
// valid UTF-8 written as \xNN, so that a message echoing a file's bytes cannot garble the screen.
std::string printable(const std::string& s) {
  std::string out;
  const auto* b = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  auto hex = [&](unsigned char c) {
    static const char* digits = "0123456789abcdef";
    out += "\\x";
    out += digits[c >> 4];
    out += digits[c & 15];
  };
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = b[i];
    if (c < 0x80) {
      if ((c < 0x20 && c != '\t' && c != '\n') || c == 0x7f)
        hex(c);
      else
        out += static_cast<char>(c);
      ++i;
      continue;
    }
    // A UTF-8 sequence: its length from the lead byte, then continuation bytes 10xxxxxx (overlong
    // forms and surrogates refused as the standard says).
    const std::size_t len = c >= 0xc2 && c <= 0xdf ? 2 : c >= 0xe0 && c <= 0xef ? 3 : c >= 0xf0 && c <= 0xf4 ? 4 : 0;
    bool ok = len != 0 && i + len <= n;
    for (std::size_t k = 1; ok && k < len; ++k) ok = (b[i + k] & 0xc0) == 0x80;
    if (ok && len == 3) ok = !(c == 0xe0 && b[i + 1] < 0xa0) && !(c == 0xed && b[i + 1] >= 0xa0);
    if (ok && len == 4) ok = !(c == 0xf0 && b[i + 1] < 0x90) && !(c == 0xf4 && b[i + 1] >= 0x90);
    if (!ok) {
      hex(c);
      ++i;
      continue;
    }
    out.append(s, i, len);
    i += len;
  }
  return out;
}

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
      "Exit codes: 0 ok, 2 usage or configuration error, 3 input error, 4 planning failure,\n"
      "70 internal error (please report it).\n"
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
  add(cli::addReportCommand(app));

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
    std::cerr << "vantage: error: " << printable(e.what()) << "\n";
    return kExitUsage;
  } catch (const InputError& e) {
    std::cerr << "vantage: error: " << printable(e.what()) << "\n";
    return kExitInput;
  } catch (const PlanningError& e) {
    std::cerr << "vantage: error: " << printable(e.what()) << "\n";
    return kExitPlanning;
  } catch (const Error& e) {
    std::cerr << "vantage: error: " << printable(e.what()) << "\n";
    return kExitInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "vantage: error: out of memory\n";
    return kExitPlanning;
  } catch (const std::exception& e) {
    std::cerr << "vantage: internal error: " << printable(e.what()) << " (please report it)\n";
    return kExitInternal;
  } catch (...) {
    std::cerr << "vantage: internal error: an unknown exception (please report it)\n";
    return kExitInternal;
  }
}
