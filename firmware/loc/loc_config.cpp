#include "firmware/loc/loc_config.hpp"

namespace harmoni::loc {

LocConfig loc_config_from_params(const core::ParamStore& p) {
  using core::ParamId;
  LocConfig c;
  c.particles = static_cast<int>(p.get_int(ParamId::kLocParticles));
  c.particles_per_slice = static_cast<int>(p.get_int(ParamId::kLocParticlesPerSlice));
  c.beam_stride = static_cast<int>(p.get_int(ParamId::kLocBeamStride));
  c.z_hit = p.get(ParamId::kLocZHit);
  c.z_rand = p.get(ParamId::kLocZRand);
  c.sigma_hit_m = p.get(ParamId::kLocSigmaHit);
  c.max_dist_m = p.get(ParamId::kLocMaxDist);
  c.range_min_m = p.get(ParamId::kNavLidarMinRange);
  c.range_max_m = p.get(ParamId::kNavLidarMaxRange);
  c.lidar_x_m = p.get(ParamId::kNavLidarX);
  c.lidar_y_m = p.get(ParamId::kNavLidarY);
  c.lidar_yaw_rad = p.get(ParamId::kNavLidarYaw);
  c.alpha1 = p.get(ParamId::kLocAlpha1);
  c.alpha2 = p.get(ParamId::kLocAlpha2);
  c.alpha3 = p.get(ParamId::kLocAlpha3);
  c.alpha4 = p.get(ParamId::kLocAlpha4);
  c.update_min_d_m = p.get(ParamId::kLocUpdateMinD);
  c.update_min_a_rad = p.get(ParamId::kLocUpdateMinA);
  c.init_sigma_xy_m = p.get(ParamId::kLocInitSigmaXy);
  c.init_sigma_yaw_rad = p.get(ParamId::kLocInitSigmaYaw);
  c.explained_dist_m = p.get(ParamId::kLocExplainedDist);
  c.lost_explained_fraction = p.get(ParamId::kLocLostFraction);
  c.recovered_explained_fraction = p.get(ParamId::kLocRecoveredFraction);
  c.lost_updates = static_cast<int>(p.get_int(ParamId::kLocLostUpdates));
  c.alpha_slow = p.get(ParamId::kLocAlphaSlow);
  c.alpha_fast = p.get(ParamId::kLocAlphaFast);
  c.recovery_radius_m = p.get(ParamId::kLocRecoveryRadius);
  c.seed = static_cast<std::uint64_t>(p.get_int(ParamId::kLocSeed));
  return c;
}

}  // namespace harmoni::loc
