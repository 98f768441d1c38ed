// The host link under abuse and the commands of the real robot, end to end on loopback against
// both targets (harmoni sim --link and harmoni-fw --synthetic --link): a hello flood does not
// push out authenticated sessions, no answer to an unauthenticated request is larger than the
// request, a public --link address needs --link-public, a failed parameter save is reported,
// and `ctl key`, `ctl watch`, `ctl recover` and the status's device lines.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "firmware/core/params.hpp"
#include "hal/posix/host_link_client.hpp"
#include "hal/posix/host_link_key.hpp"
#include "hal/posix/host_link_protocol.hpp"
#include "tests/host/e2e_util.hpp"

namespace harmoni::e2e {
namespace {

namespace link = hal::link;

// A raw UDP socket on the target's port.
class Raw {
 public:
  explicit Raw(int port) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::connect(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a);
  }
  ~Raw() { ::close(fd_); }
  void send(const std::vector<std::uint8_t>& f) const { (void)::send(fd_, f.data(), f.size(), 0); }
  // The size of the answer, or -1 if none came within `ms`.
  long answer(int ms) const {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, ms) <= 0) return -1;
    std::uint8_t buf[4096];
    return static_cast<long>(::recv(fd_, buf, sizeof buf, 0));
  }

 private:
  int fd_ = -1;
};

// A request of `type` with `payload` padded with zeros to `payload_len` bytes (unsigned).
std::vector<std::uint8_t> request(link::MsgType type, std::vector<std::uint8_t> payload,
                                  std::size_t payload_len, std::uint64_t seq = 1) {
  payload.resize(std::max(payload.size(), payload_len), 0);
  link::FrameHeader h;
  h.type = static_cast<std::uint8_t>(type);
  h.seq = seq;
  std::vector<std::uint8_t> out(link::kMaxFrame);
  out.resize(
      link::encode_frame(h, payload.data(), payload.size(), nullptr, out.data(), out.size()));
  return out;
}

int port_of(const Target& t) { return std::stoi(t.endpoint().substr(t.endpoint().find(':') + 1)); }

class LinkAbuse : public ::testing::TestWithParam<TargetKind> {
 protected:
  void SetUp() override {
    dir_ = temp_dir();
    key_ = dir_ + "/abuse.key";
    if (read_text(key_).empty()) write_text(key_, std::string(64, 'd') + "\n");
    ::chmod(key_.c_str(), 0600);  // as keygen writes it: ctl warns about a key others can read
  }
  std::string dir_;
  std::string key_;
};

std::string kind_name(const ::testing::TestParamInfo<TargetKind>& i) {
  return target_name(i.param);
}

std::uint64_t status_value(hal::HostLinkClient& c, const std::string& name) {
  std::vector<hal::StatusEntry> st;
  EXPECT_EQ(c.status(st), "");
  for (const auto& s : st) {
    if (s.name == name) return s.u;
  }
  ADD_FAILURE() << "no status entry " << name;
  return 0;
}

