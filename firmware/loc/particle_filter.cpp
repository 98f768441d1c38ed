#include "firmware/loc/particle_filter.hpp"

#include <cmath>

namespace harmoni::loc {
namespace {

constexpr double kPi = 3.14159265358979323846;

constexpr double kUnexplainedRandomFraction = 0.1;

double wrap(double a) { return std::remainder(a, 2.0 * kPi); }

// amcl's angle_diff: the smallest signed difference a - b.
double angle_diff(double a, double b) { return wrap(a - b); }

}  // namespace

const char* check_loc_config(const LocConfig& c) {
  if (c.particles < 1 || c.particles > static_cast<int>(kMaxParticles)) {
    return "loc.particles must lie between 1 and 1000";
  }
  if (c.particles_per_slice < 1) return "loc.particles_per_slice must be at least 1";
  if (c.beam_stride < 1 || c.beam_stride > static_cast<int>(nav::kLidarBeams)) {
    return "loc.beam_stride must lie between 1 and 360";
  }
  if (!(c.sigma_hit_m > 0.0) || !(c.max_dist_m > 0.0) || !(c.range_max_m > c.range_min_m)) {
    return "the likelihood field needs sigma_hit > 0, max_dist > 0 and range_max > range_min";
  }
  if (!(c.z_hit >= 0.0) || !(c.z_rand >= 0.0) || !(c.z_hit + c.z_rand > 0.0)) {
    return "loc.z_hit and loc.z_rand must be non-negative and not both zero";
  }
  return nullptr;
}

const char* ParticleFilter::configure(const LocConfig& c) {
  if (const char* e = check_loc_config(c)) return e;
  const bool reseed = n_ == 0 || c.seed != cfg_.seed;
  const auto n_new = static_cast<std::size_t>(c.particles);
  const bool resize = n_ != 0 && n_new != n_;
  const nav::Pose2 here = pose();
  cfg_ = c;  // max_dist reaches the distance field at the next set_map (it is not live)
  if (reseed) rng_.reseed(c.seed);
  n_ = n_new;
  // pz^3 per distance, amcl likelihood_field_model: z_hit * exp(-z^2 / (2 sigma^2)) + z_rand /
  // range_max, cubed ("ad-hoc weighting scheme" of amcl, summed over the beams).
  lut_per_m_ = static_cast<double>(kLikelihoodLutSize - 1) / cfg_.max_dist_m;
  for (std::size_t k = 0; k < kLikelihoodLutSize; ++k) {
    const double d = (static_cast<double>(k) + 0.5) / lut_per_m_;  // the bin's centre
    const double pz =
        cfg_.z_hit * std::exp(-(d * d) / (2.0 * cfg_.sigma_hit_m * cfg_.sigma_hit_m)) +
        cfg_.z_rand / cfg_.range_max_m;
    pz3_lut_[k] = pz * pz * pz;
  }
  if (resize && initialised_) set_initial_pose(here);
  return nullptr;
}

const char* ParticleFilter::set_map(const nav::OccupancyGrid& map) {
  if (n_ == 0) {
    if (const char* e = configure(cfg_)) return e;
  }
  phase_ = Phase::kIdle;
  return field_.build(map, cfg_.max_dist_m);
}

void ParticleFilter::set_initial_pose(const nav::Pose2& p) {
  if (n_ == 0) (void)configure(cfg_);
  const double w = 1.0 / static_cast<double>(n_);
  for (std::size_t i = 0; i < n_; ++i) {
    Particle& q = cur_[i];
    q.x_m = p.x_m + rng_.gaussian(cfg_.init_sigma_xy_m);
    q.y_m = p.y_m + rng_.gaussian(cfg_.init_sigma_xy_m);
    q.yaw_rad = wrap(p.yaw_rad + rng_.gaussian(cfg_.init_sigma_yaw_rad));
    q.w = w;
  }
  // The correction that puts the odometry frame's current pose at p.
  correction_.yaw_rad = wrap(p.yaw_rad - odom_.yaw_rad);
  corr_c_ = std::cos(correction_.yaw_rad);
  corr_s_ = std::sin(correction_.yaw_rad);
  correction_.x_m = p.x_m - (corr_c_ * odom_.x_m - corr_s_ * odom_.y_m);
  correction_.y_m = p.y_m - (corr_s_ * odom_.x_m + corr_c_ * odom_.y_m);
  odom_at_update_ = odom_;
  phase_ = Phase::kIdle;
  initialised_ = true;
  force_update_ = true;
  lost_ = false;
  low_updates_ = 0;
  explained_ = 1.0;
  w_slow_ = w_fast_ = 0.0;
}

void ParticleFilter::on_odometry(double v_x_mps, double v_yaw_radps, double dt_s) {
  if (!std::isfinite(v_x_mps) || !std::isfinite(v_yaw_radps)) return;
  // Bicycle model about the rear-axle midpoint (the yaw rate is v tan(delta_c) / L from the
  // reported steering), midpoint rule for the heading.
  const double yaw_mid = odom_.yaw_rad + 0.5 * v_yaw_radps * dt_s;
  odom_.x_m += v_x_mps * std::cos(yaw_mid) * dt_s;
  odom_.y_m += v_x_mps * std::sin(yaw_mid) * dt_s;
  odom_.yaw_rad = wrap(odom_.yaw_rad + v_yaw_radps * dt_s);
}

nav::Pose2 ParticleFilter::pose() const {
  if (!initialised_) return odom_;
  nav::Pose2 p;
  p.x_m = correction_.x_m + corr_c_ * odom_.x_m - corr_s_ * odom_.y_m;
  p.y_m = correction_.y_m + corr_s_ * odom_.x_m + corr_c_ * odom_.y_m;
  p.yaw_rad = wrap(correction_.yaw_rad + odom_.yaw_rad);
  return p;
}

void ParticleFilter::on_scan(const nav::LidarRanges& ranges_m) {
  if (!initialised_ || !field_.ready() || busy()) return;
  // The odometry since the last update, in the previous odometry pose's terms (PR Table 5.6).
  const double dx = odom_.x_m - odom_at_update_.x_m;
  const double dy = odom_.y_m - odom_at_update_.y_m;
  const double trans = std::sqrt(dx * dx + dy * dy);
  const double rot = angle_diff(odom_.yaw_rad, odom_at_update_.yaw_rad);
  // amcl: no update while the base stands (it would only sharpen the same scan). While lost
  // the filter keeps updating, so its random particles can find the pose with the base stopped.
  if (!force_update_ && low_updates_ == 0 && trans < cfg_.update_min_d_m &&
      std::fabs(rot) < cfg_.update_min_a_rad) {
    return;
  }
  beams_ = 0;
  const auto stride = static_cast<std::size_t>(cfg_.beam_stride);
  for (std::size_t i = 0; i < nav::kLidarBeams; i += stride) {
    const auto r = static_cast<double>(ranges_m[i]);
    // No return (0) and max-range readings carry no end point (amcl skips them too).
    if (!(r >= cfg_.range_min_m && r < cfg_.range_max_m)) continue;
    const double a = cfg_.lidar_yaw_rad + static_cast<double>(i) * kPi / 180.0;
    beam_x_m_[beams_] = cfg_.lidar_x_m + r * std::cos(a);
    beam_y_m_[beams_] = cfg_.lidar_y_m + r * std::sin(a);
    ++beams_;
  }
  if (beams_ == 0) return;
  // amcl: below 1 cm of travel the direction of motion is noise, rot1 = 0.
  d_rot1_ = trans < 0.01 ? 0.0 : angle_diff(std::atan2(dy, dx), odom_at_update_.yaw_rad);
  d_trans_ = trans;
  d_rot2_ = angle_diff(rot, d_rot1_);
  odom_at_scan_ = odom_;
  force_update_ = false;
  next_particle_ = 0;
  phase_ = Phase::kWeigh;
}

double ParticleFilter::beam_likelihood_sum(double x_m, double y_m, double c, double s) const {
  double p = 1.0;
  for (std::size_t b = 0; b < beams_; ++b) {
    const double ex = x_m + c * beam_x_m_[b] - s * beam_y_m_[b];
    const double ey = y_m + s * beam_x_m_[b] + c * beam_y_m_[b];
    const double d = field_.at_world(ex, ey);
    const auto k = static_cast<std::size_t>(d * lut_per_m_);  // bin k: [k, k + 1) / lut_per_m
    p += pz3_lut_[k < kLikelihoodLutSize ? k : kLikelihoodLutSize - 1];
  }
  return p;
}

int ParticleFilter::explained_beams(const nav::Pose2& p) const {
  const double c = std::cos(p.yaw_rad);
  const double s = std::sin(p.yaw_rad);
  int n = 0;
  for (std::size_t b = 0; b < beams_; ++b) {
    const double ex = p.x_m + c * beam_x_m_[b] - s * beam_y_m_[b];
    const double ey = p.y_m + s * beam_x_m_[b] + c * beam_y_m_[b];
    if (field_.at_world(ex, ey) <= cfg_.explained_dist_m) ++n;
  }
  return n;
}

void ParticleFilter::weigh(std::size_t i) {
  Particle& q = cur_[i];
  // PR Table 5.6 with amcl's reversing fix: rotation noise from the smaller of rot1 and
  // rot1 - pi, so driving backwards is not read as a half turn.
  const double r1n =
      std::fmin(std::fabs(angle_diff(d_rot1_, 0.0)), std::fabs(angle_diff(d_rot1_, kPi)));
  const double r2n =
      std::fmin(std::fabs(angle_diff(d_rot2_, 0.0)), std::fabs(angle_diff(d_rot2_, kPi)));
  const double t2 = d_trans_ * d_trans_;
  const double rot1 =
      d_rot1_ - rng_.gaussian(std::sqrt(cfg_.alpha1 * r1n * r1n + cfg_.alpha2 * t2));
  const double trans =
      d_trans_ - rng_.gaussian(std::sqrt(cfg_.alpha3 * t2 + cfg_.alpha4 * (r1n * r1n + r2n * r2n)));
  const double rot2 =
      d_rot2_ - rng_.gaussian(std::sqrt(cfg_.alpha1 * r2n * r2n + cfg_.alpha2 * t2));
  const double heading = q.yaw_rad + rot1;
  q.x_m += trans * std::cos(heading);
  q.y_m += trans * std::sin(heading);
  q.yaw_rad = wrap(q.yaw_rad + rot1 + rot2);
  const double c = std::cos(q.yaw_rad);
  const double s = std::sin(q.yaw_rad);
  cos_[i] = c;
  sin_[i] = s;
  // Likelihood field (PR Table 6.3) with amcl's combination: w = 1 + sum p^3.
  q.w = beam_likelihood_sum(q.x_m, q.y_m, c, s);
}

std::int64_t ParticleFilter::max_slice_work() const {
  const auto stride = static_cast<std::int64_t>(cfg_.beam_stride);
  const std::int64_t beams = (static_cast<std::int64_t>(nav::kLidarBeams) + stride - 1) / stride;
  const auto per = static_cast<std::int64_t>(cfg_.particles_per_slice);
  const auto n = static_cast<std::int64_t>(n_);
  const std::int64_t weigh = per * (1 + beams);
  const std::int64_t finish = 2 * n + beams;
  return weigh > finish ? weigh : finish;
}

std::int64_t ParticleFilter::step_slice() {
  if (phase_ == Phase::kWeigh) {
    const auto per = static_cast<std::size_t>(cfg_.particles_per_slice);
    const std::size_t end = next_particle_ + per < n_ ? next_particle_ + per : n_;
    const auto done = static_cast<std::int64_t>(end - next_particle_);
    for (std::size_t i = next_particle_; i < end; ++i) weigh(i);
    next_particle_ = end;
    if (next_particle_ == n_) phase_ = Phase::kResample;
    return done * (1 + static_cast<std::int64_t>(beams_));
  }
  if (phase_ == Phase::kResample) {
    finish_update();
    return 2 * static_cast<std::int64_t>(n_) + static_cast<std::int64_t>(beams_);
  }
  return 0;
}

nav::Pose2 ParticleFilter::random_near(const nav::Pose2& centre) {
  // Augmented MCL's random particle, drawn uniformly in a disc around the estimate on a free
  // cell (amcl draws over the whole free map; the lab's start pose bounds our search). A few
  // tries at most: fixed work.
  const double r = cfg_.recovery_radius_m;
  for (int attempt = 0; attempt < 4; ++attempt) {
    const double dx = rng_.uniform(-r, r);
    const double dy = rng_.uniform(-r, r);
    const double yaw = rng_.uniform(-kPi, kPi);
    if (dx * dx + dy * dy > r * r) continue;
    const nav::Pose2 p{centre.x_m + dx, centre.y_m + dy, yaw};
    if (field_.occupancy_at(p.x_m, p.y_m) == nav::kOccFree) return p;
  }
  return centre;
}

void ParticleFilter::finish_update() {
  double total = 0.0;
  for (std::size_t i = 0; i < n_; ++i) total += cur_[i].w;
  const double inv_n = 1.0 / static_cast<double>(n_);
  if (!(total > 0.0) || !std::isfinite(total)) {
    for (std::size_t i = 0; i < n_; ++i) cur_[i].w = inv_n;
    total = 1.0;
  }
  // PR Table 8.3: short- and long-term averages of the measurement likelihood.
  const double w_avg = total * inv_n;
  w_slow_ = w_slow_ == 0.0 ? w_avg : w_slow_ + cfg_.alpha_slow * (w_avg - w_slow_);
  w_fast_ = w_fast_ == 0.0 ? w_avg : w_fast_ + cfg_.alpha_fast * (w_avg - w_fast_);
  // The estimate: the weighted mean, the heading as the mean direction.
  double sx = 0.0, sy = 0.0, sc = 0.0, ss = 0.0;
  for (std::size_t i = 0; i < n_; ++i) {
    const double w = cur_[i].w / total;
    cur_[i].w = w;
    sx += w * cur_[i].x_m;
    sy += w * cur_[i].y_m;
    sc += w * cos_[i];
    ss += w * sin_[i];
  }
  const nav::Pose2 est{sx, sy, std::atan2(ss, sc)};
  explained_ = static_cast<double>(explained_beams(est)) / static_cast<double>(beams_);
  // Lost after lost_updates bad updates in a row; found again only above the higher
  // recovered fraction, so a half-fitting wrong pose does not end the search.
  const bool bad =
      explained_ < (lost_ ? cfg_.recovered_explained_fraction : cfg_.lost_explained_fraction);
  low_updates_ = bad ? low_updates_ + 1 : 0;
  if (low_updates_ >= cfg_.lost_updates) lost_ = true;
  if (!bad) lost_ = false;

  // map <- odom: the estimate at the scan's time against the odometry at the same time.
  correction_.yaw_rad = wrap(est.yaw_rad - odom_at_scan_.yaw_rad);
  corr_c_ = std::cos(correction_.yaw_rad);
  corr_s_ = std::sin(correction_.yaw_rad);
  correction_.x_m = est.x_m - (corr_c_ * odom_at_scan_.x_m - corr_s_ * odom_at_scan_.y_m);
  correction_.y_m = est.y_m - (corr_s_ * odom_at_scan_.x_m + corr_c_ * odom_at_scan_.y_m);

  // Low-variance resampling (PR Table 4.4), each draw replaced by a random particle with
  // probability max(0, 1 - w_fast / w_slow) (PR Table 8.3).
  // The averages only fall after a good start; a start that was wrong from the first scan
  // never shows a drop, so while the scans go unexplained a tenth of the draws are random too.
  double p_random = w_slow_ > 0.0 ? std::fmax(0.0, 1.0 - w_fast_ / w_slow_) : 0.0;
  if (low_updates_ > 0) p_random = std::fmax(p_random, kUnexplainedRandomFraction);
  const double r = rng_.uniform01() * inv_n;
  double c = cur_[0].w;
  std::size_t i = 0;
  for (std::size_t m = 0; m < n_; ++m) {
    const double u = r + static_cast<double>(m) * inv_n;
    while (u > c && i + 1 < n_) c += cur_[++i].w;
    if (p_random > 0.0 && rng_.uniform01() < p_random) {
      const nav::Pose2 q = random_near(est);
      next_[m] = Particle{q.x_m, q.y_m, q.yaw_rad, inv_n};
    } else {
      next_[m] = cur_[i];
      next_[m].w = inv_n;
    }
  }
  for (std::size_t m = 0; m < n_; ++m) cur_[m] = next_[m];
  odom_at_update_ = odom_at_scan_;
  phase_ = Phase::kIdle;
  ++updates_;
}

}  // namespace harmoni::loc
