// End to end on loopback: a running target with the host link, driven by `harmoni ctl` and by
// the client class directly (for replays and load). Every test runs against both targets: the
// simulator (`harmoni sim --link`, paced at real time: the paper's task with MuJoCo, the Hunter
// emulator and the operator model) and harmoni-fw --synthetic. Each test starts its own target
// on a free port and stops it with SIGTERM.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "firmware/core/crc32.hpp"
#include "firmware/core/params.hpp"
#include "hal/posix/host_link_client.hpp"
#include "hal/posix/host_link_key.hpp"
#include "hal/posix/param_file.hpp"
#include "tests/host/e2e_util.hpp"

namespace harmoni::e2e {
namespace {

const core::ParamDef& pick(bool live, int skip = 0) {
  // Prefer the base limits (no synthetic commit touches them), else any tunable one.
  for (const char* n : {"base.max_accel", "base.max_decel"}) {
    const core::ParamDef* d = core::find_param(n);
    if (live && d != nullptr && skip-- == 0) return *d;
  }
  for (const auto& d : core::kParamTable) {
    if (d.live == live && d.type == core::ParamType::Float && d.max > d.def && d.min < d.def &&
        skip-- <= 0) {
      return d;
    }
  }
  return core::kParamTable[0];
}

std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.6g", v);
  std::string s = b;
  if (s.find('.') == std::string::npos && s.find('e') == std::string::npos) s += ".0";
  return s;
}

double between(const core::ParamDef& d, double f) { return d.def + (d.max - d.def) * f; }

class HostLinkE2E : public ::testing::TestWithParam<TargetKind> {
 protected:
  void SetUp() override {
    dir_ = temp_dir();
    key_ = dir_ + "/link.key";
    if (read_text(key_).empty()) write_text(key_, std::string(64, 'c') + "\n");
    // As keygen leaves it: a key others can read loads with a warning on stderr.
    ::chmod(key_.c_str(), 0600);
    ASSERT_TRUE(fw_.start(60, "--key " + key_)) << fw_.output();
    base_ = fw_.link() + " --key " + key_ + " ";
  }
  void TearDown() override { fw_.stop(); }

  RunResult ctl(const std::string& args) { return run_cli("ctl " + base_ + args); }
  // A client on the target's link holding the test's key.
  void keyed_client(hal::LinkKey& key, hal::HostLinkClient& c) {
    ASSERT_EQ(key.load(key_), "");
    ASSERT_EQ(c.open(fw_.endpoint()), "");
    c.set_key(&key);
  }

  std::string dir_;
  std::string key_;
  std::string base_;
  Target fw_{GetParam()};
};

std::string kind_name(const ::testing::TestParamInfo<TargetKind>& i) {
  return target_name(i.param);
}

TEST_P(HostLinkE2E, ParamListShowsEveryParameterWithValueDefaultRangeUnitLive) {
  const auto r = ctl("--json param list");
  ASSERT_EQ(r.rc, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["params"].size(), core::kParamCount) << r.out;
  for (std::size_t i = 0; i < core::kParamCount; ++i) {
    const auto& d = core::kParamTable[i];
    const auto& p = j["params"][i];
    EXPECT_EQ(p["name"], d.name);
    if (d.type == core::ParamType::Bool) {
      EXPECT_EQ(p["default"], d.def != 0.0) << d.name;
      EXPECT_TRUE(p["value"].is_boolean()) << d.name;
    } else {
      EXPECT_EQ(p["default"].get<double>(), d.def) << d.name;
      EXPECT_TRUE(p["value"].is_number()) << d.name;
    }
    EXPECT_EQ(p["live"], d.live) << d.name;
  }
  const auto t = ctl("param list");
  ASSERT_EQ(t.rc, 0) << t.out;
  EXPECT_NE(t.out.find("range"), std::string::npos);
  EXPECT_NE(t.out.find(pick(true).unit), std::string::npos);
}

TEST_P(HostLinkE2E, SetThenGetShowsTheNewValueAndTheChangeIsAllOrNone) {
  const auto& a = pick(true, 0);
  const auto& b = pick(true, 1);
  ASSERT_NE(a.id, b.id);
  const double va = between(a, 0.5);
  const double vb = between(b, 0.25);
  auto r = ctl("param set " + std::string(a.name) + " " + num(va) + " " + b.name + " " + num(vb));
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("applied at frame"), std::string::npos) << r.out;
  r = ctl("--json param get " + std::string(a.name));
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find(num(va).substr(0, 4)), std::string::npos) << r.out;
  // One good and one out-of-range value: refused with the range, the good one not applied.
  r = ctl("param set " + std::string(a.name) + " " + num(between(a, 0.1)) + " " + b.name + " " +
          num(b.max + 10.0));
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("out of range ["), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("nothing changed"), std::string::npos) << r.out;
  r = ctl("param get " + std::string(a.name));
  EXPECT_NE(r.out.find(num(va).substr(0, 4)), std::string::npos) << r.out;
}