TEST_P(LinkAbuse, AHelloFloodDoesNotEvictAuthenticatedSessions) {
  Target fw(GetParam());
  ASSERT_TRUE(fw.start(60, "--key " + key_)) << fw.output();
  const core::ParamDef* d = core::find_param("base.max_accel");
  ASSERT_NE(d, nullptr);
  // A session that is authenticated before the flood (its first command took a slot).
  hal::LinkKey key;
  ASSERT_EQ(key.load(key_), "");
  hal::HostLinkClient held;
  ASSERT_EQ(held.open(fw.endpoint()), "");
  held.set_key(&key);
  hal::HelloInfo hi;
  ASSERT_EQ(held.hello(hi), "");
  hal::ParamSetReply pr;
  ASSERT_EQ(held.param_set({{d->id, {d->type, d->def}}}, pr), "");
  ASSERT_TRUE(pr.result.ok()) << pr.reason;

  // Padded hellos in bursts of 32, the next burst once the target answered this one (or after
  // 100 ms): as fast as the target takes them, but never more than one socket buffer holds, so
  // the test is about sessions, not about packets lost to a full buffer on a loaded machine.
  std::atomic<bool> stop{false};
  std::atomic<long> sent{0};
  std::thread flood([&] {
    Raw raw(port_of(fw));
    const auto hello = request(link::MsgType::kHello, {}, link::kMaxPayload);
    while (!stop.load()) {
      for (int i = 0; i < 32; ++i) raw.send(hello);
      sent += 32;
      for (int got = 0; got < 32 && raw.answer(100) > 0; ++got) {
      }
    }
  });
  while (sent.load() < 500) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  int ok = 0;
  for (int i = 0; i < 20; ++i) {
    const double v = d->def + (d->max - d->def) * (i + 1) / 40.0;
    const auto r = run_cli("ctl " + fw.link() + " --key " + key_ + " param set " + d->name + " " +
                           std::to_string(v));
    ok += r.rc == 0;
    EXPECT_EQ(r.rc, 0) << r.out;
    // The held session stays in use, so the 20 sessions of harmoni ctl (authenticated: they may
    // take the least recently used slot) never push it out; only the flood could.
    if (i % 5 == 4) {
      ASSERT_EQ(held.param_set({{d->id, {d->type, d->def}}}, pr), "");
      EXPECT_TRUE(pr.result.ok()) << pr.reason;
    }
  }
  stop = true;
  flood.join();
  EXPECT_EQ(ok, 20);
  // 16 hellos would have turned every slot over; there were far more between any two commands.
  EXPECT_GT(sent.load(), 1000) << "the flood was too thin to prove anything";
  std::printf("hello flood: %ld hellos during 20 keyed param sets, %d succeeded\n", sent.load(),
              ok);
  // The session from before the flood kept its slot all along: no command anywhere was refused
  // for an unknown session (harmoni ctl would say hello again and hide it).
  ASSERT_EQ(held.param_set({{d->id, {d->type, d->def}}}, pr), "");
  EXPECT_TRUE(pr.result.ok()) << pr.reason;
  EXPECT_EQ(status_value(held, "link.auth_refused"), 0u);
}

TEST_P(LinkAbuse, ASessionPushedOutByAuthenticatedOnesCannotBeReplayedBackIn) {
  Target fw(GetParam());
  ASSERT_TRUE(fw.start(60, "--key " + key_)) << fw.output();
  const core::ParamDef* d = core::find_param("base.max_accel");
  ASSERT_NE(d, nullptr);
  hal::LinkKey key;
  ASSERT_EQ(key.load(key_), "");
  // The first session's command, then 16 more authenticated sessions: the first loses its slot.
  std::vector<std::unique_ptr<hal::HostLinkClient>> clients;
  for (int i = 0; i <= 16; ++i) {
    clients.push_back(std::make_unique<hal::HostLinkClient>());
    ASSERT_EQ(clients.back()->open(fw.endpoint()), "");
    clients.back()->set_key(&key);
    hal::ParamSetReply pr;
    ASSERT_EQ(clients.back()->param_set({{d->id, {d->type, d->def}}}, pr), "");
    ASSERT_TRUE(pr.result.ok()) << pr.reason;
  }
  const std::vector<std::uint8_t> old = clients.front()->last_sent();
  link::FrameView v;
  ASSERT_EQ(link::decode_frame(old.data(), old.size(), v), link::DecodeStatus::kOk);
  hal::HostLinkClient raw;
  ASSERT_EQ(raw.open(fw.endpoint()), "");
  hal::LinkReply reply;
  ASSERT_EQ(raw.send_raw(old, v.h.seq, reply), "");
  ASSERT_TRUE(reply.is_error);  // not admitted again with its sequence numbers starting over
  EXPECT_EQ(reply.code, link::ErrorCode::kStaleSession) << reply.message;
  // Its owner says hello again by itself and carries on.
  hal::ParamSetReply pr;
  ASSERT_EQ(clients.front()->param_set({{d->id, {d->type, d->def}}}, pr), "");
  EXPECT_TRUE(pr.result.ok()) << pr.reason;
}

