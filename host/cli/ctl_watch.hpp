#pragma once
// `harmoni ctl watch` (host/cli/ctl_watch.cpp).
#include <string>

#include "hal/posix/host_link_client.hpp"

namespace harmoni::cli {

// The change an event says, by name ("MANIP", "object graspable: ...", "LRA state lost", ...).
std::string event_text(const hal::LinkEventView& e);
// One line of watch output: "frame F  t T s  KIND  TEXT".
std::string event_line(const hal::LinkEventView& e);
// Prints the state now, then every change until SIGINT/SIGTERM (0) or the link goes silent (1).
int ctl_watch(hal::HostLinkClient& client, bool json);

}  // namespace harmoni::cli