TEST_P(HostLinkE2E, UnknownNameSuggestsTheNearestKnownOne) {
  std::string name = pick(true).name;
  name.erase(name.size() - 2, 1);  // a typo
  const auto r = ctl("param set " + name + " 1.0");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("unknown parameter '" + name + "'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("did you mean '" + std::string(pick(true).name) + "'"), std::string::npos)
      << r.out;
  EXPECT_EQ(ctl("param get " + name).rc, 2);
}

TEST_P(HostLinkE2E, NonLiveParameterIsRefusedWhileTheArmsMove) {
  const auto& d = pick(false);
  const auto r = ctl("param set " + std::string(d.name) + " " + num(between(d, 0.5)));
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("is not live-tunable"), std::string::npos) << r.out;
}

TEST_P(HostLinkE2E, BadValueWrongTypeAndMissingArgumentsAreRefused) {
  const auto& d = pick(true);
  auto r = ctl("param set " + std::string(d.name) + " fast");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("'fast' is not a value"), std::string::npos) << r.out;
  r = ctl("param set " + std::string(d.name) + " true");  // a Bool for a Float
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("is of type float"), std::string::npos) << r.out;
  r = ctl("param set " + std::string(d.name));
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("NAME VALUE pairs"), std::string::npos) << r.out;
}

TEST_P(HostLinkE2E, CommandWithoutKeyIsRefusedByTheTarget) {
  const auto& d = pick(true);
  const auto r = run_cli("ctl " + fw_.link() + " param set " + d.name + " " + num(between(d, 0.5)));
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("must be authenticated: give --key FILE"), std::string::npos) << r.out;
  // Read-only requests need no key.
  EXPECT_EQ(run_cli("ctl " + fw_.link() + " status").rc, 0);
}

TEST_P(HostLinkE2E, WrongKeyIsRefusedAndBadKeyFilesSayWhy) {
  const std::string other = dir_ + "/other.key";
  write_text(other, std::string(64, 'd'));
  const auto& d = pick(true);
  auto r = run_cli("ctl " + fw_.link() + " --key " + other + " param set " + d.name + " " +
                   num(between(d, 0.5)));
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("authentication failed"), std::string::npos) << r.out;
  r = run_cli("ctl " + fw_.link() + " --key " + dir_ + "/nokey status");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("cannot read key file"), std::string::npos) << r.out;
  const std::string shortk = dir_ + "/short.key";
  write_text(shortk, "abc");
  r = run_cli("ctl " + fw_.link() + " --key " + shortk + " status");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("needs exactly 32 raw bytes or 64 hex digits"), std::string::npos) << r.out;
}

