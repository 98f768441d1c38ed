// harmoni replay TRACE [--out LOG] [--compare LOG] [--json]: the recorded inputs through the same
// core; --compare decodes the replay's log and a reference log and names the first record that
// differs (frame, message, field), or says they are identical.
#include <unistd.h>

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "firmware/core/byte_codec.hpp"
#include "firmware/core/log_reader.hpp"
#include "hal/common/atomic_file.hpp"
#include "hal/common/read_file.hpp"
#include "hal/posix/cli_args.hpp"
#include "hal/replay/replay_runner.hpp"
#include "host/cli/commands.hpp"
#include "host/cli/json_out.hpp"

namespace harmoni::cli {
namespace {

const char* kind_name(core::RecordKind k) {
  switch (k) {
    case core::RecordKind::Format:
      return "format";
    case core::RecordKind::Params:
      return "parameter snapshot";
    case core::RecordKind::Data:
      return "data";
    case core::RecordKind::Dropout:
      return "dropout";
    case core::RecordKind::End:
      return "end";
  }
  return "?";
}

struct Side {
  std::vector<std::uint8_t> bytes;
  core::LogReader rd{nullptr, 0};
  std::map<int, core::ParsedFormat> formats;
};

// The field of `pf` holding byte `at` of a data record's body (after the u64 frame).
std::string field_at(const core::ParsedFormat& pf, std::size_t at) {
  if (at < 8) return "frame";
  std::size_t off = 8;
  for (std::uint8_t i = 0; i < pf.n_fields; ++i) {
    const std::size_t n = core::field_size(pf.fields[i].type);
    if (at < off + n) return pf.fields[i].name;
    off += n;
  }
  return "(past the last field)";
}

// Returns 0 identical, 1 different, 2 unreadable. Prints the verdict.
int compare_logs(const std::string& a_path, const std::string& b_path, bool json) {
  Side a, b;
  for (auto [side, path] : {std::make_pair(&a, &a_path), std::make_pair(&b, &b_path)}) {
    const std::string e = hal::read_regular_file(*path, hal::kMaxInputFileBytes, side->bytes);
    if (!e.empty()) {
      std::fprintf(stderr, "harmoni replay: --compare: %s\n", e.c_str());
      return 2;
    }
  }
  a.rd = core::LogReader(a.bytes.data(), a.bytes.size());
  b.rd = core::LogReader(b.bytes.data(), b.bytes.size());
  core::LogHeader ha, hb;
  if (!a.rd.read_header(ha) || !b.rd.read_header(hb)) {
    std::fprintf(stderr, "harmoni replay: '%s' is not a HARMONI log\n",
                 (a.rd.status() == core::LogStatus::kBadHeader ? a_path : b_path).c_str());
    return 2;
  }
  std::string verdict;
  std::uint64_t records = 0;
  for (;;) {
    core::LogRecordView ra, rb;
    const bool ga = a.rd.next(ra);
    const bool gb = b.rd.next(rb);
    if (!ga || !gb) {
      if (ga != gb) {
        verdict = std::string("the ") + (ga ? "compared" : "replayed") + " log ends after " +
                  std::to_string(records) + " records; the other goes on";
      }
      const core::LogReader& bad =
          a.rd.status() != core::LogStatus::kEnd && a.rd.status() != core::LogStatus::kOk ? a.rd
                                                                                          : b.rd;
      if (verdict.empty() && bad.status() != core::LogStatus::kEnd &&
          bad.status() != core::LogStatus::kOk) {
        verdict = std::string("a log is damaged: ") + core::log_status_text(bad.status()) +
                  " at byte " + std::to_string(bad.error_offset());
      }
      break;
    }
    ++records;
    if (ra.kind == core::RecordKind::Format) {
      core::ParsedFormat pf;
      if (core::parse_format(ra, pf)) a.formats[pf.msg_id] = pf;
    }
    const bool same = ra.kind == rb.kind && ra.msg_id == rb.msg_id && ra.body_len == rb.body_len &&
                      std::equal(ra.body, ra.body + ra.body_len, rb.body);
    if (same) continue;
    std::uint64_t frame = 0;
    core::ByteReader fr(ra.body, ra.body_len);
    if (ra.kind == core::RecordKind::Data) frame = fr.u64();
    const auto f = a.formats.find(ra.msg_id);
    const std::string msg = f != a.formats.end() ? f->second.name : std::to_string(ra.msg_id);
    if (ra.kind != rb.kind || ra.msg_id != rb.msg_id) {
      verdict = "record " + std::to_string(records) + " (frame " + std::to_string(frame) +
                "): replay wrote a " + kind_name(ra.kind) + " record of message " + msg +
                ", the compared log a " + kind_name(rb.kind) + " record of message " +
                std::to_string(rb.msg_id);
    } else {
      std::size_t at = 0;
      while (at < ra.body_len && at < rb.body_len && ra.body[at] == rb.body[at]) ++at;
      const std::string field = ra.kind == core::RecordKind::Data && f != a.formats.end()
                                    ? field_at(f->second, at)
                                    : "byte " + std::to_string(at);
      verdict = "first difference: frame " + std::to_string(frame) + ", message " + msg +
                ", field " + field + " (record " + std::to_string(records) + ", " +
                kind_name(ra.kind) + ")";
    }
    break;
  }
  if (json) {
    print_json({{"identical", verdict.empty()}, {"records", records}, {"difference", verdict}});
  } else if (verdict.empty()) {
    std::printf("identical: %" PRIu64 " records match %s\n", records, b_path.c_str());
  } else {
    std::printf("%s\n", verdict.c_str());
  }
  return verdict.empty() ? 0 : 1;
}

}  // namespace

int cmd_replay(int argc, char** argv) {
  std::string trace_path;
  std::string log_path;
  std::string compare_path;
  bool json = false;
  CLI::App app{
      "harmoni replay: a recorded input trace through the core.\n"
      "  harmoni replay TRACE [--out LOG] [--compare LOG] [--json]\n"
      "--compare names the first record that differs (frame, message, field).\n",
      "harmoni replay"};
  hal::cli::set_defaults(app);
  app.add_option("trace", trace_path, "the input trace (harmoni sim --trace, harmoni trace synth)")
      ->type_name("TRACE");
  app.add_option("--out", log_path, "write the replay's log here")->type_name("LOG");
  app.add_option("--compare", compare_path, "compare the replay's log with this one")
      ->type_name("LOG");
  app.add_flag("--json", json, "print one JSON object");
  if (const int rc = hal::cli::parse(app, argc, argv); rc >= 0) return rc;
  if (trace_path.empty()) {
    std::fprintf(stderr, "harmoni replay: no trace file given ('harmoni replay --help')\n");
    return 2;
  }
  // Two names for one file would read a log as it is being written, or overwrite the trace.
  if (hal::same_file(log_path, trace_path) || hal::same_file(log_path, compare_path)) {
    std::fprintf(
        stderr, "harmoni replay: --out '%s' is the %s: give another file\n", log_path.c_str(),
        hal::same_file(log_path, trace_path) ? "trace being replayed" : "log to --compare with");
    return 2;
  }
  if (!compare_path.empty()) {  // refused before a temporary exists
    std::vector<std::uint8_t> probe;
    const std::string e = hal::read_regular_file(compare_path, hal::kMaxInputFileBytes, probe);
    if (!e.empty()) {
      std::fprintf(stderr, "harmoni replay: --compare: %s\n", e.c_str());
      return 2;
    }
  }
  hal::Trace trace;
  const std::string err = hal::load_trace(trace_path, trace);
  if (!err.empty()) {
    std::fprintf(stderr, "harmoni replay: %s\n", err.c_str());
    return 2;
  }
  // --compare needs the replay's log: a temporary file unless --out names one.
  std::string tmp;
  if (!compare_path.empty() && log_path.empty()) {
    const char* dir = std::getenv("TMPDIR");
    std::string name =
        std::string(dir != nullptr && *dir != '\0' ? dir : "/tmp") + "/harmoni_replay_XXXXXX";
    const int fd = ::mkstemp(name.data());
    if (fd < 0) {
      std::fprintf(stderr, "harmoni replay: cannot create a temporary log in %s\n", name.c_str());
      return 1;
    }
    ::close(fd);
    tmp = log_path = name;
  }
  const auto r = hal::replay_trace(trace, log_path);
  if (!r.error.empty()) {
    std::fprintf(stderr, "harmoni replay: %s\n", r.error.c_str());
    if (!tmp.empty()) ::unlink(tmp.c_str());
    return 1;
  }
  if (!compare_path.empty()) {
    const int rc = compare_logs(log_path, compare_path, json);
    if (!tmp.empty()) ::unlink(tmp.c_str());
    return rc;
  }
  if (json) {
    print_json({{"frames", r.frames},
                {"output_hash", hal::hex64(r.output_hash)},
                {"fault_flags", r.fault_flags},
                {"notifications", r.notifications},
                {"log_bytes", r.log_bytes}});
  } else {
    std::printf("frames %" PRIu64 "  output_hash %s  faults 0x%08x  notifications %" PRIu64 "\n",
                r.frames, hal::hex64(r.output_hash).c_str(), r.fault_flags, r.notifications);
    if (!log_path.empty()) std::printf("log written to %s\n", log_path.c_str());
  }
  return 0;
}

HARMONI_CLI_COMMAND("replay", cmd_replay, "run a recorded input trace through the core");

}  // namespace harmoni::cli
