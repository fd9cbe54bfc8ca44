// vantage compare: the paper's protocol (MODEL.md section 10) for several gain models.

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "cli/commands.h"
#include "cli/replan_support.h"
#include "cli/sim_setup.h"
#include "cli/simulation_run.h"
#include "core/error.h"
#include "core/gain_model.h"
#include "io/report.h"
#include "io/report_html.h"

namespace vantage::cli {

Command addCompareCommand(CLI::App& app) {
  struct Args {
    SimArgs sim;
    std::string methods = "expected_uncertainty,proximity_count,vasquez_gomez";
    int starts = 10;
    int jobs = 0;
    bool quiet = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "compare", "Compare gain models with the paper's protocol: starts on a circle around the "
                 "building, vertical take-off, N views each, time-dependent cost and return "
                 "guarantee off; tables, the paper's Figures 7-10 and summary.md");
  addSimFlags(sub, args->sim, false);
  sub->add_option("--methods", args->methods, "Comma-separated gain models")->capture_default_str();
  sub->add_option("--starts", args->starts, "Start points equally spaced on a circle on the ground")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  sub->add_option("--jobs", args->jobs, "Runs in parallel (default: all cores; each run scores on one thread)");
  sub->add_flag("--quiet,-q", args->quiet, "No progress lines");
  sub->footer("Example: vantage compare --scene gz_house_1 --starts 10 --views 40 --out out/compare");
  return {sub, [args] {
            const io::Scene scene = io::loadScene(args->sim.scene, meshPlacement(args->sim.mesh));
            if (const std::string note = placementNote(scene); !note.empty())
              std::fprintf(stderr, "%s\n", note.c_str());
            // MODEL 1's cruise speed and MODEL 5's gain of unknown space (no no-return evidence:
            // the protocol's global uncertainty rewards resolving empty air; docs/model.md 27)
            // unless the mission file sets them.
            mission::Config paper;
            paper.mission.useModelSpeeds();
            paper.gain.no_return_frames = 0;
            mission::Config base = effectiveConfig(args->sim, scene, paper);
            warnAboutTheBox(scene, base);
            base.mission.time_cost = false;         // MODEL 10: time-dependent cost off
            base.mission.return_guarantee = false;  // the paper's comparison runs without it
            base.mission.stop_on_nonpositive_utility = false;  // every run flies its N views
            base.mission.stop_when_explored = false;
            if (!args->sim.time_limit_s)  // no time limit: the longest a mission may be
              base.mission.time_limit_s = mission::MissionOptions::kMaxTimeS;

            std::vector<std::string> methods;
            std::stringstream list(args->methods);
            for (std::string m; std::getline(list, m, ',');)
              if (!m.empty()) methods.push_back(m);
            if (methods.empty()) throw ConfigError("--methods", "--methods = \"\": must name at least one gain model");

            const auto starts = circleStarts(base.mission.box, base.hull.offset_m, args->starts);
            struct Job {
              std::size_t method, start;
            };
            std::vector<Job> jobs;
            std::vector<mission::Config> configs;
            for (std::size_t m = 0; m < methods.size(); ++m) {
              for (std::size_t s = 0; s < starts.size(); ++s) {
                mission::Config c = base;
                c.gain.model = methods[m];
                c.mission.start_m = starts[s];
                c.validate();  // a bad method name fails here, before any run
                jobs.push_back({m, s});
                configs.push_back(c);
              }
            }
            // The baselines' runs first: they pay nothing for distance and fly three to four times
            // farther under this protocol (docs/results.md), so the last runs, which leave cores
            // idle as they end, are the short ones. Each run's result does not depend on the order.
            std::vector<std::size_t> order(jobs.size());
            for (std::size_t j = 0; j < jobs.size(); ++j) order[j] = j;
            std::stable_partition(order.begin(), order.end(), [&](std::size_t j) {
              return makeGainModel(configs[j].gain, configs[j].camera, configs[j].map)
                  ->isBaseline();
            });
            std::vector<io::MethodRuns> results(methods.size());
            for (std::size_t m = 0; m < methods.size(); ++m) {
              results[m].method = methods[m];
              results[m].runs.resize(starts.size());
            }
            const int workers = std::max(1, std::min<int>(args->jobs > 0 ? args->jobs
                                                                        : std::thread::hardware_concurrency(),
                                                         static_cast<int>(jobs.size())));
            std::atomic<std::size_t> next{0}, done{0};
            std::size_t views_done = 0;
            const std::size_t views_total = jobs.size() * static_cast<std::size_t>(base.mission.max_views);
            const bool tty = ::isatty(STDERR_FILENO);
            std::mutex mutex;
            // Progress over all runs: on a terminal one line kept up to date, else a line every
            // 10 views (runs can take minutes each).
            auto onView = [&](const mission::Progress&) {
              std::lock_guard<std::mutex> lock(mutex);
              ++views_done;
              if (!args->quiet && (tty || views_done % 10 == 0))
                std::fprintf(stderr, "%scompare: %zu/%zu views, %zu/%zu runs done%s", tty ? "\r" : "",
                             views_done, views_total, done.load(), jobs.size(), tty ? "   " : "\n");
            };
            std::exception_ptr failure;
            auto work = [&] {
              for (std::size_t k; (k = next++) < jobs.size();) {
                try {
                  const std::size_t j = order[k];
                  const Job& job = jobs[j];
                  const std::string dir = args->sim.out + "/runs/" + methods[job.method] + "/start_" +
                                          std::to_string(job.start + 1);
                  SimulationOutcome o =
                      runSimulation(configs[j], scene, dir, 1, false, "", onView, false);
                  results[job.method].runs[job.start] = std::move(o.result);
                  std::lock_guard<std::mutex> lock(mutex);
                  ++done;
                  if (!args->quiet)
                    std::fprintf(stderr, "%scompare: %zu/%zu runs done (%s, start %zu)\n", tty ? "\r" : "", done.load(),
                                 jobs.size(), methods[job.method].c_str(), job.start + 1);
                } catch (...) {
                  std::lock_guard<std::mutex> lock(mutex);
                  if (!failure) failure = std::current_exception();
                  next = jobs.size();
                }
              }
            };
            std::vector<std::thread> pool;
            for (int w = 1; w < workers; ++w) pool.emplace_back(work);
            work();
            for (auto& t : pool) t.join();
            if (failure) std::rethrow_exception(failure);
            io::writeComparisonReport(results, args->sim.out);
            const io::ReportWritten page = io::writeReport(args->sim.out);
            std::cout << "compare: " << jobs.size() << " runs; tables, figures and summary.md in "
                      << args->sim.out << "/\nreport: " << page.html_path
                      << " (open it in a browser)\n";
            warnReport(page);
            return 0;
          }};
}

}  // namespace vantage::cli
