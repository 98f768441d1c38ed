#include "firmware/arm/drop_sequence.hpp"

namespace harmoni::arm {

void DropSequence::start(const JointVector& q_fra_rad, const DropConfig& cfg) {
  traj_.plan(q_fra_rad, cfg.q_bin_rad, cfg.limits);
  frame_ = 0;
  open_frames_ = 0;
  phase_ = Phase::kToBin;
}

bool DropSequence::step(const DropConfig& cfg, JointVector& q_d_rad, JointVector& dq_d_radps) {
  traj_.sample(frame_, q_d_rad, dq_d_radps);  // after its end: the end, at rest
  ++frame_;
  switch (phase_) {
    case Phase::kToBin:
      if (traj_.done(frame_)) {
        phase_ = Phase::kOpen;
        open_frames_ = 0;
        return true;  // release over the bin
      }
      break;
    case Phase::kOpen:
      if (++open_frames_ >= cfg.open_frames) {
        traj_.plan(traj_.target(), cfg.q_carry_rad, cfg.limits);
        frame_ = 0;
        phase_ = Phase::kToCarry;
      }
      break;
    case Phase::kToCarry:
      if (traj_.done(frame_)) phase_ = Phase::kDone;
      break;
    case Phase::kDone:
      break;
  }
  return false;
}

}  // namespace harmoni::arm
