#include "hal/common/init_frames.hpp"

namespace harmoni::hal {

std::string check_init_params(const std::vector<core::ParamAssignment>& values) {
  char why[256];
  for (const core::ParamAssignment& a : values) {
    const core::ParamResult r = core::ParamStore::check(a, false);
    if (!r.ok()) return core::format_param_result(r, why, sizeof why);
  }
  // The pair rules on what the whole set leaves, from the defaults (as at every start).
  const core::ParamStore defaults;
  const core::ParamResult r = defaults.check_together(values.data(), values.size());
  if (!r.ok()) return core::format_param_result(r, why, sizeof why);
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
  // The two parameters of a pair rule go in one batch: apart, the first could leave the pair out
  // of order for a frame and be refused although the whole set is consistent.
  for (std::size_t k = 0; k + 1 < changes.size(); ++k) {
    const core::ParamPairRule* rule = core::find_pair_rule(changes[k].id);
    if (rule == nullptr) continue;
    for (std::size_t m = k + 1; m < changes.size(); ++m) {
      if (core::find_pair_rule(changes[m].id) == rule) {
        const core::ParamAssignment partner = changes[m];
        changes.erase(changes.begin() + static_cast<std::ptrdiff_t>(m));
        changes.insert(changes.begin() + static_cast<std::ptrdiff_t>(k + 1), partner);
        ++k;
        break;
      }
    }
  }
  if (changed != nullptr) *changed = changes.size();
  std::size_t i = 0;
  std::uint32_t commit = commit_base;
  while (i < changes.size()) {
    in = app::CycleInput{};
    in.params.commit_id = ++commit;
    for (; i < changes.size() && !in.params.items.full(); ++i) {
      const bool pair_next =
          i + 1 < changes.size() && core::find_pair_rule(changes[i].id) != nullptr &&
          core::find_pair_rule(changes[i].id) == core::find_pair_rule(changes[i + 1].id);
      if (pair_next && in.params.items.size() + 2 > in.params.items.capacity()) break;
      in.params.items.push_back(changes[i]);
      if (pair_next) in.params.items.push_back(changes[++i]);
    }
    ctl.step(in, out);
    if (each) each(in, out);
    if (!out.param_ack.result.ok()) {
      return core::format_param_result(out.param_ack.result, why, sizeof why);
    }
  }
  return {};
}

}  // namespace harmoni::hal
