// The README's accuracy table (issue 14): position and orientation error of the detector's pose
// against the rendered ground truth over distance and view angle, at 640x480 and 1280x720, for
// the robot's marker (DICT_4X4_50, 3 cm on a 4 cm sticker), 8 noise seeds per cell.
//   build/release/bin/vision_accuracy
#include <cmath>
#include <cstdio>
#include <vector>

#include "tests/vision/render_fixture.hpp"

using namespace harmoni::hal::vision;

int main() {
  const double dists[] = {0.2, 0.3, 0.45, 0.7, 1.0, 1.5};
  const double angles[] = {0, 30, 45, 60};
  constexpr int kSeeds = 8;
  for (const auto& size : {std::pair<int, int>{640, 480}, std::pair<int, int>{1280, 720}}) {
    const Intrinsics cam = testing::camera(size.first, size.second);
    SceneRenderer r(cam);
    MarkerDetector d(cam, testing::marker7());
    std::printf(
        "\n%dx%d (f = %.0f px): position error mm / orientation error deg (mean over "
        "detections), detected/%d\n",
        size.first, size.second, cam.fx_px, kSeeds);
    std::printf("| distance |");
    for (double a : angles) std::printf(" %2.0f deg |", a);
    std::printf("\n|---|");
    for (std::size_t i = 0; i < sizeof angles / sizeof angles[0]; ++i) std::printf("---|");
    std::printf("\n");
    for (double dist : dists) {
      std::printf("| %.2f m |", dist);
      for (double a : angles) {
        double pe = 0, oe = 0;
        int n = 0;
        for (int s = 0; s < kSeeds; ++s) {
          const testing::View v =
              testing::view(dist, a * M_PI / 180, testing::marker7(), 0.04, 0.01 * s, 0.0);
          RenderEffects fx;
          fx.noise_sigma = 2.0;
          fx.blur_sigma_px = 0.6;
          fx.seed = static_cast<std::uint64_t>(s) + 1;
          std::vector<std::uint8_t> px;
          r.render(v.scene, v.cam_p, v.cam_R, fx, px);
          const MarkerPose p = d.detect(
              ImageView{px.data(), px.size(), cam.width_px, cam.height_px, PixelFormat::kGrey8}, 0);
          if (p.status != DetectStatus::kDetected) continue;
          double t[3], R[9];
          testing::truth(v, t, R);
          pe += std::hypot(p.t_m[0] - t[0], p.t_m[1] - t[1], p.t_m[2] - t[2]);
          oe += testing::rotation_error_deg(p.R, R);
          ++n;
        }
        if (n == 0) {
          std::printf(" - (0/%d) |", kSeeds);
        } else {
          std::printf(" %.1f / %.1f (%d/%d) |", 1000 * pe / n, oe / n, n, kSeeds);
        }
      }
      std::printf("\n");
    }
  }
  return 0;
}
