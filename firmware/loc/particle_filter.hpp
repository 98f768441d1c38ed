#pragma once
// Localisation in the known map: a particle filter as ROS amcl runs it (Probabilistic Robotics,
// Thrun, Burgard and Fox 2005, ch. 4.3 and 8.3; amcl's pf/ and amcl_laser / amcl_odom).
//   - motion: the odometry model (PR Table 5.6, sample_motion_model_odometry; amcl "diff"),
//     driven by the Hunter's reported speed and steering through the bicycle model;
//   - sensor: the likelihood field (PR Table 6.3) against the planner's static map, with amcl's
//     mixture z_hit * exp(-d^2 / 2 sigma_hit^2) + z_rand / range_max and its combination
//     w *= 1 + sum(p^3) over the beams; the distance field is clamped at max_dist, so a beam
//     that lands far from every map cell (an unknown obstacle) only earns the z_rand floor and
//     counts as unexplained, not as error;
//   - low-variance resampling (PR Table 4.4) with augmented-MCL random particles (PR Table 8.3,
//     amcl recovery_alpha_slow/fast), drawn around the estimate;
//   - the estimate enters as amcl's map->odom correction: the pose at the scan's time composed
//     with the odometry since, so an update finishing frames later is still exact.
// The work is cut into fixed slices (particles_per_slice particles x the used beams, or the one
// resampling slice), one slice per frame. Fixed arrays, no heap, no clocks, own seeded RNG.
#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/loc/distance_field.hpp"
#include "firmware/loc/loc_rng.hpp"
#include "firmware/nav/nav_types.hpp"

namespace harmoni::loc {

inline constexpr std::size_t kMaxParticles = 1000;
inline constexpr std::size_t kLikelihoodLutSize = 1024;

struct LocConfig {
  int particles = 500;
  int particles_per_slice = 50;
  int beam_stride = 3;        // every 3rd of the 360 beams (amcl: laser_max_beams)
  double z_hit = 0.95;        // amcl laser_z_hit
  double z_rand = 0.05;       // amcl laser_z_rand
  double sigma_hit_m = 0.05;  // amcl laser_sigma_hit (0.2 there; our lidar is better)
  double max_dist_m = 1.0;    // amcl laser_likelihood_max_dist
  double range_min_m = 0.12;  // the lidar's (nav.lidar.*)
  double range_max_m = 10.0;
  double lidar_x_m = 0.25;
  double lidar_y_m = 0.0;
  double lidar_yaw_rad = 0.0;
  // PR Table 5.6 alpha1..4 (amcl odom_alpha1..4): rotation noise from rotation and from
  // translation, translation noise from translation and from rotation (variance coefficients).
  double alpha1 = 0.05;
  double alpha2 = 0.01;
  double alpha3 = 0.01;
  double alpha4 = 0.01;
  double update_min_d_m = 0.05;    // amcl update_min_d
  double update_min_a_rad = 0.05;  // amcl update_min_a
  double init_sigma_xy_m = 0.05;   // amcl initial_cov_xx/yy (as a standard deviation)
  double init_sigma_yaw_rad = 0.03;
  double explained_dist_m = 0.15;  // a beam within this of a map cell is explained by the map
  double lost_explained_fraction = 0.5;
  double recovered_explained_fraction = 0.8;  // hysteresis: a lost filter needs this much
  int lost_updates = 10;                      // that many updates in a row below the fraction: lost
  double alpha_slow = 0.001;                  // amcl recovery_alpha_slow
  double alpha_fast = 0.1;                    // amcl recovery_alpha_fast
  double recovery_radius_m = 1.5;
  std::uint64_t seed = 1;
};

// nullptr when usable, else a sentence naming the bad value.
const char* check_loc_config(const LocConfig& c);

struct Particle {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  double w = 0.0;
};

class ParticleFilter {
 public:
  static constexpr std::size_t kMaxBeams = nav::kLidarBeams;

  // Configure before set_map. Returns nullptr or what was refused (nothing changes then).
  const char* configure(const LocConfig& c);
  // The static map: the distance field is computed here, once (init time).
  const char* set_map(const nav::OccupancyGrid& map);
  bool has_map() const { return field_.ready(); }

  // The initial pose (as a lab gives it, or amcl's /initialpose): particles drawn around it;
  // the next scan updates even without motion. Cancels an update in progress.
  void set_initial_pose(const nav::Pose2& p);
  bool initialised() const { return initialised_; }

  // Every frame: the base's measured speed and yaw rate (bicycle model), integrated for dt.
  void on_odometry(double v_x_mps, double v_yaw_radps, double dt_s);
  // A new scan: latched when no update is running and the base moved enough since the last one.
  void on_scan(const nav::LidarRanges& ranges_m);
  // One slice of the update in progress, if any. Returns the beam evaluations and particle
  // operations it did (its fixed work).
  std::int64_t step_slice();

  bool busy() const { return phase_ != Phase::kIdle; }
  nav::Pose2 pose() const;  // the estimate now: correction composed with the odometry
  const nav::Pose2& odom_pose() const { return odom_; }
  bool lost() const { return lost_; }
  double explained_fraction() const { return explained_; }
  std::uint32_t updates() const { return updates_; }
  std::size_t particle_count() const { return n_; }
  const Particle& particle(std::size_t i) const { return cur_[i]; }
  const LocConfig& config() const { return cfg_; }
  // The largest work any slice may do with this configuration.
  std::int64_t max_slice_work() const;

 private:
  enum class Phase : std::uint8_t { kIdle, kWeigh, kResample };

  double beam_likelihood_sum(double x_m, double y_m, double c, double s) const;
  int explained_beams(const nav::Pose2& p) const;
  void weigh(std::size_t i);
  void finish_update();
  nav::Pose2 random_near(const nav::Pose2& centre);

  LocConfig cfg_;
  DistanceField field_;
  LocRng rng_;
  std::array<double, kLikelihoodLutSize> pz3_lut_{};  // (z_hit e^(-d^2/2s^2) + z_rand/zmax)^3
  double lut_per_m_ = 0.0;
  std::array<Particle, kMaxParticles> cur_{};
  std::array<Particle, kMaxParticles> next_{};
  std::array<double, kMaxParticles> cos_{};
  std::array<double, kMaxParticles> sin_{};
  std::size_t n_ = 0;

  // The latched scan: beam end points in the base frame.
  std::array<double, kMaxBeams> beam_x_m_{};
  std::array<double, kMaxBeams> beam_y_m_{};
  std::size_t beams_ = 0;

  nav::Pose2 odom_{};            // dead reckoning in the odometry frame
  nav::Pose2 odom_at_update_{};  // odometry at the last update's scan
  nav::Pose2 odom_at_scan_{};    // odometry at the latched scan
  nav::Pose2 correction_{};      // map <- odom (amcl's map->odom transform)
  double corr_c_ = 1.0;
  double corr_s_ = 0.0;
  double d_rot1_ = 0.0, d_trans_ = 0.0, d_rot2_ = 0.0;  // PR Table 5.6, latched per update

  Phase phase_ = Phase::kIdle;
  std::size_t next_particle_ = 0;
  bool initialised_ = false;
  bool force_update_ = false;
  bool lost_ = false;
  int low_updates_ = 0;
  double explained_ = 1.0;
  double w_slow_ = 0.0;
  double w_fast_ = 0.0;
  std::uint32_t updates_ = 0;
};

}  // namespace harmoni::loc