TEST_P(HostLinkE2E, ReplayedAndTamperedCommandsAreRefused) {
  hal::LinkKey key;
  hal::HostLinkClient c;
  ASSERT_NO_FATAL_FAILURE(keyed_client(key, c));
  const auto& d = pick(true);
  hal::ParamSetReply rep;
  ASSERT_EQ(c.param_set({{d.id, {core::ParamType::Float, between(d, 0.5)}}}, rep), "");
  ASSERT_TRUE(rep.result.ok()) << rep.reason;
  const std::vector<std::uint8_t> sent = c.last_sent();
  hal::LinkReply reply;
  // The very same datagram again, from another socket: a replay.
  hal::HostLinkClient raw;
  ASSERT_EQ(raw.open(fw_.endpoint()), "");
  hal::link::FrameView v;
  ASSERT_EQ(hal::link::decode_frame(sent.data(), sent.size(), v), hal::link::DecodeStatus::kOk);
  ASSERT_EQ(raw.send_raw(sent, v.h.seq, reply), "");
  ASSERT_TRUE(reply.is_error);
  EXPECT_EQ(reply.code, hal::link::ErrorCode::kReplay);
  EXPECT_NE(reply.message.find("replayed or stale packet"), std::string::npos) << reply.message;
  // A changed value with the CRC fixed up but the old MAC: refused as unauthenticated.
  std::vector<std::uint8_t> forged = sent;
  forged[hal::link::kHeaderSize + 4] ^= 0x01;
  const std::uint32_t crc = core::crc32(forged.data(), forged.size() - 4);
  for (int i = 0; i < 4; ++i)
    forged[forged.size() - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  ASSERT_EQ(raw.send_raw(forged, v.h.seq, reply), "");
  ASSERT_TRUE(reply.is_error);
  EXPECT_EQ(reply.code, hal::link::ErrorCode::kBadMac) << reply.message;
  // A corrupted frame.
  std::vector<std::uint8_t> bad = sent;
  bad[5] ^= 0x10;
  ASSERT_EQ(raw.send_raw(bad, v.h.seq, reply), "");
  EXPECT_TRUE(reply.is_error);
  EXPECT_NE(reply.message.find("CRC"), std::string::npos) << reply.message;
  std::vector<hal::StatusEntry> st;
  ASSERT_EQ(c.status(st), "");
  for (const auto& s : st) {
    if (s.name == "link.replays_refused") {
      EXPECT_EQ(s.u, 1u);
    }
    if (s.name == "link.auth_refused") {
      EXPECT_GE(s.u, 1u);
    }
  }
}

std::uint64_t status_value(const std::vector<hal::StatusEntry>& st, const std::string& name) {
  for (const auto& s : st) {
    if (s.name == name) return s.u;
  }
  ADD_FAILURE() << "no status field " << name;
  return 0;
}

TEST_P(HostLinkE2E, TwoThousandStatusRequestsLeaveTheOverrunCountUnchanged) {
  hal::HostLinkClient c;
  ASSERT_EQ(c.open(fw_.endpoint()), "");
  std::vector<hal::StatusEntry> before, st, after;
  // Measure from a running loop: wait for its first 100 frames.
  for (int i = 0; i < 200; ++i) {
    ASSERT_EQ(c.status(before), "");
    if (status_value(before, "frame") >= 100) break;
    usleep(10000);
  }
  ASSERT_GE(status_value(before, "frame"), 100u);
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 2000; ++i) ASSERT_EQ(c.status(st), "") << "request " << i;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(c.status(after), "");
  const std::uint64_t ov0 = status_value(before, "exec.overruns");
  const std::uint64_t ov1 = status_value(after, "exec.overruns");
  const std::uint64_t ctl0 = status_value(before, "task.control.overruns");
  const std::uint64_t ctl1 = status_value(after, "task.control.overruns");
  std::printf(
      "2000 status requests in %.2f s; frames %llu -> %llu; exec.overruns %llu -> %llu "
      "(control %llu -> %llu, nav_plan %llu -> %llu); late wake-ups %llu -> %llu\n",
      s, static_cast<unsigned long long>(status_value(before, "frame")),
      static_cast<unsigned long long>(status_value(after, "frame")),
      static_cast<unsigned long long>(ov0), static_cast<unsigned long long>(ov1),
      static_cast<unsigned long long>(ctl0), static_cast<unsigned long long>(ctl1),
      static_cast<unsigned long long>(status_value(before, "task.nav_plan.overruns")),
      static_cast<unsigned long long>(status_value(after, "task.nav_plan.overruns")),
      static_cast<unsigned long long>(status_value(before, "loop.late_wakeups")),
      static_cast<unsigned long long>(status_value(after, "loop.late_wakeups")));
  // The control frame's count: the link's server thread runs beside the loop, never inside a
  // frame. The other tasks' counts are printed, not compared: the planner's 100 us slices use up
  // to ~82 us of CPU, so a shared machine's noise alone (or ASan's slowdown) can push one over,
  // with or without link traffic. The test runs serially (see CMakeLists.txt).
  EXPECT_EQ(ctl1, ctl0);
  EXPECT_GT(status_value(after, "frame"), status_value(before, "frame"));
  EXPECT_GE(status_value(after, "link.requests"), 2000u);
}

