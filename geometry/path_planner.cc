#include "geometry/path_planner.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "core/error.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace vantage::geometry {

namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t hashQuery(std::uint64_t seed, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  std::uint64_t h = splitmix64(seed);
  for (int k = 0; k < 3; ++k) {
    std::uint64_t bits_a = 0, bits_b = 0;
    std::memcpy(&bits_a, &a[k], sizeof bits_a);
    std::memcpy(&bits_b, &b[k], sizeof bits_b);
    h = splitmix64(h ^ bits_a);
    h = splitmix64(h ^ bits_b);
  }
  return h;
}

std::uint_fast32_t nonZero32(std::uint64_t x) {
  const auto v = static_cast<std::uint32_t>(x ^ (x >> 32));
  return v == 0 ? 1u : v;
}

Eigen::Vector3d toVector(const ob::State* s) {
  const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
  return {v[0], v[1], v[2]};
}

// Uniform sampler with its own seed, so a query's result does not depend on earlier queries.
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint_fast32_t seed)
      : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

// A planner whose own random numbers (RRT*'s goal bias) come from the query's seed, not from
// OMPL's global sequence, which threads would draw from in any order.
template <class Planner>
class Seeded : public Planner {
 public:
  Seeded(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : Planner(si) {
    this->rng_.setLocalSeed(seed ^ 0x5bd1e995u);
  }
};

class SegmentValidator : public ob::MotionValidator {
 public:
  SegmentValidator(const ob::SpaceInformationPtr& si, const PathPlanner& planner)
      : ob::MotionValidator(si), planner_(planner) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    if (planner_.segmentValid(toVector(s1), toVector(s2))) {
      ++valid_;
      return true;
    }
    ++invalid_;
    return false;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    const Eigen::Vector3d a = toVector(s1), b = toVector(s2);
    if (planner_.segmentValid(a, b)) {
      ++valid_;
      return true;
    }
    ++invalid_;
    // Walk forward to the last point whose prefix is valid.
    const double length = (b - a).norm();
    const double step = planner_.checkStepM();
    double good = 0.0;
    for (double t = step; t < length; t += step) {
      if (!planner_.segmentValid(a, a + (b - a) * (t / length))) break;
      good = t / length;
    }
    if (last_valid.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, good, last_valid.first);
    last_valid.second = good;
    return false;
  }

 private:
  const PathPlanner& planner_;
};

std::string describe(const Eigen::Vector3d& p) { return formatValue(p); }

}  // namespace

PathPlanner::PathPlanner(const ClearanceField& clearance, const FlightArea& area,
                         const Box& planning_bounds, const PathOptions& options,
                         double clearance_m, std::uint64_t seed)
    : clearance_(clearance),
      area_(area),
      bounds_(planning_bounds),
      options_(options),
      clearance_m_(clearance_m),
      seed_(seed) {
  options_.validate();
  requireNonNegative("candidates.clearance_m", clearance_m);
  planning_bounds.validate("paths.planning_bounds");
  bounds_.min_m.z() = std::max(bounds_.min_m.z(), area.min_altitude_m);
  bounds_.max_m.z() = std::min(bounds_.max_m.z(), area.max_altitude_m);
  step_m_ = options_.check_step_m > 0 ? options_.check_step_m : 0.5 * clearance.voxelSize();
  // OMPL: warnings only, and one global seed before any OMPL RNG exists (reproducible runs).
  static std::once_flag once;
  std::call_once(once, [seed] {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(nonZero32(splitmix64(seed)));
  });
}

std::string PathPlanner::pointProblem(const Eigen::Vector3d& p) const {
  if (std::string where = placeProblem(p); !where.empty()) return where;
  const double d = clearance_.distanceM(p);
  if (!(d >= clearance_m_))
    return "its clearance " + formatValue(d) + " m is below " + formatValue(clearance_m_) + " m";
  return {};
}

std::string PathPlanner::placeProblem(const Eigen::Vector3d& p) const {
  if (!p.allFinite()) return "it is not a finite point";
  if (p.z() < area_.min_altitude_m || p.z() > area_.max_altitude_m)
    return "its altitude " + formatValue(p.z()) + " m is outside the flight band " +
           formatValue(area_.min_altitude_m) + " .. " + formatValue(area_.max_altitude_m) + " m";
  if (!area_.containsXY(p.head<2>())) return "it is outside the flight area polygon";
  if (!bounds_.contains(p))
    return "it is outside the planning bounds " + formatValue(bounds_.min_m) + " .. " +
           formatValue(bounds_.max_m);
  return {};
}

std::optional<Eigen::Vector3d> PathPlanner::escapePoint(const Eigen::Vector3d& from) const {
  const double d0 = clearance_.distanceM(from);
  if (!(d0 > 0) || d0 >= clearance_m_) return std::nullopt;  // inside a voxel cube, or not the problem
  auto otherwiseValid = [&](const Eigen::Vector3d& p) { return placeProblem(p).empty(); };
  if (!otherwiseValid(from)) return std::nullopt;
  const double h = step_m_;
  Eigen::Vector3d g;
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[a] = h;
    g[a] = clearance_.distanceM(from + e) - clearance_.distanceM(from - e);
  }
  if (!(g.norm() > 0)) return std::nullopt;
  g.normalize();
  for (double t = 0.5 * h; t <= 2.0 * clearance_m_; t += 0.5 * h) {
    const Eigen::Vector3d q = from + t * g;
    if (!otherwiseValid(q)) return std::nullopt;
    if (clearance_.distanceM(q) < clearance_m_) continue;
    if (!pointProblem(q).empty() || !clearance_.segmentClear(from, q, d0 - 2e-3, 0.5 * step_m_))  // 2 x the graze tolerance
      return std::nullopt;
    return q;
  }
  return std::nullopt;
}

