// Detection time per frame (issue 14: median on one core, target <= 15 ms at 640x480), the
// simulator's render time, and an MJPG camera frame's decode to grey (libjpeg, as V4L2 capture
// does it; OpenCV's imdecode alongside for comparison), on rendered images of the marker at 0.4 m.
#include <benchmark/benchmark.h>

#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "hal/vision/jpeg_grey.hpp"
#include "hal/vision/marker_detector.hpp"
#include "hal/vision/scene_render.hpp"
#include "tests/vision/render_fixture.hpp"

namespace harmoni::hal::vision {
namespace {

RenderEffects effects() {
  RenderEffects fx;
  fx.noise_sigma = 2.0;
  fx.blur_sigma_px = 0.6;
  fx.seed = 1;
  return fx;
}

void BM_Detect(benchmark::State& st) {
  const Intrinsics cam =
      testing::camera(static_cast<int>(st.range(0)), static_cast<int>(st.range(1)));
  const testing::View v = testing::view(0.4, 0.3, testing::marker7(), 0.04);
  SceneRenderer r(cam);
  std::vector<std::uint8_t> px;
  r.render(v.scene, v.cam_p, v.cam_R, effects(), px);
  MarkerDetector d(cam, testing::marker7());
  const ImageView im{px.data(), px.size(), cam.width_px, cam.height_px, PixelFormat::kGrey8};
  for (auto _ : st) {
    MarkerPose p = d.detect(im, 0);
    benchmark::DoNotOptimize(p);
    if (p.status != DetectStatus::kDetected) st.SkipWithError("not detected");
  }
}
BENCHMARK(BM_Detect)->Args({640, 480})->Args({1280, 720})->Unit(benchmark::kMillisecond);

void BM_Render(benchmark::State& st) {
  const Intrinsics cam =
      testing::camera(static_cast<int>(st.range(0)), static_cast<int>(st.range(1)));
  const testing::View v = testing::view(0.4, 0.3, testing::marker7(), 0.04);
  SceneRenderer r(cam);
  std::vector<std::uint8_t> px;
  for (auto _ : st) {
    r.render(v.scene, v.cam_p, v.cam_R, effects(), px);
    benchmark::DoNotOptimize(px.data());
  }
}
BENCHMARK(BM_Render)->Args({640, 480})->Args({1280, 720})->Unit(benchmark::kMillisecond);

std::vector<std::uint8_t> jpeg_frame(const Intrinsics& cam) {
  const testing::View v = testing::view(0.4, 0.3, testing::marker7(), 0.04);
  SceneRenderer r(cam);
  std::vector<std::uint8_t> px;
  r.render(v.scene, v.cam_p, v.cam_R, effects(), px);
  std::vector<std::uint8_t> j;
  cv::imencode(".jpg", cv::Mat(cam.height_px, cam.width_px, CV_8U, px.data()), j,
               {cv::IMWRITE_JPEG_QUALITY, 90});
  return j;
}

void BM_DecodeMjpgLibjpeg(benchmark::State& st) {
  const Intrinsics cam =
      testing::camera(static_cast<int>(st.range(0)), static_cast<int>(st.range(1)));
  const std::vector<std::uint8_t> j = jpeg_frame(cam);
  std::vector<std::uint8_t> grey(static_cast<std::size_t>(cam.width_px * cam.height_px));
  for (auto _ : st) {
    const std::string e =
        decode_jpeg_grey(j.data(), j.size(), cam.width_px, cam.height_px, grey.data());
    if (!e.empty()) st.SkipWithError(e.c_str());
    benchmark::DoNotOptimize(grey.data());
  }
}
BENCHMARK(BM_DecodeMjpgLibjpeg)->Args({640, 480})->Args({1280, 720})->Unit(benchmark::kMillisecond);

void BM_DecodeMjpgImdecode(benchmark::State& st) {
  const Intrinsics cam =
      testing::camera(static_cast<int>(st.range(0)), static_cast<int>(st.range(1)));
  const std::vector<std::uint8_t> j = jpeg_frame(cam);
  for (auto _ : st) {
    cv::Mat g = cv::imdecode(j, cv::IMREAD_GRAYSCALE);
    benchmark::DoNotOptimize(g.data);
  }
}
BENCHMARK(BM_DecodeMjpgImdecode)
    ->Args({640, 480})
    ->Args({1280, 720})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace harmoni::hal::vision

BENCHMARK_MAIN();
