#pragma once
// The host side of the host link: one UDP socket, request/answer with timeouts and retries,
// the hello handshake for authenticated commands, and typed helpers for each request. Used by
// `harmoni ctl` and `harmoni log download`; answer layouts are in host_link_protocol.hpp.
#include <cstdint>
#include <string>
#include <vector>

#include "firmware/core/params.hpp"
#include "hal/posix/host_link_key.hpp"
#include "hal/posix/host_link_protocol.hpp"

namespace harmoni::hal {

struct LinkReply {
  link::FrameHeader h;
  std::vector<std::uint8_t> payload;
  bool is_error = false;
  link::ErrorCode code = link::ErrorCode::kBadFrame;
  std::string message;     // the target's reason, when is_error
  bool signed_ok = false;  // carries a MAC that verifies with the client's key
  bool has_mac = false;
};

struct HelloInfo {
  std::uint64_t session = 0;
  std::uint32_t param_table_hash = 0;
  std::uint32_t build_id = 0;
  bool has_key = false;
};

using StatusEntry = link::StatusEntry;

struct ParamSetReply {
  std::uint32_t commit_id = 0;
  std::uint64_t frame = 0;
  core::ParamResult result;
  std::string reason;  // format_param_result's sentence, from the firmware
  std::string note;    // e.g. where the target saved it
  link::SaveStatus saved = link::SaveStatus::kNotPersisted;
  std::string save_error;  // why the save failed (saved == kFailed)
};

// One event of an `events` answer.
struct LinkEventView {
  std::uint64_t seq = 0;
  std::uint64_t frame = 0;
  link::EventKind kind = link::EventKind::kMode;
  std::uint64_t value = 0;
};

struct LogChunk {
  std::uint64_t offset = 0;
  std::uint64_t size = 0;  // the log's size on the target now
  bool complete = false;   // the target has closed the log
  std::vector<std::uint8_t> bytes;
};

class HostLinkClient {
 public:
  HostLinkClient() = default;
  ~HostLinkClient();
  HostLinkClient(const HostLinkClient&) = delete;
  HostLinkClient& operator=(const HostLinkClient&) = delete;

  // "ADDR:PORT". Returns "" or what is wrong.
  std::string open(const std::string& endpoint);
  void set_key(const LinkKey* key) { key_ = key; }
  void set_timeout(int ms_per_try, int tries) {
    timeout_ms_ = ms_per_try;
    tries_ = tries;
  }

  // One request and its answer. Returns "" when an answer came (an Error answer is in
  // reply.is_error), else a sentence saying nothing answered.
  std::string request(link::MsgType type, const std::vector<std::uint8_t>& payload,
                      LinkReply& reply);
  // Sends bytes as they are (tests: replays, corrupt frames) and waits for an answer to `seq`.
  std::string send_raw(const std::vector<std::uint8_t>& frame, std::uint64_t seq, LinkReply& reply);
  const std::vector<std::uint8_t>& last_sent() const { return last_sent_; }

  // Typed requests: each returns "" or a sentence (transport failure or the target's reason).
  std::string hello(HelloInfo& out);
  std::string status(std::vector<StatusEntry>& out);
  std::string param_values(std::uint32_t& table_hash, std::vector<core::ParamAssignment>& out);
  std::string param_set(const std::vector<core::ParamAssignment>& items, ParamSetReply& out);
  std::string mode_force(std::uint8_t mode, std::uint64_t& frame);
  // Operator keys (app::OperatorKey bits) into the next frame's input.
  std::string key(std::uint8_t keys, std::uint64_t& frame);
  // "" when the target's devices recovered (message: what it said), else why not.
  std::string recover(std::string& message);
  // The events after `since` the target still keeps (since = ~0: none) and its latest seq.
  std::string events(std::uint64_t since, std::uint64_t& latest, std::vector<LinkEventView>& out);
  std::string log_info(std::uint64_t& size, bool& complete);
  std::string log_read(std::uint64_t offset, std::size_t max, LogChunk& out);
  std::string log_crc(std::uint64_t length, std::uint32_t& crc);

  const std::string& endpoint() const { return endpoint_; }

 private:
  std::string exchange(const std::vector<std::uint8_t>& frame, std::uint64_t seq, LinkReply& reply);
  std::string build(link::MsgType type, const std::vector<std::uint8_t>& payload);
  // With a key, an answer (other than an error) must carry a MAC that verifies: "" or why not.
  std::string check_signed(const LinkReply& reply) const;

  int fd_ = -1;
  std::string endpoint_;
  const LinkKey* key_ = nullptr;
  std::uint64_t session_ = 0;
  std::uint64_t seq_ = 0;
  int timeout_ms_ = 1000;
  int tries_ = 3;
  std::vector<std::uint8_t> last_sent_;
};

}  // namespace harmoni::hal