TEST_P(LinkAbuse, AnswersToUnauthenticatedRequestsAreNeverLargerThanTheRequest) {
  Target fw(GetParam());
  ASSERT_TRUE(fw.start(60, "--key " + key_)) << fw.output();
  Raw raw(port_of(fw));
  // Unpadded: a 27-byte status request and a 27-byte hello get nothing (not even an error fits).
  const auto small_status = request(link::MsgType::kStatus, {}, 0);
  ASSERT_EQ(small_status.size(), 27u);
  raw.send(small_status);
  EXPECT_EQ(raw.answer(300), -1);
  raw.send(request(link::MsgType::kHello, {}, 0));
  EXPECT_EQ(raw.answer(300), -1);
  // A 100-byte status request: a short page or an error, at most 100 bytes.
  const auto mid = request(link::MsgType::kStatus, {0, 0}, 100 - 27);
  ASSERT_EQ(mid.size(), 100u);
  raw.send(mid);
  const long mid_answer = raw.answer(1000);
  EXPECT_GT(mid_answer, 0);
  EXPECT_LE(mid_answer, 100);
  // Padded as harmoni ctl pads them: full answers, still no larger than the request.
  struct Case {
    link::MsgType type;
    std::vector<std::uint8_t> payload;
  };
  for (const Case& c : {Case{link::MsgType::kHello, {}}, Case{link::MsgType::kStatus, {0, 0}},
                        Case{link::MsgType::kParamList, {0, 0}},
                        Case{link::MsgType::kEvents, {0, 0, 0, 0, 0, 0, 0, 0}},
                        Case{link::MsgType::kParamSet, {1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}}}) {
    const auto f = request(c.type, c.payload, link::kMaxPayload);
    raw.send(f);
    const long n = raw.answer(1000);
    EXPECT_GT(n, 0) << link::msg_type_name(static_cast<std::uint8_t>(c.type));
    EXPECT_LE(n, static_cast<long>(f.size()))
        << link::msg_type_name(static_cast<std::uint8_t>(c.type));
    std::printf("%-10s request %zu bytes -> answer %ld bytes\n",
                link::msg_type_name(static_cast<std::uint8_t>(c.type)), f.size(), n);
  }
  // And the whole status still reads through harmoni ctl, page by page.
  const auto r = run_cli("ctl " + fw.link() + " --json status");
  ASSERT_EQ(r.rc, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j.contains("link.commands_accepted")) << r.out;
  EXPECT_GE(j["link.unanswered_small"].get<int>(), 2) << r.out;
  EXPECT_TRUE(j["devices"].is_array()) << r.out;
  EXPECT_TRUE(j["devices"].empty()) << r.out;  // neither target has real devices
}

TEST_P(LinkAbuse, AFailedParameterSaveIsAppliedButSaysItWillNotSurviveARestart) {
  const std::string params = dir_ + "/params_dir_" + std::string(target_name(GetParam()));
  Target fw(GetParam());
  ASSERT_TRUE(fw.start(60, "--key " + key_ + " --params " + params)) << fw.output();
  // After the start (which refuses a directory at the path): a directory where the parameter
  // file is to be saved.
  ::unlink(params.c_str());
  ASSERT_EQ(::mkdir(params.c_str(), 0755), 0);
  const core::ParamDef* d = core::find_param("base.max_accel");
  ASSERT_NE(d, nullptr);
  const double v = (d->def + d->max) / 2;
  const std::string base = "ctl " + fw.link() + " --key " + key_ + " ";
  auto r = run_cli(base + "param set " + d->name + " " + std::to_string(v));
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("applied at frame"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("will not survive a restart"), std::string::npos) << r.out;
  r = run_cli(base + "--json param set " + d->name + " " + std::to_string(d->def));
  EXPECT_EQ(r.rc, 1) << r.out;
  const auto j = nlohmann::json::parse(r.out.substr(0, r.out.find('\n')));
  EXPECT_EQ(j["persisted"], false) << r.out;
  EXPECT_NE(j["error"].get<std::string>().find("will not survive a restart"), std::string::npos);
  r = run_cli(base + "--json param get " + d->name);
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(r.out)["value"].get<double>(), d->def);  // on board
}

