#pragma once
// A camera looking at one marker at a known pose, for the vision tests and benchmarks: the
// marker on a white sticker in front of a plain background above a floor.
#include <algorithm>
#include <cmath>
#include <vector>

#include "hal/vision/marker_detector.hpp"
#include "hal/vision/scene_render.hpp"

namespace harmoni::hal::vision::testing {

inline Intrinsics camera(int w, int h) {
  Intrinsics c;
  c.width_px = w;
  c.height_px = h;
  c.fx_px = c.fy_px = 920.0 * w / 1280.0;
  c.cx_px = w / 2.0;
  c.cy_px = h / 2.0;
  return c;
}

inline MarkerSpec marker7() { return MarkerSpec{0, 7, 0.03}; }  // DICT_4X4_50, id 7, 3 cm

// The camera at the world origin looking along world +x (camera z = world x, camera x = -world
// y, camera y = -world z); the marker `dist_m` ahead, its face turned by `yaw_rad` about world z
// towards the camera, then shifted by (dy, dz) in the image plane.
struct View {
  double cam_p[3] = {0, 0, 1.0};
  double cam_R[9] = {0, 0, 1, -1, 0, 0, 0, -1, 0};
  RenderScene scene;
};

inline View view(double dist_m, double yaw_rad, const MarkerSpec& printed, double sticker_m,
                 double dy_m = 0, double dz_m = 0, double roll_rad = 0.3) {
  View v;
  v.scene.marker = printed;
  v.scene.sticker_size_m = sticker_m;
  v.scene.marker_p_m[0] = dist_m;
  v.scene.marker_p_m[1] = dy_m;
  v.scene.marker_p_m[2] = 1.0 + dz_m;
  // Marker z (out of the face) towards the camera, turned by yaw; its x, y in the face plane,
  // rolled about z by roll.
  const double cy = std::cos(yaw_rad), sy = std::sin(yaw_rad);
  const double z[3] = {-cy, -sy, 0};
  const double x0[3] = {sy, -cy, 0}, y0[3] = {0, 0, 1};  // x0 = y0 x z
  const double cr = std::cos(roll_rad), sr = std::sin(roll_rad);
  double x[3], y[3];
  for (int i = 0; i < 3; ++i) {
    x[i] = cr * x0[i] + sr * y0[i];
    y[i] = -sr * x0[i] + cr * y0[i];
  }
  for (int r = 0; r < 3; ++r) {
    v.scene.marker_R[3 * r] = x[r];
    v.scene.marker_R[3 * r + 1] = y[r];
    v.scene.marker_R[3 * r + 2] = z[r];
  }
  return v;
}

// The marker's true pose in the camera frame: t = Rcᵀ (p - c), R = Rcᵀ Rm.
inline void truth(const View& v, double t[3], double R[9]) {
  const double* C = v.cam_R;
  const double* M = v.scene.marker_R;
  const double w[3] = {v.scene.marker_p_m[0] - v.cam_p[0], v.scene.marker_p_m[1] - v.cam_p[1],
                       v.scene.marker_p_m[2] - v.cam_p[2]};
  for (int i = 0; i < 3; ++i) {
    t[i] = C[i] * w[0] + C[3 + i] * w[1] + C[6 + i] * w[2];
    for (int j = 0; j < 3; ++j)
      R[3 * i + j] = C[i] * M[j] + C[3 + i] * M[3 + j] + C[6 + i] * M[6 + j];
  }
}

// The angle of Ra Rbᵀ (degrees).
inline double rotation_error_deg(const double Ra[9], const double Rb[9]) {
  double tr = 0;
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) tr += Ra[3 * i + k] * Rb[3 * i + k];
  }
  return std::acos(std::clamp((tr - 1) / 2, -1.0, 1.0)) * 180.0 / 3.14159265358979323846;
}

}  // namespace harmoni::hal::vision::testing
