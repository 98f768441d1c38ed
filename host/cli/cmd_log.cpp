// harmoni log: inspect, convert, plot and download logs (format in firmware/core/log_format.hpp).
//
//   harmoni log info FILE                 header, formats and fields, records, dropouts, damage
//   harmoni log csv FILE -o DIR           one CSV per message format (+ params.csv, dropouts.csv)
//   harmoni log report FILE -o HTML       one self-contained HTML page of plots and tables
//   harmoni log download [--link ADDR:PORT] -o FILE   from a running harmoni-fw, resumable
//
// A damaged log is decoded up to the damage; every subcommand says where it stopped. The
// decoder is in log_decode.*, the report page in log_report.*.
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "firmware/app/cycle_io.hpp"
#include "firmware/core/crc32.hpp"
#include "firmware/core/executive.hpp"
#include "firmware/core/log_reader.hpp"
#include "firmware/core/params.hpp"
#include "firmware/modes/mode_machine.hpp"
#include "firmware/nav/nav_types.hpp"
#include "hal/common/atomic_file.hpp"
#include "hal/posix/cli_args.hpp"
#include "hal/posix/host_link_client.hpp"
#include "host/cli/commands.hpp"
#include "host/cli/log_decode.hpp"
#include "host/cli/log_report.hpp"

