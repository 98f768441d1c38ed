#pragma once
// The likelihood field's precomputation (Probabilistic Robotics §6.4; ROS amcl map_update_cspace):
// for every cell of the static map, the distance to the nearest occupied cell, clamped at
// max_dist_m. Computed once at init (set_map), fixed size, no heap. Unknown cells are not
// obstacles (as in amcl); a point outside the map reads max_dist_m.
#include <array>
#include <cstdint>

#include "firmware/nav/nav_types.hpp"

namespace harmoni::loc {

class DistanceField {
 public:
  // Exact Euclidean distance transform (Felzenszwalb and Huttenlocher, "Distance Transforms of
  // Sampled Functions", 2004: the lower envelope of parabolas, one pass per axis), on cell
  // centres. Returns nullptr, or a sentence when the geometry does not fit.
  const char* build(const nav::OccupancyGrid& map, double max_dist_m);

  bool ready() const { return ready_; }
  const nav::GridGeometry& geometry() const { return g_; }
  double max_dist_m() const { return max_dist_m_; }

  // Distance from the world point to the nearest occupied cell centre, at most max_dist_m.
  double at_world(double x_m, double y_m) const {
    int cx = 0;
    int cy = 0;
    g_.world_to_cell(x_m, y_m, cx, cy);
    if (!g_.contains(cx, cy)) return max_dist_m_;
    return static_cast<double>(dist_m_[static_cast<std::size_t>(g_.index(cx, cy))]);
  }
  // The map's occupancy at a world point (kOccUnknown outside it).
  std::uint8_t occupancy_at(double x_m, double y_m) const;

 private:
  // One 1-D squared-distance transform of f[0..n) into d[0..n).
  void transform_1d(int n);

  nav::GridGeometry g_;
  double max_dist_m_ = 0.0;
  bool ready_ = false;
  std::array<float, nav::kMaxCells> dist_m_{};
  std::array<std::uint8_t, nav::kMaxCells> occ_{};
  static constexpr int kMaxSide =
      nav::kMaxGridWidth > nav::kMaxGridHeight ? nav::kMaxGridWidth : nav::kMaxGridHeight;
  std::array<double, kMaxSide> f_{};
  std::array<double, kMaxSide> d_{};
  std::array<int, kMaxSide> v_{};
  std::array<double, kMaxSide + 1> z_{};
};

}  // namespace harmoni::loc