TEST_P(LinkAbuse, KeyWatchAndRecover) {
  Target fw(GetParam());
  ASSERT_TRUE(fw.start(60, "--key " + key_)) << fw.output();
  const std::string base = "ctl " + fw.link() + " --key " + key_ + " ";
  auto r = run_cli(base + "key o");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("key o delivered to the controller at frame"), std::string::npos) << r.out;
  r = run_cli("ctl " + fw.link() + " key g");  // no key: refused by the target
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("must be authenticated"), std::string::npos) << r.out;
  EXPECT_EQ(run_cli(base + "key x").rc, 2);
  r = run_cli(base + "recover");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("nothing to recover: this run has no real devices"), std::string::npos)
      << r.out;

  // watch (read-only, no key) in the background; a forced mode change shows up as lines.
  const std::string out = dir_ + "/watch_" + std::string(target_name(GetParam())) + ".txt";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string cmd =
        std::string("exec ") + HARMONI_CLI_BIN + " ctl " + fw.link() + " watch >" + out + " 2>&1";
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  r = run_cli(base + "mode force manip");
  EXPECT_EQ(r.rc, 0) << r.out;
  std::string text;
  for (int i = 0; i < 50 && text.find("ALIGN") == std::string::npos; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    text = read_text(out);
  }
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  text = read_text(out);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << text;
  EXPECT_NE(text.find("now: mode"), std::string::npos) << text;
  EXPECT_NE(text.find("mode         ALIGN"), std::string::npos) << text;
  EXPECT_NE(text.find("notification"), std::string::npos) << text;

  // The link goes silent: watch says so and exits 1.
  const pid_t pid2 = ::fork();
  ASSERT_GE(pid2, 0);
  if (pid2 == 0) {
    const std::string cmd = std::string("exec ") + HARMONI_CLI_BIN + " ctl " + fw.link() +
                            " --timeout 200 watch >" + out + " 2>&1";
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  fw.stop();
  ::waitpid(pid2, &status, 0);
  text = read_text(out);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << text;
  EXPECT_NE(text.find("the link went silent"), std::string::npos) << text;
}

INSTANTIATE_TEST_SUITE_P(BothTargets, LinkAbuse,
                         ::testing::Values(TargetKind::kSim, TargetKind::kFirmware), kind_name);

TEST(LinkPublic, ANonLoopbackLinkAddressNeedsTheConfirmationFlag) {
  auto r = run_shell(std::string(HARMONI_FW_BIN) + " --synthetic 0.1 --link 0.0.0.0:0 2>&1");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("give --link-public"), std::string::npos) << r.out;
  r = run_cli("sim --quiet --max-time 0.1 --link 0.0.0.0:0");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("give --link-public"), std::string::npos) << r.out;
  r = run_shell(std::string(HARMONI_FW_BIN) +
                " --synthetic 0.1 --link 0.0.0.0:0 --link-public 2>&1");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("host link on 0.0.0.0:"), std::string::npos) << r.out;
  r = run_cli("sim --quiet --fast --max-time 0.1 --link 0.0.0.0:0 --link-public");
  EXPECT_NE(r.rc, 2) << r.out;  // 1: the task is not done in 0.1 s, but the run started
  EXPECT_NE(r.out.find("host link on 0.0.0.0:"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace harmoni::e2e
