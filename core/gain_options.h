#pragma once
// Options of the information-gain models (MODEL.md sections 5 and 9).

#include <string>
#include <vector>

#include "core/check.h"

namespace vantage {

// The gain models, by configuration name. makeGainModel() maps each to its type.
inline const std::vector<std::string>& gainModelNames() {
  static const std::vector<std::string> names = {
      "expected_uncertainty", "proximity_count",  "vasquez_gomez",     "occlusion_aware",
      "unobserved_voxel",     "rear_side_voxel",  "rear_side_entropy", "average_entropy"};
  return names;
}

struct GainOptions {
  std::string model = "expected_uncertainty";  // the paper's
  int rays_per_axis = 64;                      // R x R rays over the full field of view
  double min_visibility = 0.05;                // a ray through unknown space stops below this
  double unknown_occupancy = 0.5;              // prior occupancy of unknown space
  double frame_spacing_m = 1.0;                // predicted frames along a path
  // A path's gain (docs/model.md 20): "distinct_voxels" counts each voxel once per path, in the
  // first predicted frame that reaches it; "sum_of_frames" sums the frames' gains, each against
  // the current map (MODEL 6 as printed: a voxel seen by n frames counts n times).
  std::string path_gain = "distinct_voxels";
  // How gain and cost are balanced (docs/model.md, decision 20): "per_decision" U = I / I_max -
  // d / d_max - turn_share theta / pi - time terms (CostOptions), each term a share of the
  // decision's own range (I_max, d_max: the largest gain and path among its candidates);
  // "gain_scale" U = gain_scale I - cost (Eq. 4 and 17 with a scale: the paper's form).
  std::string balance = "per_decision";
  // A candidate is worth flying to when its gain per metre of path reaches this share of a
  // new-surface frame (every ray meets one unknown voxel at the hull offset) per frame spacing
  // (MissionOptions::stop_when_explored). 0.0001: a new voxel per 3 m flown (docs/model.md 27;
  // 0.0003, one per metre, until the no-return evidence took the air's gain away).
  double worth_fraction = 0.0001;
  // The gain floor (docs/model.md 32): a candidate other than the start whose gain is below this
  // share of I_max (the decision's largest gain) is not chosen while another reaches it; 0: off,
  // every candidate competes (the paper). Not for the baselines.
  double min_gain_share = 0.0;
  double gain_scale = 0.3;                     // with balance gain_scale (docs/model.md)
  // How the candidates' gains are evaluated (docs/model.md 23): "exhaustive" every predicted
  // frame and ray of every candidate; "screened" first a screen of every candidate (the rays of
  // every screen_ray_stride-th row and column, the frames every screen_frame_stride spacings),
  // then exactly the screen_recheck best by screened utility and the screen_recheck_gain
  // largest screened gains (and those that could hold I_max, below); only an exact gain can be
  // chosen. "checked": screened, and every decision also scored exhaustively, timed apart, to
  // compare the choices (`vantage bench`).
  std::string evaluation = "screened";
  int screen_ray_stride = 2;  // (at most rays_per_axis: a larger one acts as rays_per_axis)
  int screen_frame_stride = 2;
  int screen_recheck = 12;
  int screen_recheck_gain = 3;
  // screened: after those re-checks, I_max is sought among the rest (docs/model.md 23, 2026-12-25):
  // every candidate whose screened gain, times the largest exact-to-screened ratio of the
  // re-checked contenders (screened gain at least half the largest) and 1 + screen_imax_margin,
  // exceeds the largest exact gain is re-checked too, until none is left (not with balance
  // gain_scale, whose utilities do not depend on I_max).
  bool screen_imax_search = true;
  double screen_imax_margin = 0.1;
  double proximity_max_distance_m = 2.0;       // proximity count: unknown voxels this close count
  // No-return evidence (docs/model.md 27): the paper's gain expects nothing of an unknown voxel
  // that the no-return rays of at least this many frames crossed within range (nothing was there
  // to return them); the ray goes on through it as through free space. 0: every unknown voxel is
  // expected alike (MODEL 5). The baselines keep their published gains.
  int no_return_frames = 2;

