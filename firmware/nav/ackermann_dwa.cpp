#include "firmware/nav/ackermann_dwa.hpp"

#include <algorithm>
#include <cmath>

namespace harmoni::nav {
namespace {

// n evenly spaced values from lo to hi inclusive (one if the range is empty).
int spread(double lo, double hi, int n, double* out) {
  if (!(hi > lo) || n == 1) {
    out[0] = n == 1 ? 0.5 * (lo + hi) : lo;
    return 1;
  }
  for (int i = 0; i < n; ++i) out[i] = lo + (hi - lo) * i / (n - 1);
  out[n - 1] = hi;
  return n;
}

constexpr double kStraight = 1e-9;

}  // namespace

void AckermannDwa::configure(const NavConfig& cfg, const FootprintChecker* checker) {
  cfg_ = cfg;
  checker_ = checker;
  steps_ = cfg.rollout_steps();
  max_kappa_ = 1.0 / cfg.min_turn_radius_m();
  result_ = Trajectory{};
}

DwaSample AckermannDwa::sample(int k) const {
  DwaSample s;
  s.v_mps = v_[k / n_steer_];
  s.steer_rad = steer_[k % n_steer_];
  s.curvature_1pm = std::clamp(std::tan(s.steer_rad) / cfg_.wheelbase_m, -max_kappa_, max_kappa_);
  return s;
}

void AckermannDwa::start(const DwaState& state, const Costmap& map, const GridDijkstra& plan,
                         const LocalPath& path) {
  state_ = state;
  map_ = &map;
  plan_ = &plan;
  path_ = path;
  const double w = cfg_.window_s;
  const double vmin = cfg_.min_speed_mps, vmax = cfg_.max_speed_mps;
  const double v_lo = std::clamp(state.v_mps - cfg_.accel_mps2 * w, vmin, vmax);
  const double v_hi = std::clamp(state.v_mps + cfg_.accel_mps2 * w, vmin, vmax);
  n_v_ = spread(v_lo, v_hi, cfg_.speed_samples, v_.data());
  // A car-like base has no turn on the spot: keep a standing-still sample when the window
  // reaches zero, so "stop" is always among the choices.
  if (v_lo <= 0.0 && v_hi >= 0.0) {
    int nearest = 0;
    for (int i = 1; i < n_v_; ++i)
      if (std::fabs(v_[i]) < std::fabs(v_[nearest])) nearest = i;
    v_[nearest] = 0.0;
  }
  const double dmax = cfg_.max_steer_rad();
  const double d_lo = std::clamp(state.steer_rad - cfg_.steer_rate_radps * w, -dmax, dmax);
  const double d_hi = std::clamp(state.steer_rad + cfg_.steer_rate_radps * w, -dmax, dmax);
  n_steer_ = spread(d_lo, d_hi, cfg_.steer_samples, steer_.data());
  next_ = 0;
  best_ = -1;
  best_cost_ = 0.0;
  stats_ = DwaStats{};
  stats_.samples = sample_count();
  running_ = true;
}

// Simulates sample k, scores it and keeps it if best. Returns the work done in units.
// The score does not depend on collisions (a colliding rollout is rejected whatever its score),
// so it is computed first, in a cheap pass that reads only the centre's cost. The full footprint
// checks, the expensive part, run only for a rollout that would become the best; ties still go
// to the first sample, so the winner is the one a check of every rollout would pick. A rollout
// that cannot win gets only the broad phase, to count it as collided when that alone says so.
std::int64_t AckermannDwa::rollout(int k) {
  const DwaSample smp = sample(k);
  const GridGeometry& g = map_->geometry();
  const double dt = cfg_.sim_dt_s;
  const double dth = smp.v_mps * smp.curvature_1pm * dt;
  // One step of an exact arc, in the frame of the pose it starts from.
  double bx, by;
  if (std::fabs(smp.curvature_1pm) > kStraight) {
    bx = std::sin(dth) / smp.curvature_1pm;
    by = (1.0 - std::cos(dth)) / smp.curvature_1pm;
  } else {
    bx = smp.v_mps * dt;
    by = 0.0;
  }
  const double cd = std::cos(dth), sd = std::sin(dth);
  const double x0 = state_.pose.x_m, y0 = state_.pose.y_m;
  const double c0 = std::cos(state_.pose.yaw_rad), s0 = std::sin(state_.pose.yaw_rad);
  const bool moving = smp.v_mps != 0.0;
  const int steps = moving ? steps_ : 0;
  // Pose j from pose j - 1: the same arithmetic in every pass.
  auto advance = [&](double& x, double& y, double& c, double& s) {
    x += c * bx - s * by;
    y += s * bx + c * by;
    const double c2 = c * cd - s * sd;
    s = s * cd + c * sd;
    c = c2;
  };
  double x = x0, y = y0, c = c0, s = s0;
  std::uint8_t max_cost = 0;
  for (int j = 0; j <= steps; ++j) {
    if (j > 0) advance(x, y, c, s);
    const Point2 ctr = checker_->center_world(x, y, c, s);
    max_cost = std::max(max_cost, map_->cost_at(ctr.x_m, ctr.y_m));
  }
  std::int64_t units = 2 * static_cast<std::int64_t>(steps + 1);
  const Point2 end = checker_->center_world(x, y, c, s);
  int ex, ey;
  g.world_to_cell(end.x_m, end.y_m, ex, ey);
  const bool reachable = g.contains(ex, ey) && plan_->reached(g.index(ex, ey));
  double cost = 0.0;
  if (reachable) {
    const double goal_m =
        static_cast<double>(plan_->potential(g.index(ex, ey))) * g.resolution_m / cfg_.neutral_cost;
    double path_d2 = path_.empty() ? 0.0 : 1e300;
    for (const Point2& p : path_) {
      const double dx = p.x_m - end.x_m, dy = p.y_m - end.y_m;
      path_d2 = std::min(path_d2, dx * dx + dy * dy);
    }
    units += static_cast<std::int64_t>(path_.size()) / 4;
    cost = cfg_.goal_distance_bias * goal_m + cfg_.path_distance_bias * std::sqrt(path_d2) +
           cfg_.occdist_scale * static_cast<double>(max_cost) +
           (cfg_.max_speed_mps > 0.0
                ? cfg_.speed_bias * (1.0 - std::fabs(smp.v_mps) / cfg_.max_speed_mps)
                : 0.0);
  }
  const bool can_win = reachable && (best_ < 0 || cost < best_cost_);
  x = x0, y = y0, c = c0, s = s0;
  if (!can_win) {
    for (int j = 0; j <= steps; ++j) {
      if (j > 0) advance(x, y, c, s);
      if ((j > 0 || !moving) && checker_->surely_collides(*map_, x, y, c, s)) {
        units += static_cast<std::int64_t>(j + 1);
        ++stats_.collided;
        return units;
      }
    }
    units += static_cast<std::int64_t>(steps + 1);
    if (reachable)
      ++stats_.outscored;
    else
      ++stats_.unreachable;
    return units;
  }
  const CollisionStats before = checker_->stats();
  bool hit = false;
  for (int j = 0; j <= steps; ++j) {
    if (j > 0) advance(x, y, c, s);
    if ((j > 0 || !moving) && checker_->collides(*map_, x, y, c, s)) {
      hit = true;
      break;
    }
  }
  const CollisionStats& after = checker_->stats();
  units += 8 * static_cast<std::int64_t>(after.narrow - before.narrow) +
           20 * static_cast<std::int64_t>(after.ccd_calls - before.ccd_calls);
  if (hit) {
    ++stats_.collided;
    return units;
  }
  ++stats_.valid;
  best_ = k;
  best_cost_ = cost;
  return units;
}

void AckermannDwa::publish() {
  ++cycles_;
  Trajectory& t = result_;
  t.cycle = cycles_;
  if (best_ < 0) {
    t.valid = false;
    t.count = 0;
    return;
  }
  const DwaSample smp = sample(best_);
  t.valid = true;
  t.v_mps = smp.v_mps;
  t.steer_rad = smp.steer_rad;
  t.curvature_1pm = smp.curvature_1pm;
  t.cost = best_cost_;
  t.dt_s = cfg_.output_dt_s;
  t.count = cfg_.output_poses();
  const Pose2 p0 = state_.pose;
  const double c0 = std::cos(p0.yaw_rad), s0 = std::sin(p0.yaw_rad);
  const double k = smp.curvature_1pm;
  for (int i = 0; i < t.count; ++i) {
    const double dist = smp.v_mps * t.dt_s * i;
    const double th = k * dist;
    double bx, by;
    if (std::fabs(k) > kStraight) {
      bx = std::sin(th) / k;
      by = (1.0 - std::cos(th)) / k;
    } else {
      bx = dist;
      by = 0.0;
    }
    t.poses[i] = {p0.x_m + c0 * bx - s0 * by, p0.y_m + s0 * bx + c0 * by, p0.yaw_rad + th};
  }
}

bool AckermannDwa::step(WorkBudget& budget) {
  if (!running_) return false;
  while (budget.has_work() && next_ < sample_count()) {
    budget.spend(rollout(next_));
    ++next_;
  }
  if (next_ < sample_count() || !budget.has_work()) return false;
  budget.spend(cfg_.output_poses());
  publish();
  running_ = false;
  return true;
}

}  // namespace harmoni::nav
