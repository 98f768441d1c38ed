#include "hal/common/init_frames.hpp"

namespace harmoni::hal {

std::string check_init_params(const std::vector<core::ParamAssignment>& values) {
  char why[256];
  for (const core::ParamAssignment& a : values) {
    const core::ParamResult r = core::ParamStore::check(a, false);
    if (!r.ok()) return core::format_param_result(r, why, sizeof why);
  }
  return {};
}

std::string commit_init_params(app::Controller& ctl, app::CycleInput& in, app::CycleOutput& out,
                               const std::vector<core::ParamAssignment>& values,
                               std::uint32_t commit_base, const InitFrameFn& each,
                               std::size_t* changed) {
  if (std::string e = check_init_params(values); !e.empty()) return e;
  char why[256];
  std::vector<core::ParamAssignment> changes;
  for (int live = 0; live < 2; ++live) {
    for (const core::ParamAssignment& a : values) {
      const core::ParamDef* d = core::find_param(a.id);
      if (d->live == (live == 1) && a.value.value != ctl.params().value_at(core::param_index(a.id)))
        changes.push_back(a);
    }
  }
  if (changed != nullptr) *changed = changes.size();
  std::size_t i = 0;
  std::uint32_t commit = commit_base;
  while (i < changes.size()) {
    in = app::CycleInput{};
    in.params.commit_id = ++commit;
    for (; i < changes.size() && !in.params.items.full(); ++i)
      in.params.items.push_back(changes[i]);
    ctl.step(in, out);
    if (each) each(in, out);
    if (!out.param_ack.result.ok()) {
      return core::format_param_result(out.param_ack.result, why, sizeof why);
    }
  }
  return {};
}

}  // namespace harmoni::hal
