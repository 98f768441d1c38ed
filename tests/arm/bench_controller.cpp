// Issue 4's budget: one full control step for both arms (FK, Jacobians, projector, laws,
// shaping; the executive, base supervisor and log record included) at most 5 µs median.
#include <benchmark/benchmark.h>

#include <memory>

#include "firmware/app/controller.hpp"
#include "firmware/modes/poses.hpp"

namespace {

using harmoni::app::Controller;
using harmoni::app::CycleInput;
using harmoni::app::CycleOutput;

void prepare(CycleInput& in) {
  in.lra.fresh = in.fra.fresh = true;
  in.lra.q_rad = harmoni::modes::kLraHome_rad;
  in.fra.q_rad = harmoni::modes::kFraCarry_rad;
  in.lra.q_rad[1] += 0.3;  // pushed forward out of VB_i: eq. 7 commands the base
  in.lra.q_rad[3] += 0.3;
  in.lra.q_rad[0] += 0.1;  // and turned: eq. 8
  in.lra.dq_radps[2] = 0.05;
}

void BM_ControllerStepNavigation(benchmark::State& state) {
  auto ctl = std::make_unique<Controller>();
  auto in = std::make_unique<CycleInput>();
  auto out = std::make_unique<CycleOutput>();
  prepare(*in);
  for (auto _ : state) {
    ctl->step(*in, *out);
    benchmark::DoNotOptimize(out->tau_lra_Nm[0]);
  }
}
BENCHMARK(BM_ControllerStepNavigation);

void BM_ControllerStepManipulation(benchmark::State& state) {
  auto ctl = std::make_unique<Controller>();
  auto in = std::make_unique<CycleInput>();
  auto out = std::make_unique<CycleOutput>();
  prepare(*in);
  in->force_mode = 2;    // maintenance switch: ALIGN, then MANIP (φ = 1) once the leader is at
  ctl->step(*in, *out);  // the follower's joints and still
  in->force_mode = 0;
  in->lra.q_rad = in->fra.q_rad;
  in->lra.dq_radps = {};
  ctl->step(*in, *out);
  if (ctl->mode() != harmoni::modes::Mode::Manip)
    state.SkipWithError("the switch did not reach MANIP");
  for (auto _ : state) {
    ctl->step(*in, *out);
    benchmark::DoNotOptimize(out->tau_fra_Nm[0]);
  }
}
BENCHMARK(BM_ControllerStepManipulation);

}  // namespace

BENCHMARK_MAIN();