TEST_P(HostLinkE2E, SaveDiffLoadRoundTrip) {
  const std::string file = dir_ + "/saved.toml";
  auto r = ctl("param save " + file);
  ASSERT_EQ(r.rc, 0) << r.out;
  const std::string toml = read_text(file);
  const auto& d = pick(true);
  const std::string name = d.name;
  EXPECT_NE(toml.find("[" + name.substr(0, name.rfind('.')) + "]"), std::string::npos) << toml;
  r = ctl("param diff " + file);
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("identical"), std::string::npos) << r.out;
  ASSERT_EQ(ctl("param set " + name + " " + num(between(d, 0.75))).rc, 0);
  r = ctl("param diff " + file);
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find(name), std::string::npos) << r.out;
  r = ctl("param load " + file);
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("applied at frame"), std::string::npos) << r.out;
  r = ctl("--json param diff " + file);
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["identical"], true) << r.out;
  r = ctl("param load " + file);
  EXPECT_NE(r.out.find("nothing to change"), std::string::npos) << r.out;
}

TEST_P(HostLinkE2E, LoadRefusesABadFileWithItsLineNumber) {
  const std::string file = dir_ + "/bad.toml";
  const auto& d = pick(true);
  const std::string name = d.name;
  const std::string sec = name.substr(0, name.rfind('.'));
  write_text(file, "# tuning\n[" + sec + "]\n" + name.substr(name.rfind('.') + 1) + " = 0.5\n" +
                       "no_equals_here\n");
  auto r = ctl("param load " + file);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find(file + ":4: Error while parsing key-value pair: expected '='"),
            std::string::npos)
      << r.out;
  write_text(file, name + " = " + num(d.max * 10 + 1) + "\n");
  r = ctl("param load " + file);
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("out of range"), std::string::npos) << r.out;
  write_text(file, "[" + sec + "]\nnot_a_param = 1\n");
  r = ctl("param load " + file);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find(":2: unknown parameter"), std::string::npos) << r.out;
}

