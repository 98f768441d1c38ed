// The particle filter's cost (loc task budget 150 us per frame): one weigh slice (50 particles:
// motion sample and 120 beams each), the resampling slice, and a whole update (latching the
// scan and every slice) at the default 500 particles.
#include <benchmark/benchmark.h>

#include <memory>

#include "firmware/loc/particle_filter.hpp"
#include "tests/loc/loc_world.hpp"

namespace {

using harmoni::loc::ParticleFilter;
using harmoni::nav::Pose2;

struct Setup {
  std::unique_ptr<ParticleFilter> pf = std::make_unique<ParticleFilter>();
  harmoni::nav::LidarRanges scan{};
  Pose2 at{2.0, 1.5, 0.3};
  Setup() {
    const auto map = harmoni::loc::test::room_map();
    (void)pf->configure(harmoni::loc::LocConfig{});
    (void)pf->set_map(*map);
    scan = harmoni::loc::test::scan_at(*map, {}, at);
  }
  void start_update() {
    pf->set_initial_pose(at);
    pf->on_odometry(0.5, 0.1, 0.1);  // some motion for the motion model to sample
    pf->on_scan(scan);
  }
};

// The first weigh slice of a fresh update (the set-up outside the timing).
void BM_LocWeighSlice(benchmark::State& state) {
  Setup s;
  for (auto _ : state) {
    state.PauseTiming();
    s.start_update();
    state.ResumeTiming();
    benchmark::DoNotOptimize(s.pf->step_slice());
  }
}
BENCHMARK(BM_LocWeighSlice);

// The last slice: normalise, estimate, lost check, low-variance resampling.
void BM_LocResampleSlice(benchmark::State& state) {
  Setup s;
  for (auto _ : state) {
    state.PauseTiming();
    s.start_update();
    const std::size_t weigh_slices = (s.pf->particle_count() + 49) / 50;
    for (std::size_t i = 0; i < weigh_slices; ++i) (void)s.pf->step_slice();
    state.ResumeTiming();
    benchmark::DoNotOptimize(s.pf->step_slice());
  }
}
BENCHMARK(BM_LocResampleSlice);

void BM_LocWholeUpdate(benchmark::State& state) {
  Setup s;
  for (auto _ : state) {
    state.PauseTiming();
    s.pf->set_initial_pose(s.at);
    s.pf->on_odometry(0.5, 0.1, 0.1);
    state.ResumeTiming();
    s.pf->on_scan(s.scan);
    while (s.pf->busy()) benchmark::DoNotOptimize(s.pf->step_slice());
  }
}
BENCHMARK(BM_LocWholeUpdate);

void BM_LocDistanceField(benchmark::State& state) {
  auto f = std::make_unique<harmoni::loc::DistanceField>();
  const auto map = harmoni::loc::test::room_map();
  for (auto _ : state) benchmark::DoNotOptimize(f->build(*map, 1.0));
}
BENCHMARK(BM_LocDistanceField);

}  // namespace

BENCHMARK_MAIN();
