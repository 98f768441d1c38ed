#pragma once
// `harmoni ctl watch` (host/cli/ctl_watch.cpp).
#include <cstdint>
#include <string>
#include <vector>

#include "hal/posix/host_link_client.hpp"
#include "host/cli/json_out.hpp"

namespace harmoni::cli {

// The change an event says, by name ("MANIP", "object graspable: ...", "LRA state lost", ...).
std::string event_text(const hal::LinkEventView& e);
// One line of watch output: "frame F  t T s  KIND  TEXT".
std::string event_line(const hal::LinkEventView& e);
// One line of output, as text and as JSON.
struct WatchLine {
  Json json;
  std::string text;
};
// The lines for one answer to "events since `since`" (its latest seq and events), "N events
// missed" for every gap in the sequence numbers; moves `since` on.
std::vector<WatchLine> watch_step(std::uint64_t& since, std::uint64_t latest,
                                  const std::vector<hal::LinkEventView>& events);
// Prints the state now, then every change until SIGINT/SIGTERM (0) or the link goes silent (1).
int ctl_watch(hal::HostLinkClient& client, bool json);

}  // namespace harmoni::cli