TEST_P(HostLinkE2E, StatusAndModeForce) {
  auto r = ctl("--json status");
  ASSERT_EQ(r.rc, 0) << r.out;
  for (const char* f : {"\"frame\"", "\"fault_flags\"", "\"notifications\"", "\"exec.overruns\"",
                        "\"log.dropped_frames\"", "\"task.control.overruns\""}) {
    EXPECT_NE(r.out.find(f), std::string::npos) << f << " in " << r.out;
  }
  // The mode by name, the base supervisor and the firmware's CAN counters.
  for (const char* f : {"\"mode.name\"", "\"faults\"", "\"base.state\"", "\"base.commands_sent\"",
                        "\"can.rx_accepted\"", "\"can.rx_unknown_id\"", "\"can.rx_wrong_dlc\""}) {
    EXPECT_NE(r.out.find(f), std::string::npos) << f << " in " << r.out;
  }
  hal::HostLinkClient c;
  ASSERT_EQ(c.open(fw_.endpoint()), "");
  std::vector<hal::StatusEntry> st;
  ASSERT_EQ(c.status(st), "");
  auto text_of = [&](const std::string& name) {
    for (const auto& e : st) {
      if (e.name == name) return e.text;
    }
    return std::string("(missing)");
  };
  auto u64_of = [&](const std::string& name) {
    for (const auto& e : st) {
      if (e.name == name) return e.u;
    }
    return std::uint64_t{0};
  };
  if (GetParam() == TargetKind::kSim) {
    // The simulated Hunter answers over the CAN frames: the supervisor runs and counts them.
    EXPECT_EQ(text_of("mode.name"), "NAV");
    EXPECT_EQ(text_of("faults"), "none");
    EXPECT_EQ(text_of("base.state"), "running");
    EXPECT_GT(u64_of("can.rx_accepted"), 20u);  // the emulator's 0x211/0x221/... since frame 0
    EXPECT_GT(u64_of("base.commands_sent"), 10u);
  }
  r = ctl("mode force nav");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("delivered to the controller at frame"), std::string::npos) << r.out;
  if (GetParam() == TargetKind::kSim) {
    // The forced switch goes through ALIGN: MANIP once the leader has been driven to the
    // follower's joints and is still (a min-jerk trajectory, up to a few seconds).
    r = ctl("mode force manip");
    ASSERT_EQ(r.rc, 0) << r.out;
    for (int i = 0; i < 800 && text_of("mode.name") != "MANIP"; ++i) {  // status: every 10 frames
      usleep(10000);
      ASSERT_EQ(c.status(st), "");
    }
    EXPECT_EQ(text_of("mode.name"), "MANIP");
  }
  r = ctl("mode force fly");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.out.find("nav|manip"), std::string::npos) << r.out;
}

TEST(HostLinkTimeout, NothingListeningGivesAClearMessage) {
  // A bound but silent socket: the datagrams go nowhere, so the client must time out.
  hal::HostLinkClient silent;
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  const auto r = run_cli("ctl --link 127.0.0.1:" + std::to_string(ntohs(a.sin_port)) +
                         " --timeout 100 status");
  ::close(fd);
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("no answer from 127.0.0.1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("is harmoni-fw (or harmoni sim) running with --link"), std::string::npos)
      << r.out;
}

class HostLinkPersistence : public ::testing::TestWithParam<TargetKind> {};

TEST_P(HostLinkPersistence, AcceptedChangesSurviveARestart) {
  const std::string dir = temp_dir();
  const std::string key = dir + "/persist.key";
  const std::string params = dir + "/persist_" + std::string(target_name(GetParam())) + ".params";
  std::remove(params.c_str());
  write_text(key, std::string(64, 'e'));
  const auto& d = pick(true);
  const double v = between(d, 0.5);
  {
    Target fw(GetParam());
    ASSERT_TRUE(fw.start(30, "--key " + key + " --params " + params)) << fw.output();
    EXPECT_NE(fw.output().find("starting from the defaults"), std::string::npos);
    const auto r =
        run_cli("ctl " + fw.link() + " --key " + key + " param set " + d.name + " " + num(v));
    ASSERT_EQ(r.rc, 0) << r.out;
    EXPECT_NE(r.out.find("saved to " + params), std::string::npos) << r.out;
  }
  Target fw(GetParam());
  ASSERT_TRUE(fw.start(30, "--params " + params)) << fw.output();
  EXPECT_NE(fw.output().find("parameters loaded from " + params), std::string::npos) << fw.output();
  const auto r = run_cli("ctl " + fw.link() + " --json param get " + d.name);
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find(num(v).substr(0, 4)), std::string::npos) << r.out;
}

