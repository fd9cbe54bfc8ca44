// `vantage session`: the map kept in memory, JSON lines on stdin/stdout (docs/session.md).

#include <chrono>
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/replan_support.h"
#include "cli/session_protocol.h"
#include "core/error.h"
#include "core/map_update.h"
#include "io/atomic_file.h"
#include "io/map_io.h"

namespace vantage::cli {

namespace {

void reply(const nlohmann::json& j) {
  std::cout << replyLine(j) << "\n";
  std::cout.flush();
}

}  // namespace

Command addSessionCommand(CLI::App& app) {
  struct Flags {
    std::string map, mission_file, report;
    int threads = 0;
    double wait_s = 0.0;
    double report_every_s = 2.0;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* sub = app.add_subcommand(
      "session",
      "Keep the map in memory and speak JSON lines on stdin/stdout (one request per line, one\n"
      "reply per line; see docs/session.md):\n"
      "  {\"type\":\"frame\",\"depth_png\":\"x.png\",\"depth_json\":\"x.json\"}  -> "
      "{\"type\":\"ack\",\"frames\":n}\n"
      "  {\"type\":\"cloud\",\"ply\":\"c.ply\"} (or \"pcd\":\"c.pcd\")       -> "
      "{\"type\":\"ack\",\"frames\":n}\n"
      "  {\"type\":\"next\",\"state\":{...},\"count\":K}                  -> {\"type\":\"next\", "
      "...as 'vantage next'}\n"
      "  {\"type\":\"quit\"}\n"
      "Every line gets one reply: a bad request (invalid JSON or UTF-8, an unknown type, a bad\n"
      "field or file, a line over 1 MiB) gets {\"type\":\"error\",\"message\":\"...\"} and the\n"
      "session goes on. After every frame the map is checkpointed (MAP.vmap replaced by one\n"
      "rename; the checkpoint before kept as MAP.prev.vmap), so a kill loses at most the frame in\n"
      "flight. The session holds the map's lock (MAP.lock): one writer at a time. On start an\n"
      "existing MAP is loaded, so a restarted session resumes where the last one was.");
  sub->add_option("--map", flags->map, "map stem or file (MAP.vmap, MAP.ot for octovis); created when missing")
      ->required();
  sub->add_option(
      "--mission", flags->mission_file,
      "mission file (YAML): box and map options of a new map, start, time limit, costs");
  sub->add_option("--threads", flags->threads, "scoring threads (default: all cores)");
  sub->add_option("--wait", flags->wait_s,
                  "seconds to wait for another writer (integrate, session) to release the map "
                  "(default 0: fail at once, naming its pid)")
      ->check(CLI::Range(0.0, 86400.0));
  sub->add_option(
      "--report", flags->report,
      "live report folder: report.html (the map, the frames' sensor origins, the newest "
      "decision's candidates and remaining mission) rewritten after every decision and "
      "batch of frames; an open page reloads it (docs/report.md)");
  sub->add_option(
         "--report-every-s", flags->report_every_s,
         "with --report: a batch of frames ends when this many seconds passed since the last "
         "report (and at every next, quit and the end of input)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 86400.0));
  Command command;
  command.app = sub;
  command.run = [flags]() {
    const MissionSetup setup = loadMission(flags->mission_file);
    if (!mapExists(flags->map) && !flags->mission_file.empty())
      io::makeDirectories(io::folderOf(io::mapStem(flags->map)));
    const io::MapLock lock = io::MapLock::acquire(flags->map, flags->wait_s);
    bool created = false;
    VoxelGrid map = openMap(flags->map, setup, !flags->mission_file.empty(), created);
    const mission::Config config = configForMap(setup, map);
    MapUpdater updater(map.options(), config.camera);
    long frames = 0;      // integrated into the map in memory
    long saved = 0;       // of which in the checkpoint on disk
    // The live report (--report): the frames' sensor origins not yet in it, and when it was
    // written.
    std::vector<Eigen::Vector3d> unreported;
    std::chrono::steady_clock::time_point last_report{};  // long ago: the first frame is reported
    auto report =
        [&](const io::LiveDecision* decision) -> std::string {  // "" or a warning for the reply
      if (flags->report.empty()) return "";
      try {
        const io::ReportWritten page = writeLiveReport(flags->report, map, io::mapStem(flags->map),
                                                       config, unreported, decision);
        unreported.clear();
        last_report = std::chrono::steady_clock::now();
        return page.warning;
      } catch (const Error& e) {
        return std::string("the live report was not written: ") + e.what();
      }
    };
    auto due = [&] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - last_report)
                 .count() >= flags->report_every_s;
    };
    nlohmann::json ready = {
        {"type", "ready"}, {"map", io::mapStem(flags->map)}, {"resumed", !created}};
    if (const std::string warning = report(nullptr); !warning.empty()) ready["warning"] = warning;
    reply(ready);
    std::string line;
    bool too_long = false;
    while (readSessionLine(std::cin, line, too_long)) {
      if (too_long) {
        reply(errorReply("request line longer than " + std::to_string(kMaxSessionLineBytes) +
                         " bytes: refused (docs/session.md)"));
        continue;
      }
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      try {
        const SessionRequest req = parseSessionRequest(line);
        switch (req.type) {
          case SessionRequest::Type::Quit:
            if (!unreported.empty()) report(nullptr);
            reply({{"type", "bye"}, {"frames", frames}});
            return 0;
          case SessionRequest::Type::Frame:
          case SessionRequest::Type::Cloud: {
            FrameInput f;
            if (req.type == SessionRequest::Type::Frame) {
              f = readDepthInput(req.depth_json, req.depth_png);
            } else {
              f = readFrameInput(req.cloud_file);
              if (!f.is_cloud)
                throw InputError(req.cloud_file + ": a \"cloud\" request needs a .ply or .pcd file");
            }
            checkFrameNearBox(f, map.box());
            if (f.is_cloud)
              updater.integrate(map, f.cloud);
            else
              updater.integrate(map, f.depth);
            ++frames;
            std::string warning;
            try {
              warning = io::saveMap(map, flags->map);
            } catch (const InputError& e) {
              throw InputError(std::string(e.what()) + " (the frame is in the map in memory; the map on disk holds " +
                               std::to_string(saved) + " of the session's " + std::to_string(frames) +
                               " frames until a checkpoint succeeds)");
            }
            saved = frames;
            if (!flags->report.empty()) unreported.push_back(f.origin_m());
            if (!flags->report.empty() && due()) {
              const std::string report_warning = report(nullptr);
              warning += (warning.empty() || report_warning.empty() ? "" : "; ") + report_warning;
            }
            nlohmann::json ack = {{"type", "ack"}, {"frames", frames}};
            if (!warning.empty()) ack["warning"] = warning;
            reply(ack);
            break;
          }
          case SessionRequest::Type::Next: {
            std::vector<mission::RankedCandidate> chosen;
            std::vector<mission::CandidateSummary> valid;
            nlohmann::json out = decideJson(config, setup.polygon_m, map, req.state, req.count,
                                            &chosen, flags->threads, &valid);
            out["type"] = "next";
            if (!flags->report.empty()) {
              const io::LiveDecision live =
                  liveDecision(config, setup.polygon_m, map, req.state, out, chosen, valid);
              if (const std::string warning = report(&live); !warning.empty())
                out["warning"] = warning;
            }
            reply(out);
            break;
          }
        }
      } catch (const std::exception& e) {
        reply(errorReply(e.what()));
      }
    }
    if (!unreported.empty()) report(nullptr);
    return 0;  // end of input
  };
  return command;
}

}  // namespace vantage::cli
