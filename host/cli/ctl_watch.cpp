// `harmoni ctl watch`: the target's mode changes, notifications, faults and base state, one line
// per change, until SIGINT/SIGTERM (exit 0) or until the link goes silent (exit 1). The target
// keeps its last events with sequence numbers; this polls "events since S" and reports the
// sequence numbers it never saw as missed.
#include "host/cli/ctl_watch.hpp"

#include <poll.h>

#include <cinttypes>
#include <csignal>
#include <cstdio>
#include <string>
#include <vector>

#include "firmware/app/cycle_io.hpp"
#include "firmware/base/base_supervisor.hpp"
#include "firmware/modes/mode_machine.hpp"
#include "host/cli/json_out.hpp"

namespace harmoni::cli {
namespace {

volatile std::sig_atomic_t g_watch_stop = 0;
void on_watch_signal(int) { g_watch_stop = 1; }

constexpr int kPollMs = 50;

const char* kind_name(hal::link::EventKind k) {
  switch (k) {
    case hal::link::EventKind::kMode:
      return "mode";
    case hal::link::EventKind::kNotification:
      return "notification";
    case hal::link::EventKind::kFaults:
      return "faults";
    case hal::link::EventKind::kBase:
      return "base";
  }
  return "event";
}

}  // namespace

std::string event_text(const hal::LinkEventView& e) {
  switch (e.kind) {
    case hal::link::EventKind::kMode:
      return modes::mode_name(static_cast<modes::Mode>(e.value));
    case hal::link::EventKind::kNotification: {
      const char* n = app::notification_name(static_cast<app::Notification>(e.value));
      return n != nullptr ? n : "notification " + std::to_string(e.value);
    }
    case hal::link::EventKind::kFaults: {
      char b[200];
      return app::format_fault_flags(static_cast<std::uint32_t>(e.value), b, sizeof b);
    }
    case hal::link::EventKind::kBase:
      return base::base_state_name(static_cast<base::BaseState>(e.value));
  }
  return "event " + std::to_string(e.value);
}

std::string event_line(const hal::LinkEventView& e) {
  char head[96];
  std::snprintf(head, sizeof head, "frame %" PRIu64 "  t %.3f s  %-12s ", e.frame,
                static_cast<double>(e.frame) / 1000.0, kind_name(e.kind));
  return head + event_text(e);
}

std::vector<WatchLine> watch_step(std::uint64_t& since, std::uint64_t latest,
                                  const std::vector<hal::LinkEventView>& events) {
  std::vector<WatchLine> lines;
  const auto missed = [&](std::uint64_t n) {
    lines.push_back(WatchLine{Json{{"missed", n}}, std::to_string(n) + " events missed"});
  };
  for (const auto& ev : events) {
    if (ev.seq <= since) continue;  // an answer to an earlier poll, seen already
    if (ev.seq > since + 1) missed(ev.seq - since - 1);
    lines.push_back(
        WatchLine{Json{{"frame", ev.frame}, {"kind", kind_name(ev.kind)}, {"text", event_text(ev)}},
                  event_line(ev)});
    since = ev.seq;
  }
  if (events.empty() && latest > since) {
    missed(latest - since);  // the target no longer keeps any of them
    since = latest;
  }
  return lines;
}

int ctl_watch(hal::HostLinkClient& client, bool json) {
  g_watch_stop = 0;
  struct sigaction sa {};
  sa.sa_handler = on_watch_signal;  // no SA_RESTART: a signal cuts the wait short
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  const auto say = [&](const Json& j, const std::string& text) {
    if (json) {
      print_json(j);  // one JSON object per line
    } else {
      std::printf("%s\n", text.c_str());
    }
    std::fflush(stdout);
  };
  // The state now, then only what changes.
  std::vector<hal::StatusEntry> st;
  std::string e = client.status(st);
  if (e.empty()) {
    std::string mode = "?", faults = "?", base = "?";
    std::uint64_t frame = 0;
    for (const auto& s : st) {
      if (s.name == "frame") frame = s.u;
      if (s.name == "mode.name") mode = s.text;
      if (s.name == "faults") faults = s.text;
      if (s.name == "base.state") base = s.text;
    }
    char b[64];
    std::snprintf(b, sizeof b, "frame %" PRIu64 "  t %.3f s  ", frame,
                  static_cast<double>(frame) / 1000.0);
    say({{"frame", frame}, {"mode", mode}, {"faults", faults}, {"base", base}},
        std::string(b) + "now: mode " + mode + ", faults " + faults + ", base " + base);
  }
  std::uint64_t since = ~std::uint64_t{0};
  std::vector<hal::LinkEventView> events;
  std::uint64_t latest = 0;
  if (e.empty()) e = client.events(since, latest, events);
  since = latest;
  while (e.empty() && g_watch_stop == 0) {
    (void)::poll(nullptr, 0, kPollMs);
    if (g_watch_stop != 0) break;
    e = client.events(since, latest, events);
    if (!e.empty()) break;
    for (const WatchLine& l : watch_step(since, latest, events)) say(l.json, l.text);
  }
  if (g_watch_stop != 0) return 0;
  std::fprintf(stderr, "harmoni ctl: watch: the link went silent: %s\n", e.c_str());
  return 1;
}

}  // namespace harmoni::cli
