#pragma once
// The particle filter's configuration from the parameter table (the loc.* section, and the
// lidar's mount and ranges from nav.lidar.*).
#include "firmware/core/params.hpp"
#include "firmware/loc/particle_filter.hpp"

namespace harmoni::loc {

LocConfig loc_config_from_params(const core::ParamStore& p);

}  // namespace harmoni::loc
