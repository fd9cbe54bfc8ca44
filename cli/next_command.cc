// `vantage next`: the next viewpoint(s) from a saved map and the vehicle's state, as JSON.

#include <iostream>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/replan_support.h"
#include "core/check.h"
#include "core/error.h"
#include "io/atomic_file.h"
#include "io/map_io.h"
#include "mission/survey.h"

namespace vantage::cli {

Command addNextCommand(CLI::App& app) {
  struct Flags {
    std::string map, state, mission_file, out, report;
    int count = 1;
    int threads = 0;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* sub = app.add_subcommand(
      "next",
      "The next viewpoint(s) on the map from the vehicle's state, printed as JSON: pose\n"
      "(position_m, yaw_deg, pitch_deg), path_m, gain, cost breakdown, utility, return_time_s,\n"
      "and status, reason, t_critical_s, return_path_m, time_cost_active, decision_wall_s.\n"
      "STATE.json:\n"
      "  {\"position_m\": [x, y, z], \"elapsed_s\": t, \"direction_of_motion\": [dx, dy, dz],\n"
      "   \"time_cost_active\": false}\n"
      "(direction_of_motion optional, zero = hovering; time_cost_active optional: pass the last\n"
      "reply's value to keep T(t) latched). status ok, or explored (exit 0): no candidate is\n"
      "worth flying to, fly home. Without a view, exit 4 with the reply and the reason on stderr:\n"
      "no_return (no return home can be planned from the state), inside_structure (the state is\n"
      "in an occupied voxel), outside_area (beyond the planning bounds or the flight area: a\n"
      "wrong state, map or mission), out_of_time (elapsed plus the return home is past the time\n"
      "limit: fly home now), no_view (every candidate lacks a path or a return, or is out of\n"
      "time). With --out, the remaining\n"
      "mission (the chosen views, return, landing) in every waypoint format plus plan.json,\n"
      "replacing the folder's previous set as a whole.\n"
      "The map is read without a lock: MAP.vmap is always one whole checkpoint of the writer\n"
      "(integrate, session). The checkpoint before it is MAP.prev.vmap: --map MAP.prev reads it.");
  sub->add_option("--map", flags->map, "map stem or file (MAP.vmap)")->required();
  sub->add_option("--state", flags->state, "vehicle state JSON file (\"-\" = standard input)")
      ->required();
  sub->add_option(
      "--mission", flags->mission_file,
      "mission file (YAML): start, time limit, costs, flight area (the box is the map's); with "
      "--out it must give home:");
  sub->add_option("--count", flags->count, "number of viewpoints K")->capture_default_str();
  sub->add_option("--out", flags->out,
                  "folder for the updated remaining mission (with report.html)");
  sub->add_option(
      "--report", flags->report,
      "live report folder: report.html shows this decision, its candidates and the remaining "
      "mission on the map, and an open page reloads it (docs/report.md)");
  sub->add_option("--threads", flags->threads, "scoring threads (default: all cores)");
  Command command;
  command.app = sub;
  command.run = [flags]() {
    if (flags->count < 1) failOption("--count", static_cast<double>(flags->count), "must be >= 1");
    // --out writes waypoints in WGS84: then the mission file must give its home point.
    const MissionSetup setup =
        loadMission(flags->mission_file, std::nullopt, flags->out.empty() ? "" : "for next --out");
    if (!mapExists(flags->map))
      throw InputError(flags->map +
                       ": no such map (no .ot or .vmap): create one with 'vantage integrate'");
    const VoxelGrid map = io::loadMap(flags->map);
    const std::string name = flags->state == "-" ? "<stdin>" : flags->state;
    nlohmann::json state_json;
    try {
      state_json = nlohmann::json::parse(io::readFile(flags->state));
    } catch (const nlohmann::json::exception& e) {
      throw InputError(name + ": not valid JSON: " + e.what());
    }
    const mission::VehicleState state = parseState(state_json, name);
    const mission::Config config = configForMap(setup, map);
    std::vector<mission::RankedCandidate> chosen;
    std::vector<mission::CandidateSummary> valid;
    nlohmann::json reply = decideJson(config, setup.polygon_m, map, state, flags->count, &chosen,
                                      flags->threads, &valid);
    const bool has_view = reply["status"] == "ok" || reply["status"] == "explored";
    io::LiveDecision live;
    if (!flags->report.empty()) {  // also for a decision without a view: the page shows why
      reply["report"] = flags->report + "/report.html";
      live = liveDecision(config, setup.polygon_m, map, state, reply, chosen, valid);
      warnReport(writeLiveReport(flags->report, map, io::mapStem(flags->map), config, {}, &live));
    }
    if (!has_view) {  // no view: say why, exit 4
      std::cout << reply.dump(2) << "\n";
      throw PlanningError(reply["reason"].get<std::string>());
    }
    if (!flags->out.empty()) {
      PlanReport report;
      report.map = &map;
      report.map_name = io::mapStem(flags->map);
      report.candidates = {{1, valid}};
      warnReport(writePlanOutputs(
          live.has_remaining ? live.remaining
                             : mission::remainingPlan(config, setup.polygon_m, map, state, chosen),
          config, flags->out, io::Firmware::Px4, report));
      reply["out"] = flags->out;
    }
    std::cout << reply.dump(2) << "\n";
    return 0;
  };
  return command;
}

}  // namespace vantage::cli
