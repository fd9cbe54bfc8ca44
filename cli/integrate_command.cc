// `vantage integrate`: depth frames or point clouds into a saved map (in-flight replanning).

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/replan_support.h"
#include "core/check.h"
#include "core/error.h"
#include "core/map_update.h"
#include "io/atomic_file.h"
#include "io/config_io.h"
#include "io/map_io.h"

namespace vantage::cli {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

Command addIntegrateCommand(CLI::App& app) {
  struct Flags {
    std::string map, mission_file, report;
    std::vector<std::string> frames;
    double wait_s = 0.0;
    int checkpoint_frames = 25;
    double checkpoint_s = 10.0;
    bool quiet = false;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* sub = app.add_subcommand(
      "integrate",
      "Integrate sensor frames into a map, checkpointing it as it goes. FRAME: a depth image\n"
      "x.png with x.json beside it (or the .json), as 'vantage render' writes them, a PLY point\n"
      "cloud in world metres with 'comment origin x y z', or a PCD cloud (PCL v0.7, ascii/binary/\n"
      "binary_compressed) whose VIEWPOINT is the sensor pose (points in the sensor frame).\n"
      "Every frame is read and checked before the map is touched: a bad frame (size disagreeing\n"
      "with its metadata, non-finite pose, sensor origin more than the max range from the box)\n"
      "leaves the map on disk as it was. Then the frames are integrated in order, with a\n"
      "checkpoint every --checkpoint-frames frames or --checkpoint-s seconds and at the end: a\n"
      "checkpoint replaces MAP.vmap by one rename (the checkpoint before kept as MAP.prev.vmap,\n"
      "a map of its own: --map MAP.prev), so a kill or a full disk leaves the last checkpoint,\n"
      "complete, and loses only the frames integrated since. One writer at a time: integrate\n"
      "holds the map's lock (MAP.lock) and a second writer is refused with the holder's pid.");
  sub->add_option("--map", flags->map, "map stem or file (MAP.vmap, MAP.ot for octovis); created when missing")
      ->required();
  sub->add_option("--mission", flags->mission_file,
                  "mission file (YAML): the box and map options of a new map, camera options");
  sub->add_option("--wait", flags->wait_s,
                  "seconds to wait for another writer (integrate, session) to release the map "
                  "(default 0: fail at once, naming its pid)")
      ->check(CLI::Range(0.0, 86400.0));
  sub->add_option("--checkpoint-frames", flags->checkpoint_frames,
                  "checkpoint after this many frames (default 25)")
      ->check(CLI::Range(1, 1000000));
  sub->add_option("--checkpoint-s", flags->checkpoint_s,
                  "checkpoint when this many seconds passed since the last one (default 10)")
      ->check(CLI::Range(0.0, 86400.0));
  sub->add_flag("-q,--quiet", flags->quiet, "no progress lines on stderr");
  sub->add_option(
      "--report", flags->report,
      "live report folder: report.html (the map, the frames' sensor origins, the newest "
      "decision of next --report) rewritten at every checkpoint; an open page reloads it "
      "(docs/report.md)");
  sub->add_option("frames", flags->frames, "FRAME files (.png/.json depth frames, .ply or .pcd clouds)")
      ->required();
  Command command;
  command.app = sub;
  command.run = [flags]() {
    const Clock::time_point t0 = Clock::now();
    const MissionSetup setup = loadMission(flags->mission_file);
    if (!mapExists(flags->map) && !flags->mission_file.empty())
      io::makeDirectories(io::folderOf(io::mapStem(flags->map)));
    const io::MapLock lock = io::MapLock::acquire(flags->map, flags->wait_s);
    bool created = false;
    VoxelGrid map = openMap(flags->map, setup, !flags->mission_file.empty(), created);
    const std::size_t n = flags->frames.size();
    // Progress on stderr, at most one line every 2 s, from the first 2 s on.
    Clock::time_point last_progress = t0;
    auto progress = [&](const std::string& text) {
      if (flags->quiet || secondsSince(last_progress) < 2.0) return;
      last_progress = Clock::now();
      std::cerr << "integrate: " << text << " (" << formatValue(secondsSince(t0)) << " s)\n";
    };
    for (std::size_t i = 0; i < n; ++i) {  // every frame checked before the map is touched
      checkFrameNearBox(readFrameInput(flags->frames[i]), map.box());
      progress("checked " + std::to_string(i + 1) + " of " + std::to_string(n) + " frames");
    }
    MapUpdater updater(map.options(), setup.config.camera);
    std::int64_t occupied = 0, free = 0, no_return = 0;
    std::size_t saved = 0;  // frames of this call in the checkpoint on disk
    int checkpoints = 0;
    Clock::time_point last_checkpoint = Clock::now();
    std::vector<Eigen::Vector3d> unreported;  // sensor origins not yet in the report's frames.csv
    const mission::Config report_config = configForMap(setup, map);
    auto checkpoint = [&](std::size_t done) {
      try {
        const std::string warning = io::saveMap(map, flags->map);
        if (!warning.empty()) std::cerr << "vantage: warning: " << warning << "\n";
      } catch (const InputError& e) {
        throw InputError(std::string(e.what()) + " (the map on disk is the last checkpoint: it holds " +
                         std::to_string(saved) + " of the " + std::to_string(n) + " frames of this call" +
                         (created && checkpoints == 0 ? ", and no map was written yet" : "") + ")");
      }
      saved = done;
      ++checkpoints;
      last_checkpoint = Clock::now();
      if (!flags->report.empty()) {  // the live report after each batch of frames
        warnReport(writeLiveReport(flags->report, map, io::mapStem(flags->map), report_config,
                                   unreported));
        unreported.clear();
      }
    };
    for (std::size_t i = 0; i < n; ++i) {
      const FrameInput f = readFrameInput(flags->frames[i]);
      if (f.is_cloud)
        updater.integrate(map, f.cloud);
      else
        updater.integrate(map, f.depth);
      unreported.push_back(f.origin_m());
      occupied += updater.lastStats().occupied_updates;
      free += updater.lastStats().free_updates;
      no_return += updater.lastStats().no_return_voxels;
      const bool last = i + 1 == n;
      if (last || static_cast<int>(i + 1 - saved) >= flags->checkpoint_frames ||
          secondsSince(last_checkpoint) >= flags->checkpoint_s)
        checkpoint(i + 1);
      progress("integrated " + std::to_string(i + 1) + " of " + std::to_string(n) + " frames, " +
               std::to_string(saved) + " in the last checkpoint");
    }
    std::cout << "integrated " << n << " frame(s) into " << (created ? "a new map " : "")
              << io::mapStem(flags->map) << ".vmap (" << occupied << " occupied and " << free
              << " free voxel updates, " << no_return << " unknown voxels crossed by no-return rays; "
              << checkpoints << " checkpoint(s))\n";
    return 0;
  };
  return command;
}

}  // namespace vantage::cli
