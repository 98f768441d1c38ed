#pragma once
// A software pinhole renderer for the simulator's eye-in-hand camera (no OpenGL): a grey image
// of a floor, a plain background, axis-aligned boxes and the ArUco marker with its real texture
// (cv::aruco::drawMarker) on a white sticker at its true pose, then optics and sensor effects:
// defocus and motion blur, exposure gain with saturation, Gaussian noise, deterministic per seed.
// Distortion is not rendered (the simulated camera has none).
#include <cstdint>
#include <memory>
#include <vector>

#include "hal/vision/camera_model.hpp"

namespace harmoni::hal::vision {

struct RenderBox {
  double lo_m[3] = {0, 0, 0}, hi_m[3] = {0, 0, 0};  // world, axis-aligned
  double grey = 150;                                // 0..255 scene radiance of its top face
};

struct RenderScene {
  // The marker's centre and rotation in the world (row-major; columns: the marker's x (right),
  // y (up in the printed image) and z (out of its face)).
  double marker_p_m[3] = {0, 0, 0};
  double marker_R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  MarkerSpec marker;            // dictionary, the id printed, black square's side
  double sticker_size_m = 0.0;  // the white square around it (the object's face)
  std::vector<RenderBox> boxes;
  double floor_grey = 95, background_grey = 150;
};

struct RenderEffects {
  double exposure = 1.0;          // gain on the scene radiance (above 1 saturates the whites)
  double blur_sigma_px = 0.0;     // defocus, a Gaussian
  double motion_blur_px = 0.0;    // length of a straight smear
  double motion_angle_rad = 0.0;  // its direction in the image
  double noise_sigma = 0.0;       // grey levels
  std::uint64_t seed = 0;         // the noise's; the same seed gives the same image
};

class SceneRenderer {
 public:
  explicit SceneRenderer(const Intrinsics& cam);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // The camera at world pose (p, R: row-major, columns are the camera axes x right, y down,
  // z out of the lens). `out` gets width * height grey bytes, row-major.
  void render(const RenderScene& scene, const double cam_p_m[3], const double cam_R[9],
              const RenderEffects& fx, std::vector<std::uint8_t>& out);

  // Whether any part of the marker's sticker faces the camera inside the image (the simulator
  // skips frames where it does not: nothing in them can be the marker).
  bool marker_in_view(const RenderScene& scene, const double cam_p_m[3],
                      const double cam_R[9]) const;

 private:
  struct Impl;
  Intrinsics cam_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace harmoni::hal::vision