  void validate() const {
    bool known = false;
    std::string list;
    for (const auto& n : gainModelNames()) {
      known = known || n == model;
      list += (list.empty() ? "" : ", ") + n;
    }
    if (!known) failOption("gain.model", model, "must be one of " + list);
    requireRange("gain.rays_per_axis", rays_per_axis, 1, 4096);
    requireOpenRange("gain.min_visibility", min_visibility, 0.0, 1.0);
    requireOpenRange("gain.unknown_occupancy", unknown_occupancy, 0.0, 1.0);
    requirePositive("gain.frame_spacing_m", frame_spacing_m);
    if (!(frame_spacing_m >= 0.01))
      failOption("gain.frame_spacing_m", frame_spacing_m,
                 "must be >= 0.01 m (a predicted frame per cm of path at most)");
    requireAtMost("gain.frame_spacing_m", frame_spacing_m, 1000.0, "m (1 km)");
    if (path_gain != "distinct_voxels" && path_gain != "sum_of_frames")
      failOption("gain.path_gain", path_gain, "must be one of distinct_voxels, sum_of_frames");
    requirePositive("gain.gain_scale", gain_scale);
    requireAtMost("gain.gain_scale", gain_scale, 1e12, "(the bundled scenes take 0.3)");
    if (balance != "per_decision" && balance != "gain_scale")
      failOption("gain.balance", balance, "must be one of per_decision, gain_scale");
    requireOpenRange("gain.worth_fraction", worth_fraction, 0.0, 1.0);
    requireRange("gain.min_gain_share", min_gain_share, 0.0, 1.0);
    if (evaluation != "screened" && evaluation != "exhaustive" && evaluation != "checked")
      failOption("gain.evaluation", evaluation, "must be one of screened, exhaustive, checked");
    requireRange("gain.screen_ray_stride", screen_ray_stride, 1, 4096);
    requireRange("gain.screen_frame_stride", screen_frame_stride, 1, 1000);
    requireRange("gain.screen_recheck", screen_recheck, 1, 100000);
    requireRange("gain.screen_recheck_gain", screen_recheck_gain, 0, 100000);
    requireRange("gain.screen_imax_margin", screen_imax_margin, 0.0, 100.0);
    requirePositive("gain.proximity_max_distance_m", proximity_max_distance_m);
    requireRange("gain.no_return_frames", no_return_frames, 0, 255);
    requireAtMost("gain.proximity_max_distance_m", proximity_max_distance_m, 1000.0, "m (1 km)");
  }

  template <class V>
  void fields(V& v) {
    v("model", model, "gain model: expected_uncertainty (the paper), proximity_count, "
                      "vasquez_gomez, occlusion_aware, unobserved_voxel, rear_side_voxel, "
                      "rear_side_entropy, average_entropy");
    v("rays_per_axis", rays_per_axis, "R: R x R rays per predicted frame");
    v("min_visibility", min_visibility, "a ray through unknown space stops below this P_vis");
    v("unknown_occupancy", unknown_occupancy, "prior occupancy of unknown space");
    v("frame_spacing_m", frame_spacing_m, "predicted frames every this many metres of path");
    v("path_gain", path_gain,
      "distinct_voxels: a voxel counts once per path (first frame reaching it); sum_of_frames: the "
      "frames' gains summed (MODEL 6 as printed)");
    v("balance", balance,
      "per_decision: U = I / I_max - d / d_max - cost.turn_share theta / pi - time terms over the "
      "decision's candidates (no scale to calibrate); gain_scale: U = gain_scale * I - cost (the "
      "paper's form)");
    v("worth_fraction", worth_fraction,
      "a candidate is worth flying to when its gain per metre reaches this share of a new-surface frame "
      "(every ray meets new surface at the hull offset) per frame spacing");
    v("min_gain_share", min_gain_share,
      "a candidate whose gain is below this share of the decision's largest is not chosen while another "
      "reaches it: fewer views of little gain, more turns back (docs/model.md 32); 0: off");
    v("evaluation", evaluation,
      "screened: every candidate screened (sparser rays and frames), the best re-checked exactly and only those "
      "chosen (docs/model.md 23); exhaustive: every frame and ray of every candidate; checked: screened, and "
      "each decision also scored exhaustively to compare (slow)");
    v("screen_ray_stride", screen_ray_stride, "screened: the screen's rays, every this-many-th row and column");
    v("screen_frame_stride", screen_frame_stride, "screened: the screen's frames, every this many frame spacings");
    v("screen_recheck", screen_recheck, "screened: candidates re-checked exactly, best screened utility first");
    v("screen_recheck_gain", screen_recheck_gain,
      "screened: also re-checked exactly, the largest screened gains (they set I_max)");
    v("screen_imax_search", screen_imax_search,
      "screened: then re-check every other candidate that could hold I_max (docs/model.md 23)");
    v("screen_imax_margin", screen_imax_margin,
      "screened: that search's margin on the largest exact-to-screened ratio seen (0.1 = 10 %)");
    v("gain_scale", gain_scale,
      "s in U = s I - cost with balance gain_scale; 0.3 matched the paper's turn balance on the bundled scenes (docs/model.md)");
    v("proximity_max_distance_m", proximity_max_distance_m,
      "proximity count: unknown voxels within this distance behind a surface");
    v("no_return_frames", no_return_frames,
      "expected_uncertainty: an unknown voxel crossed within range by the no-return rays of this many frames is "
      "expected empty (no gain; docs/model.md 27); 0: every unknown voxel alike (MODEL 5)");
  }
};

}  // namespace vantage