namespace harmoni::cli {
namespace {

constexpr const char* kDescription =
    "harmoni log: inspect, convert, plot or download a log.\n"
    "  harmoni log info FILE\n"
    "  harmoni log csv FILE -o DIR\n"
    "  harmoni log report FILE -o report.html\n"
    "  harmoni log download [--link ADDR:PORT] [--timeout MS] -o FILE\n";

int log_info(const std::string& path) {
  Decoded d;
  const std::string e = decode(path, d);
  if (!e.empty()) {
    log_err(e);
    return 2;
  }
  const auto& h = d.header;
  std::printf("log %s: %zu bytes, version %u, build %08x, parameter table %08x%s\n", path.c_str(),
              d.file_size, h.version, h.build_id, h.param_table_hash,
              h.param_table_hash == core::param_table_hash() ? "" : " (differs from this build)");
  std::uint64_t first = UINT64_MAX;
  std::uint64_t last = 0;
  for (const auto& [id, pf] : d.formats) {
    const auto it = d.rows.find(id);
    const std::size_t n = it == d.rows.end() ? 0 : it->second.size();
    std::printf("  message %-14s id %3d  %2u fields  %8zu records\n", pf.name, id, pf.n_fields, n);
    std::string cols;
    for (std::uint8_t i = 0; i < pf.n_fields; ++i) {
      cols += (i ? ", " : "") + column_name(pf.fields[i]);
    }
    std::printf("    fields: %s\n", cols.c_str());
    if (n > 0) {
      first = std::min(first, it->second.front().frame);
      last = std::max(last, it->second.back().frame);
    }
  }
  if (first != UINT64_MAX) {
    std::printf("  frames %" PRIu64 " .. %" PRIu64 " (%.3f s)\n", first, last,
                static_cast<double>(last - first) * core::kFramePeriod_s);
  }
  LogMap map;
  if (find_map(d, map)) {
    std::printf("  map: %s\n", map_summary(map).c_str());
  } else if (!map.refused.empty()) {
    std::printf("  map: %s\n", map.refused.c_str());
  } else {
    std::printf("  no map in this log\n");
  }
  int changed = 0;
  for (const auto& [name, v] : d.params) {
    const core::ParamDef* def = core::find_param(name.c_str());
    if (def != nullptr && def->def != v) ++changed;
  }
  std::printf("  parameter snapshot: %zu parameters, %d differ from this build's defaults\n",
              d.params.size(), changed);
  std::uint64_t lost = 0;
  for (const auto& x : d.dropouts) lost += x.lost;
  std::printf("  blocks %zu, dropouts %zu (%" PRIu64 " frames of records lost)\n", d.blocks,
              d.dropouts.size(), lost);
  constexpr std::size_t kListed = 10;
  for (std::size_t i = 0; i < d.dropouts.size() && i < kListed; ++i) {
    const Dropout& x = d.dropouts[i];
    std::printf("    from frame %" PRIu64 ": %u frames lost their records, ", x.first, x.lost);
    if (x.resume != Dropout::kNoResume) {
      std::printf("logging resumed at frame %" PRIu64 "\n", x.resume);
    } else {
      std::printf("no record after it\n");
    }
  }
  if (d.dropouts.size() > kListed) {
    std::printf("    ... %zu more in dropouts.csv (harmoni log csv)\n",
                d.dropouts.size() - kListed);
  }
  if (d.bad_records > 0) {
    std::printf("  %" PRIu64 " data records did not match their format and were skipped\n",
                d.bad_records);
  }
  if (d.damaged()) {
    std::printf("  DAMAGED: %s; decoded up to there\n", d.damage().c_str());
    return 1;
  }
  return 0;
}

// A format name from the log as a file name: names in a file are data, never paths. Letters,
// digits, '_' and '-' stay, every other byte becomes '_'; a name that is empty or starts with
// '-' gets a leading '_'.
std::string csv_file_stem(const char* name) {
  std::string s;
  for (const char* p = name; *p != '\0'; ++p) {
    const unsigned char c = static_cast<unsigned char>(*p);
    s += std::isalnum(c) || c == '_' || c == '-' ? static_cast<char>(c) : '_';
  }
  if (s.empty() || s[0] == '-') s.insert(s.begin(), '_');
  return s;
}

int log_csv(const std::string& path, const std::string& dir) {
  Decoded d;
  const std::string e = decode(path, d);
  if (!e.empty()) {
    log_err(e);
    return 2;
  }
  // Every file name first, so two formats that come out as the same name (or as params.csv,
  // dropouts.csv) are refused before anything is written.
  std::map<std::string, std::string> stems{{"params", "the parameter snapshot"},
                                           {"dropouts", "the dropout list"}};
  std::map<int, std::string> file_of;
  for (const auto& [id, pf] : d.formats) {
    const std::string stem = csv_file_stem(pf.name);
    const std::string who =
        "message '" + std::string(pf.name) + "' (id " + std::to_string(id) + ")";
    if (const auto it = stems.find(stem); it != stems.end()) {
      log_err("'" + path + "': " + who + " would be written to " + stem + ".csv, as " + it->second +
              " is: nothing written");
      return 1;
    }
    stems.emplace(stem, who);
    file_of[id] = stem + ".csv";
  }
  if (::mkdir(dir.c_str(), 0755) != 0 && errno != EEXIST) {
    log_err("cannot create '" + dir + "': " + std::strerror(errno));
    return 1;
  }
  // Every file through a temporary beside it, so a failed write leaves no half-written CSV
  // under its real name.
  std::size_t files = 0;
  auto write_csv = [&](const std::string& name, const std::function<void(std::FILE*)>& fill) {
    const std::string out = dir + "/" + name;
    hal::AtomicFile af;
    std::string err = af.open(out);
    if (err.empty()) {
      fill(af.file());
      err = af.commit();
    }
    if (!err.empty()) {
      log_err(err);
      return false;
    }
    ++files;
    return true;
  };
  for (const auto& [id, pf] : d.formats) {
    const bool ok = write_csv(file_of[id], [&, id = id, &pf = pf](std::FILE* f) {
      // frame and t_s lead every file, unless the format carries its own t_s.
      bool own_t = false;
      for (std::uint8_t i = 0; i < pf.n_fields; ++i) own_t |= column_name(pf.fields[i]) == "t_s";
      std::fprintf(f, own_t ? "frame" : "frame,t_s");
      for (std::uint8_t i = 0; i < pf.n_fields; ++i) {
        std::fprintf(f, ",%s", column_name(pf.fields[i]).c_str());
      }
      std::fprintf(f, "\n");
      const auto it = d.rows.find(id);
      if (it == d.rows.end()) return;
      for (const Row& r : it->second) {
        std::fprintf(f, "%" PRIu64, r.frame);
        if (!own_t) std::fprintf(f, ",%.3f", static_cast<double>(r.frame) * core::kFramePeriod_s);
        for (std::uint8_t i = 0; i < pf.n_fields; ++i) {
          std::fprintf(f, ",%s", number(r.v[i], pf.fields[i].type).c_str());
        }
        std::fprintf(f, "\n");
      }
    });
    if (!ok) return 1;
  }
  const bool ok = write_csv("params.csv",
                            [&](std::FILE* f) {
                              std::fprintf(f, "name,value\n");
                              for (const auto& [name, v] : d.params) {
                                std::fprintf(f, "%s,%.17g\n", name.c_str(), v);
                              }
                            }) &&
                  write_csv("dropouts.csv", [&](std::FILE* f) {
                    // resume_frame: the frame whose records came next (empty when none did).
                    std::fprintf(f, "first_frame,frames_lost,resume_frame\n");
                    for (const auto& x : d.dropouts) {
                      std::fprintf(f, "%" PRIu64 ",%u,", x.first, x.lost);
                      if (x.resume != Dropout::kNoResume) std::fprintf(f, "%" PRIu64, x.resume);
                      std::fprintf(f, "\n");
                    }
                  });
  if (!ok) return 1;
  std::printf("wrote %zu CSV files to %s\n", files, dir.c_str());
  if (d.damaged()) {
    std::printf("DAMAGED: %s; the CSV files hold the records before it\n", d.damage().c_str());
    return 1;
  }
  return 0;
}

// ---------------------------------------------------------------- download

int log_download(const std::string& endpoint, int timeout_ms, const std::string& out) {
  hal::HostLinkClient c;
  std::string e = c.open(endpoint);
  if (!e.empty()) {
    log_err("--link: " + e);
    return 2;
  }
  c.set_timeout(timeout_ms, 3);
  std::uint64_t size = 0;
  bool complete = false;
  e = c.log_info(size, complete);
  if (!e.empty()) {
    log_err(e);
    return 1;
  }
  // Resume: the bytes already here must be the target's first bytes.
  std::uint64_t have = 0;
  std::uint32_t local_crc = 0;
  // Only a regular file can be a partial copy (a FIFO is never opened for reading: no hang).
  struct stat out_st {};
  const bool resumable = ::stat(out.c_str(), &out_st) == 0 && S_ISREG(out_st.st_mode);
  if (std::FILE* f = resumable ? std::fopen(out.c_str(), "rb") : nullptr) {
    std::vector<std::uint8_t> buf(1 << 16);
    std::size_t n = 0;
    while ((n = std::fread(buf.data(), 1, buf.size(), f)) > 0) {
      local_crc = core::crc32(buf.data(), n, local_crc);
      have += n;
    }
    std::fclose(f);
  }
  if (have > size) {
    log_err("'" + out + "' has " + std::to_string(have) + " bytes but the target's log only " +
            std::to_string(size) +
            ": it is not a partial copy of this log (remove it or pick another -o)");
    return 1;
  }
  if (have > 0) {
    std::uint32_t remote_crc = 0;
    e = c.log_crc(have, remote_crc);
    if (!e.empty()) {
      log_err(e);
      return 1;
    }
    if (remote_crc != local_crc) {
      log_err("the first " + std::to_string(have) + " bytes of '" + out +
              "' differ from the target's log: it is not a partial copy (remove it or pick another "
              "-o)");
      return 1;
    }
  }
  // Appended to when resuming; else opened by the output rules (hal/common/atomic_file.hpp: a
  // device stays a device, a directory or dangling link is refused).
  std::FILE* f = nullptr;
  if (have > 0) {
    f = std::fopen(out.c_str(), "ab");
    if (f == nullptr) e = "cannot write '" + out + "': " + std::strerror(errno);
  } else {
    e = hal::open_output_in_place(out, f);
  }
  if (f == nullptr) {
    log_err(e);
    return 1;
  }
  const std::uint64_t resumed_at = have;
  hal::LogChunk chunk;
  for (;;) {
    e = c.log_read(have, hal::link::kLogChunk, chunk);
    if (!e.empty()) break;
    if (!chunk.bytes.empty() &&
        std::fwrite(chunk.bytes.data(), 1, chunk.bytes.size(), f) != chunk.bytes.size()) {
      e = "writing '" + out + "' failed: " + std::strerror(errno);
      break;
    }
    have += chunk.bytes.size();
    size = chunk.size;
    complete = chunk.complete;
    if (chunk.bytes.empty()) break;  // caught up with the target
  }
  const bool closed = std::fclose(f) == 0;
  if (!e.empty() || !closed) {
    log_err((e.empty() ? "closing '" + out + "' failed" : e) + "; " + std::to_string(have) +
            " bytes are in '" + out + "': run the same command again to resume");
    return 1;
  }
  std::printf("downloaded %" PRIu64 " bytes to %s", have - resumed_at, out.c_str());
  if (resumed_at > 0) std::printf(" (resumed at byte %" PRIu64 ")", resumed_at);
  std::printf(", %" PRIu64 " bytes in all\n", have);
  if (!complete) {
    std::printf("the target is still writing this log; run again later to fetch the rest\n");
  }
  return 0;
}

std::string join(const std::vector<std::string>& words) {
  std::string s;
  for (const auto& w : words) s += (s.empty() ? "" : " ") + w;
  return s;
}

}  // namespace

int cmd_log(int argc, char** argv) {
  std::vector<std::string> pos;
  std::string out;
  std::string endpoint = "127.0.0.1:" + std::to_string(hal::link::kDefaultPort);
  int timeout_ms = 1000;
  CLI::App app{kDescription, "harmoni log"};
  hal::cli::set_defaults(app);
  CLI::Option* out_opt =
      app.add_option("-o", out, "the output: a directory (csv) or a file (report, download)")
          ->type_name("DIR|FILE");
  CLI::Option* link_opt =
      app.add_option("--link", endpoint, "download from this target (default 127.0.0.1:47800)")
          ->type_name("ADDR:PORT");
  CLI::Option* timeout_opt = hal::cli::add_ms(app, "--timeout", timeout_ms, 10, 60000,
                                              "how long to wait for each answer (default 1000)");
  app.add_option("command", pos, "info FILE, csv FILE, report FILE or download")
      ->type_name("COMMAND");
  if (const int rc = hal::cli::parse(app, argc, argv); rc >= 0) return rc;
  const std::string sub = pos.empty() ? "" : pos[0];
  // A flag that does nothing in the chosen command is a mistake, not something to ignore.
  if (!sub.empty() && sub != "download" && link_opt->count() + timeout_opt->count() > 0) {
    log_err(std::string(link_opt->count() > 0 ? "--link" : "--timeout") +
            " goes with log download, not log " + sub);
    return 2;
  }
  if (sub == "info" && out_opt->count() > 0) {
    log_err("log info prints to stdout: -o goes with csv, report and download");
    return 2;
  }
  if (sub == "info" && pos.size() == 2 && out.empty()) return log_info(pos[1]);
  if ((sub == "csv" || sub == "report") && pos.size() == 2) {
    if (out.empty()) {
      log_err("log " + sub + " needs -o " + (sub == "csv" ? "DIR" : "FILE.html"));
      return 2;
    }
    if (hal::same_file(pos[1], out)) {
      log_err("-o '" + out + "' is the log being read: give another " +
              (sub == "csv" ? "directory" : "file"));
      return 2;
    }
    return sub == "csv" ? log_csv(pos[1], out) : log_report(pos[1], out);
  }
  if (sub == "download" && pos.size() == 1) {
    if (out.empty()) {
      log_err("log download needs -o FILE");
      return 2;
    }
    return log_download(endpoint, timeout_ms, out);
  }
  log_err(pos.empty() ? std::string("give a command ('harmoni log --help' lists them)")
                      : "unknown command or wrong arguments '" + join(pos) +
                            "' ('harmoni log --help' lists them)");
  return 2;
}

HARMONI_CLI_COMMAND("log", cmd_log, "inspect, convert, plot or download a log");

}  // namespace harmoni::cli
