#pragma once
// Parameter values applied before the loop (the robot description's geometry, a persisted
// parameter file) go through the firmware's own commit path as init frames: each is checked by
// the firmware's rules first, then the ones that differ from the controller's values are
// committed in batches, non-live parameters first (nothing can have moved yet). The caller sees
// every init frame, so a run records and logs them and its trace replays them.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "firmware/app/controller.hpp"
#include "firmware/core/params.hpp"

namespace harmoni::hal {

using InitFrameFn = std::function<void(const app::CycleInput&, const app::CycleOutput&)>;

// The firmware's own check of every value (type, finite, range), before anything is committed
// or any output opened. Returns "" or the reason for the first refused one.
std::string check_init_params(const std::vector<core::ParamAssignment>& values);

// Returns "" or the firmware's reason for refusing a value (nothing is committed when a check
// fails; batches before a refused one stay applied, as the firmware applies each atomically).
// Commit ids count up from commit_base + 1; `changed` receives how many values differed.
std::string commit_init_params(app::Controller& ctl, app::CycleInput& in, app::CycleOutput& out,
                               const std::vector<core::ParamAssignment>& values,
                               std::uint32_t commit_base, const InitFrameFn& each,
                               std::size_t* changed = nullptr);

}  // namespace harmoni::hal
