// vantage simulate: a whole exploration of a scene mesh with the simulated depth camera.

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "cli/replan_support.h"
#include "cli/sim_setup.h"
#include "cli/simulation_run.h"

namespace vantage::cli {

Command addSimulateCommand(CLI::App& app) {
  auto args = std::make_shared<SimArgs>();
  auto quiet = std::make_shared<bool>(false);
  CLI::App* sub = app.add_subcommand(
      "simulate", "Explore a scene mesh with the simulated depth camera and write the metrics, "
                  "trajectory, map, plots and the waypoint mission");
  addSimFlags(sub, *args, true);
  sub->add_flag("--quiet,-q", *quiet, "No progress display");
  sub->footer(
      "Writes to --out: run.yaml, metrics.csv/.json, trajectory.csv, viewpoints.csv,\n"
      "summary.json, map.vmap (the full map state; map.ot and map.bt open in octovis), SVG\n"
      "plots, candidates.csv, report.html (the page with the 3-D view: open it in a browser)\n"
      "and the mission in every export format under mission/ (with plan.json). Example:\n"
      "  vantage simulate --scene gz_house_1 --views 20 --out out/house");
  return {sub, [args, quiet] {
            const SimulationOutcome r = runSimulation(*args, !*quiet);
            printSummary(r, std::cout);
            warnReport(r.report);
            return 0;
          }};
}

}  // namespace vantage::cli
