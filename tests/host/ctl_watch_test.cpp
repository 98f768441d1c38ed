// `harmoni ctl watch`'s lines (host/cli/ctl_watch.cpp): names for every kind of change, and the
// gaps in the target's sequence numbers reported as missed events.
#include "host/cli/ctl_watch.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "firmware/app/cycle_io.hpp"
#include "firmware/base/base_supervisor.hpp"
#include "firmware/modes/mode_machine.hpp"

namespace harmoni::cli {
namespace {

using hal::LinkEventView;
using hal::link::EventKind;

LinkEventView ev(std::uint64_t seq, EventKind k, std::uint64_t value, std::uint64_t frame = 1500) {
  return {seq, frame, k, value};
}

std::vector<std::string> texts(const std::vector<WatchLine>& lines) {
  std::vector<std::string> t;
  for (const auto& l : lines) t.push_back(l.text);
  return t;
}

TEST(CtlWatch, EveryKindOfChangeIsNamedWithItsFrameAndTime) {
  std::uint64_t since = 0;
  const auto lines = watch_step(
      since, 4,
      {ev(1, EventKind::kMode, static_cast<std::uint64_t>(modes::Mode::Align)),
       ev(2, EventKind::kNotification, static_cast<std::uint64_t>(app::Notification::kModeAlign)),
       ev(3, EventKind::kFaults, app::kFaultFraStateLost),
       ev(4, EventKind::kBase, static_cast<std::uint64_t>(base::BaseState::kStopped))});
  EXPECT_EQ(since, 4u);
  EXPECT_EQ(texts(lines),
            (std::vector<std::string>{
                "frame 1500  t 1.500 s  mode         ALIGN",
                "frame 1500  t 1.500 s  notification object graspable: aligning the leader",
                "frame 1500  t 1.500 s  faults       FRA state lost",
                std::string("frame 1500  t 1.500 s  base         ") +
                    base::base_state_name(base::BaseState::kStopped)}));
  EXPECT_EQ(lines[0].json["kind"], "mode");
  EXPECT_EQ(lines[0].json["frame"], 1500);
}

TEST(CtlWatch, GapsInTheSequenceNumbersAreReportedAsMissedEvents) {
  std::uint64_t since = 10;
  // The target's history has moved past 11..14 (overrun), and 16 never reached it (ring full).
  auto lines = watch_step(since, 17, {ev(15, EventKind::kMode, 0), ev(17, EventKind::kMode, 1)});
  EXPECT_EQ(texts(lines).size(), 4u);
  EXPECT_EQ(lines[0].text, "4 events missed");
  EXPECT_EQ(lines[0].json["missed"], 4);
  EXPECT_EQ(lines[2].text, "1 events missed");
  EXPECT_EQ(since, 17u);
  // Nothing kept after `since` although the target counted on: all of them missed.
  lines = watch_step(since, 300, {});
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].text, "283 events missed");
  EXPECT_EQ(since, 300u);
  // Nothing new: no line.
  EXPECT_TRUE(watch_step(since, 300, {}).empty());
}

}  // namespace
}  // namespace harmoni::cli
