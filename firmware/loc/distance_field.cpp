#include "firmware/loc/distance_field.hpp"

#include <cmath>
#include <limits>

namespace harmoni::loc {
namespace {

constexpr double kFar = 1e20;  // "no obstacle on this line" in squared cells

}  // namespace

void DistanceField::transform_1d(int n) {
  // Felzenszwalb-Huttenlocher 2004, Algorithm DT(f): v holds the parabolas of the lower
  // envelope, z the boundaries between them (z[0] = -inf ends the back-tracking).
  auto at = [](auto& a, int i) -> auto& { return a[static_cast<std::size_t>(i)]; };
  auto intersect = [&](int q, int p) {
    const auto qd = static_cast<double>(q);
    const auto pd = static_cast<double>(p);
    return ((at(f_, q) + qd * qd) - (at(f_, p) + pd * pd)) / (2.0 * qd - 2.0 * pd);
  };
  int k = 0;
  at(v_, 0) = 0;
  at(z_, 0) = -std::numeric_limits<double>::infinity();
  at(z_, 1) = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    double s = intersect(q, at(v_, k));
    while (s <= at(z_, k)) {
      --k;
      s = intersect(q, at(v_, k));
    }
    ++k;
    at(v_, k) = q;
    at(z_, k) = s;
    at(z_, k + 1) = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    const auto qd = static_cast<double>(q);
    while (at(z_, k + 1) < qd) ++k;
    const int p = at(v_, k);
    const double dq = qd - static_cast<double>(p);
    at(d_, q) = dq * dq + at(f_, p);
  }
}

const char* DistanceField::build(const nav::OccupancyGrid& map, double max_dist_m) {
  ready_ = false;
  if (const char* e = nav::check_geometry(map.geometry)) return e;
  if (!(max_dist_m > 0.0)) return "the likelihood field's maximum distance must be positive";
  g_ = map.geometry;
  max_dist_m_ = max_dist_m;
  const int w = g_.width;
  const int h = g_.height;
  // Columns: squared distance (in cells) along y to the nearest occupied cell.
  for (int cx = 0; cx < w; ++cx) {
    for (int cy = 0; cy < h; ++cy) {
      const std::uint8_t o = map.at(cx, cy);
      occ_[static_cast<std::size_t>(g_.index(cx, cy))] = o;
      f_[static_cast<std::size_t>(cy)] = o == nav::kOccOccupied ? 0.0 : kFar;
    }
    transform_1d(h);
    for (int cy = 0; cy < h; ++cy) {
      const double d = d_[static_cast<std::size_t>(cy)];
      // Squared cell distances up to 2 * 400^2 are exact in a float; kFar stays huge.
      dist_m_[static_cast<std::size_t>(g_.index(cx, cy))] = static_cast<float>(d < kFar ? d : kFar);
    }
  }
  // Rows: combine along x, then to metres, clamped.
  for (int cy = 0; cy < h; ++cy) {
    for (int cx = 0; cx < w; ++cx) {
      f_[static_cast<std::size_t>(cx)] =
          static_cast<double>(dist_m_[static_cast<std::size_t>(g_.index(cx, cy))]);
    }
    transform_1d(w);
    for (int cx = 0; cx < w; ++cx) {
      const double d_m = std::sqrt(d_[static_cast<std::size_t>(cx)]) * g_.resolution_m;
      dist_m_[static_cast<std::size_t>(g_.index(cx, cy))] =
          static_cast<float>(d_m < max_dist_m ? d_m : max_dist_m);
    }
  }
  ready_ = true;
  return nullptr;
}

std::uint8_t DistanceField::occupancy_at(double x_m, double y_m) const {
  int cx = 0;
  int cy = 0;
  g_.world_to_cell(x_m, y_m, cx, cy);
  if (!ready_ || !g_.contains(cx, cy)) return nav::kOccUnknown;
  return occ_[static_cast<std::size_t>(g_.index(cx, cy))];
}

}  // namespace harmoni::loc