bool PathPlanner::segmentValid(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  // Bounds and altitude band are convex: the end points decide. The polygon may be concave.
  if (!bounds_.contains(a) || !bounds_.contains(b)) return false;
  if (area_.polygon_m.size() >= 3) {
    const double length = (b - a).norm();
    const int n = static_cast<int>(std::ceil(length / step_m_));
    for (int k = 0; k <= n; ++k) {
      const Eigen::Vector3d p = n == 0 ? a : Eigen::Vector3d(a + (b - a) * (double(k) / n));
      if (!area_.containsXY(p.head<2>())) return false;
    }
  }
  return clearance_.segmentClear(a, b, clearance_m_, step_m_);
}

PathResult PathPlanner::plan(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
  PathResult result;
  if (!(bounds_.max_m.array() > bounds_.min_m.array()).all()) {
    result.reason = "the planning bounds " + formatValue(bounds_.min_m) + " .. " +
                    formatValue(bounds_.max_m) + " leave no room inside the flight band";
    return result;
  }
  if (std::string p = pointProblem(from); !p.empty()) {
    if (const std::optional<Eigen::Vector3d> out = escapePoint(from)) {
      PathResult rest = plan(*out, to);
      if (rest.reachable) rest.path.points_m.insert(rest.path.points_m.begin(), from);
      return rest;
    }
    result.reason = "start " + describe(from) + " is not a valid position: " + p;
    return result;
  }
  if (std::string p = pointProblem(to); !p.empty()) {
    result.reason = "target " + describe(to) + " is not a valid position: " + p;
    return result;
  }
  if (segmentValid(from, to)) {
    result.reachable = true;
    result.path.points_m = {from, to};
    return result;
  }
  result.planned = true;

  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  for (int a = 0; a < 3; ++a) {
    bounds.setLow(a, bounds_.min_m[a]);
    bounds.setHigh(a, bounds_.max_m[a]);
  }
  space->setBounds(bounds);
  // The query in units of the check step, so that a map scaled by a power of two is planned alike.
  const std::uint_fast32_t sampler_seed = nonZero32(hashQuery(seed_, from / step_m_, to / step_m_));
  space->setStateSamplerAllocator([sampler_seed](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSampler>(s, sampler_seed);
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(
      [this](const ob::State* s) { return pointProblem(toVector(s)).empty(); });
  si->setMotionValidator(std::make_shared<SegmentValidator>(si, *this));
  si->setup();

  ob::ScopedState<ob::RealVectorStateSpace> start(space), goal(space);
  for (int a = 0; a < 3; ++a) {
    start[a] = from[a];
    goal[a] = to[a];
  }
  auto problem = std::make_shared<ob::ProblemDefinition>(si);
  problem->setStartAndGoalStates(start, goal);
  ob::PlannerPtr planner;
  if (options_.planner == "rrt_star")
    planner = std::make_shared<Seeded<og::RRTstar>>(si, sampler_seed);
  else
    planner = std::make_shared<Seeded<og::RRTConnect>>(si, sampler_seed);
  planner->setProblemDefinition(problem);
  planner->setup();
  // The search ends after max_iterations, whatever the machine's speed: that keeps runs
  // repeatable. The wall-clock cap only guards against a pathological map.
  ob::IterationTerminationCondition iterations(static_cast<unsigned>(options_.max_iterations));
  const ob::PlannerStatus status = planner->solve(ob::plannerOrTerminationCondition(
      iterations, ob::timedPlannerTerminationCondition(options_.time_cap_s)));
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    const bool capped = iterations.getTimesCalled() < static_cast<unsigned>(options_.max_iterations);
    result.reason = "the straight segment " + describe(from) + " -> " + describe(to) + " is blocked and " +
                    options_.planner + " found no path in " +
                    (capped ? formatValue(options_.time_cap_s) + " s (paths.time_cap_s)"
                            : std::to_string(options_.max_iterations) + " iterations (paths.max_iterations)");
    return result;
  }
  std::vector<Eigen::Vector3d> raw;
  for (const ob::State* s : problem->getSolutionPath()->as<og::PathGeometric>()->getStates())
    raw.push_back(toVector(s));
  raw.front() = from;
  raw.back() = to;

  // Simplification: greedy shortcutting (from each kept point, jump to the farthest point it
  // sees). Deterministic, unlike OMPL's randomised simplifier; never longer than the raw path.
  std::vector<Eigen::Vector3d> points{raw.front()};
  if (options_.simplify) {
    std::size_t i = 0;
    while (i + 1 < raw.size()) {
      std::size_t j = raw.size() - 1;
      while (j > i + 1 && !segmentValid(raw[i], raw[j])) --j;
      points.push_back(raw[j]);
      i = j;
    }
  } else {
    points = raw;
  }

  // Dense re-verification of what we return (a finer step than the planner used).
  const double fine_step_m = 0.5 * step_m_;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const bool ok = pointProblem(points[k]).empty() &&
                    (k == 0 || clearance_.segmentClear(points[k - 1], points[k], clearance_m_,
                                                       fine_step_m)) &&
                    (k == 0 || segmentValid(points[k - 1], points[k]));
    if (!ok) {
      result.reason = "the path planned by " + options_.planner + " from " + describe(from) +
                      " to " + describe(to) + " failed its dense re-verification at leg " +
                      std::to_string(k);
      return result;
    }
  }
  result.reachable = true;
  result.path.points_m = std::move(points);
  return result;
}

}  // namespace vantage::geometry
