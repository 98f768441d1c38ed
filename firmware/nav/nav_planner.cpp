#include "firmware/nav/nav_planner.hpp"

#include <cmath>

namespace harmoni::nav {

const char* nav_status_name(NavStatus s) {
  switch (s) {
    case NavStatus::kNoMap:
      return "no map";
    case NavStatus::kNoGoal:
      return "no goal";
    case NavStatus::kPlanning:
      return "planning";
    case NavStatus::kFollowing:
      return "following";
    case NavStatus::kGoalReached:
      return "goal reached";
    case NavStatus::kGoalUnreachable:
      return "goal unreachable";
    case NavStatus::kNoTrajectory:
      return "no collision-free trajectory";
    case NavStatus::kOutsideMap:
      return "base or goal outside the map";
  }
  return "?";
}

const char* NavPlanner::configure(const NavConfig& cfg) {
  if (const char* e = check_config(cfg)) return e;
  cfg_ = cfg;
  const Footprint fp = Footprint::rectangle(cfg.footprint_length_m, cfg.footprint_width_m,
                                            cfg.footprint_center_offset_m());
  checker_.configure(fp, costmap_.geometry().resolution_m);
  costmap_.configure(cfg, fp.inscribed_m);
  dijkstra_.configure(cfg.neutral_cost, cfg.cost_factor);
  dwa_.configure(cfg, &checker_);
  return nullptr;
}

const char* NavPlanner::set_map(const OccupancyGrid& map) {
  if (const char* e = costmap_.set_static_map(map)) return e;
  checker_.configure(checker_.footprint(), map.geometry.resolution_m);
  has_map_ = true;
  job_ = Job::kCostmap;
  plan_valid_ = false;
  plan_requested_ = has_goal_;
  extract_pending_ = false;
  scan_pending_ = false;
  trajectory_.valid = false;
  path_.clear();
  status_ = has_goal_ ? NavStatus::kPlanning : NavStatus::kNoGoal;
  return nullptr;
}

void NavPlanner::on_scan(const LidarRanges& ranges_m, const Pose2& base_pose) {
  pending_scan_ = ranges_m;
  pending_scan_pose_ = base_pose;
  scan_pending_ = true;
}

void NavPlanner::set_pose(const Pose2& base_pose, double v_mps, double steer_rad) {
  pose_ = base_pose;
  v_mps_ = v_mps;
  steer_rad_ = steer_rad;
  pose_dirty_ = true;
}

void NavPlanner::set_goal(const Pose2& goal_base) {
  goal_ = goal_base;
  goal_center_ = checker_.center_world(goal_base);
  has_goal_ = true;
  plan_requested_ = true;
  plan_valid_ = false;
  trajectory_.valid = false;
  path_.clear();
  if (has_map_) status_ = NavStatus::kPlanning;
}

void NavPlanner::clear_goal() {
  has_goal_ = false;
  plan_requested_ = false;
  plan_valid_ = false;
  trajectory_.valid = false;
  path_.clear();
  if (has_map_) status_ = NavStatus::kNoGoal;
}

int NavPlanner::center_cell(const Pose2& pose) const {
  const GridGeometry& g = costmap_.geometry();
  const Point2 c = checker_.center_world(pose);
  int cx, cy;
  g.world_to_cell(c.x_m, c.y_m, cx, cy);
  return g.contains(cx, cy) ? g.index(cx, cy) : -1;
}

void NavPlanner::start_plan() {
  plan_requested_ = false;
  const GridGeometry& g = costmap_.geometry();
  int gx, gy;
  g.world_to_cell(goal_center_.x_m, goal_center_.y_m, gx, gy);
  const int start = center_cell(pose_);
  if (!g.contains(gx, gy) || start < 0) {
    status_ = NavStatus::kOutsideMap;
    trajectory_.valid = false;
    plan_valid_ = false;
    return;
  }
  // Keep searching a little beyond the start, so DWA endpoints behind or beside the base still
  // have a distance to the goal.
  const double reach_m =
      cfg_.max_speed_mps * cfg_.sim_time_s + checker_.footprint().circumscribed_m + 0.5;
  const float margin =
      static_cast<float>(reach_m / g.resolution_m * 1.5 * dijkstra_.cell_cost(kCostInscribed - 1));
  dijkstra_.start(costmap_, g.index(gx, gy), start, margin);
  job_ = Job::kPlan;
}

void NavPlanner::start_extract() {
  extract_pending_ = false;
  path_.clear();
  extract_start_ = center_cell(pose_);
  extract_cell_ = extract_start_;
  if (extract_cell_ < 0 ||
      (!dijkstra_.reached(extract_cell_) && dijkstra_.descend(extract_cell_) < 0)) {
    plan_requested_ = true;  // the base left the planned area
    return;
  }
  job_ = Job::kExtract;
}

// Walks the potential down from the base to the goal, recording the path; a cell that is no
// longer passable on the current costmap means a new obstacle blocks it: replan.
bool NavPlanner::extract_step(WorkBudget& budget) {
  const GridGeometry& g = costmap_.geometry();
  while (budget.has_work()) {
    budget.spend(4);
    const int cell = extract_cell_;
    if (cell != extract_start_ && costmap_.cost(cell) >= kCostInscribed) {
      plan_requested_ = true;
      return true;
    }
    if (!path_.full()) path_.push_back(g.cell_center(cell % g.width, cell / g.width));
    extract_cell_ = dijkstra_.descend(cell);
    if (extract_cell_ < 0) return true;
  }
  return false;
}

void NavPlanner::start_dwa(WorkBudget& budget) {
  pose_dirty_ = false;
  budget.spend(64);
  obstacle_near_ = checker_.obstacle_within(costmap_, pose_, cfg_.near_obstacle_m);
  if (!has_goal_ || !plan_valid_) return;
  const Point2 c = checker_.center_world(pose_);
  if (std::hypot(c.x_m - goal_center_.x_m, c.y_m - goal_center_.y_m) <= cfg_.goal_tolerance_m) {
    status_ = NavStatus::kGoalReached;
    trajectory_.valid = false;
    return;
  }
  int cell = center_cell(pose_);
  if (cell < 0) {
    status_ = NavStatus::kOutsideMap;
    trajectory_.valid = false;
    return;
  }
  if (!dijkstra_.reached(cell) && dijkstra_.descend(cell) < 0) {
    plan_requested_ = true;
    return;
  }
  const GridGeometry& g = costmap_.geometry();
  local_path_.clear();
  while (cell >= 0 && !local_path_.full()) {
    local_path_.push_back(g.cell_center(cell % g.width, cell / g.width));
    cell = dijkstra_.descend(cell);
  }
  budget.spend(static_cast<std::int64_t>(local_path_.size()) * 4);
  dwa_.start({pose_, v_mps_, steer_rad_}, costmap_, dijkstra_, local_path_);
  job_ = Job::kDwa;
}

// Picks the next job; returns false when there is nothing to do.
bool NavPlanner::start_next_job(WorkBudget& budget) {
  if (!has_map_) return false;
  if (plan_requested_ && has_goal_) {
    start_plan();
    return true;
  }
  plan_requested_ = false;
  if (extract_pending_) {
    if (!plan_valid_) {
      extract_pending_ = false;
      return true;
    }
    start_extract();
    return true;
  }
  const bool dwa_wanted = pose_dirty_;
  if (scan_pending_ && (dwa_since_scan_ || !dwa_wanted)) {
    scan_pending_ = false;
    dwa_since_scan_ = false;
    costmap_.start_scan(pending_scan_, pending_scan_pose_);
    job_ = Job::kCostmap;
    return true;
  }
  if (dwa_wanted) {
    start_dwa(budget);
    if (job_ != Job::kDwa) dwa_since_scan_ = true;
    return true;
  }
  return false;
}

std::int64_t NavPlanner::step_slice(std::int64_t work_units) {
  WorkBudget budget{work_units};
  while (budget.has_work()) {
    if (job_ == Job::kNone) {
      if (!start_next_job(budget)) break;  // nothing to do
      continue;
    }
    switch (job_) {
      case Job::kCostmap:
        if (costmap_.step(budget) || !costmap_.busy()) {
          job_ = Job::kNone;
          if (has_goal_ && plan_valid_) extract_pending_ = true;
          if (has_goal_ && !plan_valid_ && status_ != NavStatus::kPlanning) plan_requested_ = true;
          pose_dirty_ = true;  // the world changed: the trajectory must be re-checked
        }
        break;
      case Job::kPlan:
        if (dijkstra_.step(budget)) {
          job_ = Job::kNone;
          ++plans_;
          const int start = center_cell(pose_);
          if (start >= 0 && dijkstra_.reached(start)) {
            plan_valid_ = true;
            extract_pending_ = true;
            pose_dirty_ = true;
            if (status_ != NavStatus::kFollowing) status_ = NavStatus::kPlanning;
          } else {
            plan_valid_ = false;
            status_ = NavStatus::kGoalUnreachable;
            trajectory_.valid = false;
            path_.clear();
          }
        }
        break;
      case Job::kExtract:
        if (extract_step(budget)) job_ = Job::kNone;
        break;
      case Job::kDwa:
        if (dwa_.step(budget)) {
          job_ = Job::kNone;
          dwa_since_scan_ = true;
          trajectory_ = dwa_.result();
          status_ = trajectory_.valid ? NavStatus::kFollowing : NavStatus::kNoTrajectory;
        }
        break;
      case Job::kNone:
        break;
    }
  }
  return work_units - budget.remaining;
}

bool NavPlanner::idle() const {
  return job_ == Job::kNone && !scan_pending_ && !pose_dirty_ && !plan_requested_ &&
         !extract_pending_;
}

}  // namespace harmoni::nav