TEST_P(HostLinkPersistence, ValuesSavedByAnotherTableLoadPerIdAndEachDropIsNamed) {
  const std::string dir = temp_dir();
  const std::string params = dir + "/other_" + std::string(target_name(GetParam())) + ".params";
  const auto& d = pick(true);
  const double v = between(d, 0.5);
  std::vector<double> values;
  for (const auto& p : core::kParamTable) values.push_back(p.id == d.id ? v : p.def);
  auto entries = hal::param_file_entries(values.data());
  std::uint16_t unknown = 0;
  for (const auto& p : core::kParamTable) unknown = std::max(unknown, p.id);
  ++unknown;
  entries.push_back({unknown, "nav.foo", core::ParamType::Float, 0.5, 0.5});
  const auto bytes = hal::encode_param_copy(1, entries);
  write_text(params, std::string(bytes.begin(), bytes.end()));
  Target fw(GetParam());
  ASSERT_TRUE(fw.start(30, "--params " + params)) << fw.output();
  EXPECT_NE(fw.output().find("warning: parameter file '" + params + "': dropped 'nav.foo' (id " +
                             std::to_string(unknown) + "): not in this build's table"),
            std::string::npos)
      << fw.output();
  EXPECT_NE(fw.output().find("parameters loaded from " + params +
                             " (copy A, seq 1, 1 changed, 1 "
                             "dropped)"),
            std::string::npos)
      << fw.output();
  const auto r = run_cli("ctl " + fw.link() + " --json param get " + d.name);
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find(num(v).substr(0, 4)), std::string::npos) << r.out;
}

// A target that answers every request once, with an answer the test shapes: unsigned, or
// signed with another key. A client holding the key must take neither.
class FakeTarget {
 public:
  explicit FakeTarget(const hal::LinkKey* sign_with) : key_(sign_with) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t len = sizeof a;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this] { serve(); });
  }
  ~FakeTarget() {
    ::shutdown(fd_, SHUT_RDWR);
    ::close(fd_);
    thread_.join();
  }
  std::string endpoint() const { return "127.0.0.1:" + std::to_string(port_); }

 private:
  void serve() {
    for (int i = 0; i < 8; ++i) {
      std::uint8_t buf[hal::link::kMaxFrame];
      sockaddr_in peer{};
      socklen_t plen = sizeof peer;
      const ssize_t n =
          ::recvfrom(fd_, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&peer), &plen);
      if (n <= 0) return;
      hal::link::FrameView v;
      if (hal::link::decode_frame(buf, static_cast<std::size_t>(n), v) !=
          hal::link::DecodeStatus::kOk) {
        continue;
      }
      hal::link::FrameHeader h = v.h;
      h.type = static_cast<std::uint8_t>(h.type | hal::link::kResponseBit);
      // A well-formed one-page status answer: total 1, start 0, one entry "frame" = 7.
      std::vector<std::uint8_t> p = {1, 0, 0, 0, 1, 5, 'f', 'r', 'a', 'm', 'e', 0};
      for (int b = 0; b < 8; ++b) p.push_back(b == 0 ? 7 : 0);
      std::uint8_t out[hal::link::kMaxFrame];
      const std::size_t len = hal::link::encode_frame(h, p.data(), p.size(), key_, out, sizeof out);
      ::sendto(fd_, out, len, 0, reinterpret_cast<sockaddr*>(&peer), plen);
    }
  }
  const hal::LinkKey* key_;
  int fd_ = -1;
  int port_ = 0;
  std::thread thread_;
};

