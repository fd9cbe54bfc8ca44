// vantage bench: the headline speed figures on a standard generated state, as one JSON object.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <filesystem>
#include <random>
#include <thread>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/sim_setup.h"
#include "cli/simulation_run.h"
#include "core/covariance_intersection.h"
#include "core/gain_model.h"
#include "core/map_update.h"
#include "core/octomap_convert.h"
#include "core/reference_gain.h"
#include "core/synthetic.h"
#include "io/report.h"
#include "io/scene.h"
#include "io/sim_camera.h"

namespace vantage::cli {

namespace {

using Clock = std::chrono::steady_clock;

// Median wall time in milliseconds of `repeats` calls of f.
template <class F>
double medianMs(int repeats, F&& f) {
  std::vector<double> ms;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    f();
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

Eigen::Matrix3d randomSpd(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Matrix3d a;
  for (int i = 0; i < 9; ++i) a(i / 3, i % 3) = n(rng);
  return a * a.transpose() + 0.1 * Eigen::Matrix3d::Identity();
}

}  // namespace

Command addBenchCommand(CLI::App& app) {
  struct Args {
    int decisions = 8;
    bool skip_decisions = false;
    std::string scene;
    MeshFlags mesh;
    std::vector<double> box;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "bench", "Measure the speed of this machine on a standard generated state; prints one JSON "
               "object (integration, frame gain dense vs OctoMap reference, CI solves, rendering, "
               "decisions at the paper's settings)");
  sub->add_option("--decisions", args->decisions, "Decisions of the mission benchmark")->capture_default_str();
  sub->add_flag("--no-decisions", args->skip_decisions, "Skip the mission benchmark (the slow part)");
  sub->add_option("--scene", args->scene,
                  "Scene of the rendering and mission benchmarks: a bundled name or a mesh file (default: the "
                  "default scene)");
  addMeshFlags(sub, args->mesh);
  sub->add_option("--box", args->box,
                  "Box of the mission benchmark xmin,ymin,zmin,xmax,ymax,zmax in metres (default: the "
                  "standard 29 x 32 x 25 m box centred on the scene; for a large scene, e.g. its "
                  "extents + 2 m)")
      ->delimiter(',')
      ->expected(6);
  return {sub, [args] {
            // Bad flags are refused before the long measurements start.
            const bool own_box = !args->box.empty();
            const Box mission_box = own_box ? parseBox(args->box) : Box{};
            nlohmann::ordered_json out;
            const MapOptions map;
            const CameraOptions camera;
            const SyntheticScene scene = benchmarkScene();
            const Box box = benchmarkBox();

            // Frame integration into the 29 x 32 x 25 m box at 0.5 m.
            for (int size : {256, 1020}) {
              const auto poses = benchmarkIntegrationPoses();
              std::vector<DepthFrame> frames;
              for (const auto& p : poses) frames.push_back(renderDepthFrame(scene, p, camera, size));
              VoxelGrid grid(box, map);
              MapUpdater updater(map, camera);
              std::size_t k = 0;
              const double ms = medianMs(size == 256 ? 15 : 5, [&] { updater.integrate(grid, frames[k++ % frames.size()]); });
              out[size == 256 ? "integrate_ms_256" : "integrate_ms_1020"] = ms;
            }
            out["integrate_fps_256"] = 1000.0 / out["integrate_ms_256"].get<double>();

            // Frame gain at 64 x 64 rays on the half-explored state: dense engine vs OctoMap reference.
            const VoxelGrid state = makeBenchmarkState(map, camera);
            const GainOptions gain;
            const auto model = makeGainModel(gain, camera, map);
            const auto poses = benchmarkGainPoses();
            GainScratch scratch;
            double sink = 0;
            std::size_t k = 0;
            const std::int64_t steps0 = scratch.voxel_steps;
            const int dense_repeats = 60;
            const double dense_ms = medianMs(dense_repeats, [&] { sink += model->frameGain(state, poses[k++ % poses.size()], scratch); });
            const double steps_per_frame = static_cast<double>(scratch.voxel_steps - steps0) / dense_repeats;
            const auto tree = toOcTree(state);
            const ReferenceSideData side = makeReferenceSideData(state);
            ReferenceGain reference(gain, camera, map);
            k = 0;
            const double ref_ms = medianMs(15, [&] { sink += reference.frameGain(*tree, side, poses[k++ % poses.size()]); });
            out["gain_ms_per_frame_dense"] = dense_ms;
            out["gain_ms_per_frame_reference"] = ref_ms;
            out["gain_speedup"] = ref_ms / dense_ms;
            out["voxel_steps_per_frame"] = steps_per_frame;
            out["ns_per_voxel_step_dense"] = dense_ms * 1e6 / std::max(1.0, steps_per_frame);

            // Covariance intersection per voxel: closed-form seed, and the Ceres refinement.
            std::mt19937_64 rng(1);
            std::vector<std::vector<Eigen::Matrix3d>> problems(200);
            for (auto& p : problems)
              for (int i = 0; i < 4; ++i) p.push_back(randomSpd(rng));
            k = 0;
            const double cf_ms = medianMs(2000, [&] { sink += fuseSequentialClosedForm(problems[k++ % problems.size()]).trace; });
            k = 0;
            const double ceres_ms = medianMs(400, [&] { sink += fuseCovarianceIntersection(problems[k++ % problems.size()]).trace; });
            out["ci_closed_form_us_per_voxel"] = cf_ms * 1e3;
            out["ci_ceres_us_per_voxel"] = ceres_ms * 1e3;
            // The mix the map update meets (voxels seen view after view: most seeds stand, a
            // fifth go to Ceres), timed as a whole.
            const auto fusions = syntheticSurfaceFusions(30, 11, 5);
            const double fusions_ms = medianMs(15, [&] {
              for (const auto& f : fusions) sink += fuseCovarianceIntersectionInfo(f).trace;
            });
            out["ci_map_fusion_us_per_voxel"] = fusions_ms * 1e3 / static_cast<double>(fusions.size());

            // Simulated depth camera on the scene.
            const io::Scene s =
                io::loadScene(args->scene.empty() ? io::defaultSceneName() : args->scene, meshPlacement(args->mesh));
            io::DepthRenderer renderer(s.mesh);
            Pose view;
            view.position_m = Eigen::Vector3d(s.default_box.center().x(), s.default_box.min_m.y() - 5.0, 8.0);
            view.yaw_rad = yawTowardsAxis(view.position_m, s.default_box.center().head<2>());
            view.pitch_rad = degToRad(camera.mount_pitch_deg);
            out["render_ms_256"] = medianMs(20, [&] { sink += renderer.render(view, camera, 256, 0).depth_m[0]; });
            out["render_ms_1020"] = medianMs(5, [&] { sink += renderer.render(view, camera, 1020, 0).depth_m[0]; });

            // Decisions at the paper's settings: 100 candidates, 0.5 m voxels, 64 x 64 rays, frames
            // every 1 m, a 29 x 32 x 25 m box around the scene.
            if (!args->skip_decisions && args->decisions > 0) {
              mission::Config c;
              const Eigen::Vector3d centre = s.mesh_bounds.center();
              const Box standard{Eigen::Vector3d(centre.x() - 14.5, centre.y() - 16.0, 0.0),
                                 Eigen::Vector3d(centre.x() + 14.5, centre.y() + 16.0, 25.0)};
              c.mission.box = own_box ? mission_box : standard;
              c.mission.start_m = defaultStart(c.mission.box, c.hull.offset_m);
              c.mission.max_views = args->decisions;
              c.mission.useModelSpeeds();  // MODEL 6: 1 m/s along the 3-D path
              c.mission.time_cost = false;
              c.mission.return_guarantee = false;
              c.mission.time_limit_s = mission::MissionOptions::kMaxTimeS;  // no limit: the longest allowed
              c.camera.render_image_size_px = 128;
              c.camera.frame_rate_hz = 4;
              c.gain.evaluation = "checked";  // each decision also exhaustive, timed apart
              const std::string dir = "/tmp/vantage-bench-" + std::to_string(::getpid());
              const SimulationOutcome o = runSimulation(c, s, dir, 0, false, "", {}, false);  // no report.html
              std::vector<double> d, frames, setup, hull, scoring, paths, gains, ranking, exhaustive, gaps;
              int compared = 0, same = 0, rechecked = 0, hulls_reused = 0;
              for (const auto& v : o.result.views) {
                d.push_back(v.decision_wall_s * 1e3);
                frames.push_back(v.predicted_frames);
                setup.push_back(v.timing.setup_s * 1e3);
                hull.push_back(v.timing.hull_s * 1e3);
                scoring.push_back(v.timing.score_s * 1e3);
                paths.push_back(v.timing.paths_cpu_s * 1e3);
                gains.push_back(v.timing.gain_cpu_s * 1e3);
                ranking.push_back(v.timing.rank_s * 1e3);
                rechecked += v.timing.rechecked;
                hulls_reused += v.timing.hull_reused ? 1 : 0;
                // The exhaustive decision: the same setup and hull, the exhaustive scoring.
                exhaustive.push_back((v.decision_wall_s - v.timing.score_s + v.timing.exhaustive_score_s) * 1e3);
                if (v.timing.exhaustive_compared) {
                  ++compared;
                  same += v.timing.exhaustive_same_choice ? 1 : 0;
                  gaps.push_back(v.timing.exhaustive_utility_gap);
                }
              }
              if (!d.empty()) {  // the one definition of summary.json and simulate's summary
                out["decision_ms_median"] = io::percentile(d, 50.0);
                out["decision_ms_p90"] = io::percentile(d, 90.0);
                out["decisions"] = d.size();
                const Box& b = c.mission.box;  // where they were decided (--box or the standard one)
                out["decision_box_m"] = {b.min_m.x(), b.min_m.y(), b.min_m.z(), b.max_m.x(), b.max_m.y(), b.max_m.z()};
                out["decision_frames_median"] = io::percentile(frames, 50.0);  // predicted frames scored
                // gain.evaluation screened against exhaustive on the same candidates.
                out["decision_ms_median_exhaustive"] = io::percentile(exhaustive, 50.0);
                out["decision_same_choice_frac"] = compared > 0 ? static_cast<double>(same) / compared : 0.0;
                out["decision_utility_gap_max"] = gaps.empty() ? 0.0 : *std::max_element(gaps.begin(), gaps.end());
                out["decision_rechecked_mean"] = static_cast<double>(rechecked) / static_cast<double>(d.size());
                // Where a decision's time goes (medians; the scoring's paths and gains in CPU ms
                // summed over the threads).
                out["decision_setup_ms_median"] = io::percentile(setup, 50.0);
                out["decision_hull_ms_median"] = io::percentile(hull, 50.0);
                // Decisions whose map boundary was the last one's: the hull kept, not wrapped.
                out["decision_hulls_reused"] = hulls_reused;
                out["decision_scoring_ms_median"] = io::percentile(scoring, 50.0);
                out["decision_paths_cpu_ms_median"] = io::percentile(paths, 50.0);
                out["decision_gain_cpu_ms_median"] = io::percentile(gains, 50.0);
                out["decision_rank_ms_median"] = io::percentile(ranking, 50.0);
              }
              std::error_code ec;
              std::filesystem::remove_all(dir, ec);
            }
            out["threads"] = std::thread::hardware_concurrency();
            out["checksum"] = sink;  // keeps the timed work from being optimised away
            std::cout << out.dump(2) << "\n";
            return 0;
          }};
}

}  // namespace vantage::cli
