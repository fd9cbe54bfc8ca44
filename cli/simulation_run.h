#pragma once
// One simulated exploration from flags to files, shared by simulate, compare and demo.

#include <iosfwd>
#include <functional>
#include <string>

#include "cli/sim_setup.h"
#include "io/report_html.h"
#include "mission/explorer.h"

namespace vantage::cli {

struct SimulationOutcome {
  mission::Config config;
  mission::MissionResult result;
  double min_clearance_to_mesh_m = 0;
  std::string out_dir;
  io::ReportWritten report;  // report.html (kind empty when none was written)
};

// Loads the scene, runs the mission and writes every output into args.out. With `progress`, a
// line per viewpoint goes to standard error.
SimulationOutcome runSimulation(const SimArgs& args, bool progress);

// One progress line on stderr after a viewpoint ("view i/N  uncertainty ...  decision ... s
// mission ... s  left ... s"), prefixed by `label`: rewritten in place on a terminal (end the run
// with a newline then), one line per view otherwise.
void printProgress(const mission::Progress& p, const std::string& label, bool tty);
// Runs with an explicit configuration (compare: one start and method of the protocol).
// `on_view` (optional) is called after every viewpoint, from the thread that runs the mission.
// `report`: write report.html into the folder too (compare's runs do without: `vantage report`
// draws one on demand).
SimulationOutcome runSimulation(const mission::Config& config, const io::Scene& scene,
                                const std::string& out_dir, int threads, bool progress,
                                const std::string& label = "",
                                const std::function<void(const mission::Progress&)>& on_view = {},
                                bool report = true);

void printSummary(const SimulationOutcome& outcome, std::ostream& out);

}  // namespace vantage::cli