TEST(HostLinkAnswers, WithAKeyUnsignedOrForeignSignedAnswersAreRefused) {
  const std::string dir = temp_dir();
  write_text(dir + "/ours.key", std::string(64, 'a'));
  write_text(dir + "/theirs.key", std::string(64, 'b'));
  hal::LinkKey ours, theirs;
  ASSERT_EQ(ours.load(dir + "/ours.key"), "");
  ASSERT_EQ(theirs.load(dir + "/theirs.key"), "");
  std::vector<hal::StatusEntry> st;
  {
    FakeTarget unsigned_target(nullptr);
    hal::HostLinkClient c;
    ASSERT_EQ(c.open(unsigned_target.endpoint()), "");
    ASSERT_EQ(c.status(st), "");  // without a key the client cannot check, and takes it
    ASSERT_EQ(st.size(), 1u);
    EXPECT_EQ(st[0].u, 7u);
    c.set_key(&ours);
    EXPECT_NE(c.status(st).find("is not signed"), std::string::npos);
  }
  {
    FakeTarget forger(&theirs);
    hal::HostLinkClient c;
    ASSERT_EQ(c.open(forger.endpoint()), "");
    c.set_key(&ours);
    EXPECT_NE(c.status(st).find("authentication failed"), std::string::npos);
  }
  {
    FakeTarget genuine(&ours);
    hal::HostLinkClient c;
    ASSERT_EQ(c.open(genuine.endpoint()), "");
    c.set_key(&ours);
    ASSERT_EQ(c.status(st), "");
    EXPECT_EQ(st[0].u, 7u);
  }
}

TEST_P(HostLinkE2E, AnswersAreSignedWhenTheTargetHasAKey) {
  hal::LinkKey key;
  hal::HostLinkClient c;
  ASSERT_NO_FATAL_FAILURE(keyed_client(key, c));
  hal::LinkReply reply;
  const std::uint16_t id = pick(true).id;
  ASSERT_EQ(
      c.request(hal::link::MsgType::kParamGet,
                {static_cast<std::uint8_t>(id & 0xFF), static_cast<std::uint8_t>(id >> 8)}, reply),
      "");
  EXPECT_FALSE(reply.is_error) << reply.message;
  EXPECT_TRUE(reply.has_mac);
  EXPECT_TRUE(reply.signed_ok);
}

TEST(SimHostLink, ATunedRunReplaysByteForByte) {
  // Host-link commands enter the simulator's cycle inputs, so its trace holds them and a replay
  // reproduces the tuned run's log exactly.
  const std::string dir = temp_dir();
  const std::string key = dir + "/tuned.key";
  write_text(key, std::string(64, 'f'));
  const std::string trace = dir + "/tuned.trace";
  const std::string log = dir + "/tuned.hlog";
  Target sim(TargetKind::kSim);
  ASSERT_TRUE(sim.start(10, "--max-time 4 --key " + key + " --trace " + trace + " --log " + log))
      << sim.output();
  const auto& d = pick(true);
  auto r = run_cli("ctl " + sim.link() + " --key " + key + " param set " + d.name + " " +
                   num(between(d, 0.5)));
  ASSERT_EQ(r.rc, 0) << r.out;
  usleep(300000);
  sim.stop();
  r = run_cli("replay " + trace + " --compare " + log);
  EXPECT_EQ(r.rc, 0) << r.out << sim.output();
  r = run_cli("log csv " + log + " -o " + dir + "/tuned_csv");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(read_text(dir + "/tuned_csv/param_change.csv").find(std::to_string(d.id)),
            std::string::npos);
}

TEST(HostLinkLidar, CtlStatusShowsTheEmulatedLidarsCountersAndDevice) {
  // harmoni sim --lidar pty: the X4 driver's lines reach `harmoni ctl status`.
  Target sim(TargetKind::kSim);
  ASSERT_TRUE(sim.start(10, "--max-time 5 --lidar pty")) << sim.output();
  usleep(1500000);  // a few revolutions
  const auto r = run_cli("ctl " + sim.link() + " status");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("lidar: '/dev/pts/"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("' scanning; revolutions "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bad checks 0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("lidar device: X4 (model 6, firmware 1.5, hardware 1), health ok"),
            std::string::npos)
      << r.out;
  sim.stop();
}

INSTANTIATE_TEST_SUITE_P(Targets, HostLinkE2E,
                         ::testing::Values(TargetKind::kSim, TargetKind::kFirmware), kind_name);
INSTANTIATE_TEST_SUITE_P(Targets, HostLinkPersistence,
                         ::testing::Values(TargetKind::kSim, TargetKind::kFirmware), kind_name);

}  // namespace
}  // namespace harmoni::e2e
