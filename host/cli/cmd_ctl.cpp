// harmoni ctl: talk to a running harmoni-fw or harmoni sim --link over the host link (DESIGN §5).
//
//   harmoni ctl [--link ADDR:PORT] [--key FILE] [--json] [--timeout MS] COMMAND ...
//     param list | param get NAME | param set NAME VALUE [NAME VALUE ...]
//     param diff FILE | param save FILE | param load FILE
//     status | watch | mode force nav|manip | key o|g | recover | keygen FILE
#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "firmware/app/cycle_io.hpp"
#include "firmware/core/params.hpp"
#include "hal/common/atomic_file.hpp"
#include "hal/posix/cli_args.hpp"
#include "hal/posix/host_link_client.hpp"
#include "hal/posix/host_link_key.hpp"
#include "host/cli/commands.hpp"
#include "host/cli/ctl_watch.hpp"
#include "host/cli/json_out.hpp"
#include "host/cli/param_toml.hpp"

namespace harmoni::cli {
namespace {

constexpr const char* kDescription =
    "harmoni ctl: talk to harmoni-fw or harmoni sim --link over the host link.\n"
    "  harmoni ctl [--link ADDR:PORT] [--key FILE] [--json] [--timeout MS] COMMAND\n";

constexpr const char* kCommands =
    "Commands:\n"
    "  param list                       every parameter: value, default, range, unit, live\n"
    "  param get NAME\n"
    "  param set NAME VALUE [NAME VALUE ...]   one change, applied all or none\n"
    "  param diff FILE                  compare a TOML file with the target (exit 1 if differ)\n"
    "  param save FILE                  write the target's values as TOML\n"
    "  param load FILE                  apply a TOML file's changed values, all or none\n"
    "  status                           frame, mode, faults, task timing, log and link counters\n"
    "  watch                            mode changes, notifications, faults, base state, live\n"
    "  mode force nav|manip             maintenance: force the mode\n"
    "  key o|g                          the operator's key: g grasp, o drop (open)\n"
    "  recover                          restart the real devices after a reflex (all still)\n"
    "  keygen FILE                      write a new random shared key (mode 0600)\n"
    "--link defaults to 127.0.0.1:47800; commands that change anything need --key.\n"
    "A VALUE such as -.5 ('-' and no digit) goes after '--': param set NAME -- -.5";

void err(const std::string& msg) { std::fprintf(stderr, "harmoni ctl: %s\n", msg.c_str()); }

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1);
  std::vector<std::size_t> cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string unknown_param(const std::string& name) {
  const core::ParamDef* best = nullptr;
  std::size_t best_d = 0;
  for (const auto& d : core::kParamTable) {
    const std::size_t dist = edit_distance(name, d.name);
    if (best == nullptr || dist < best_d) {
      best = &d;
      best_d = dist;
    }
  }
  std::string m = "unknown parameter '" + name + "'";
  if (best != nullptr) m += "; did you mean '" + std::string(best->name) + "'?";
  return m + " ('harmoni ctl param list' shows them all)";
}

// true/false -> Bool, an integer literal -> Int, any other decimal number -> Float; read whole
// (hal/posix/cli_args.hpp): " 5", "0x10", "100abc", "nan" and "inf" are no values.
bool parse_value(const std::string& s, core::ParamValue& v) {
  if (s == "true" || s == "false") {
    v = {core::ParamType::Bool, s == "true" ? 1.0 : 0.0};
    return true;
  }
  std::uint64_t u = 0;
  const bool negative = !s.empty() && s[0] == '-';
  const bool sign = negative || (!s.empty() && s[0] == '+');
  if (hal::cli::parse_u64(sign ? s.substr(1) : s, u) && u <= (1ull << 53)) {
    v = {core::ParamType::Int, negative ? -static_cast<double>(u) : static_cast<double>(u)};
    return true;
  }
  double d = 0.0;
  if (!hal::cli::parse_real(s, d)) return false;
  v = {core::ParamType::Float, d};
  return true;
}

std::string bad_value(const std::string& s, const std::string& name) {
  return "'" + s + "' is not a value for " + name + ": give a number, true or false";
}

// A value as JSON: a bool, an integer or a number (a float that is not finite: null).
Json json_value(const core::ParamDef& d, double v) {
  if (d.type == core::ParamType::Bool) return v != 0.0;
  if (d.type == core::ParamType::Int) return static_cast<long long>(v);
  return v;
}

struct Ctl {
  std::string endpoint = "127.0.0.1:" + std::to_string(hal::link::kDefaultPort);
  std::string key_path;
  bool json = false;
  int timeout_ms = 1000;
  hal::LinkKey key;
  hal::HostLinkClient client;
  std::vector<core::ParamAssignment> values;  // the target's, by kParamTable order

  // Connects, says hello and checks the target runs the same parameter table.
  int connect(bool need_params) {
    std::string e = client.open(endpoint);
    if (!e.empty()) {
      err("--link: " + e);
      return 2;
    }
    client.set_timeout(timeout_ms, 3);
    if (!key_path.empty()) {
      e = key.load(key_path);
      if (!key.warning().empty()) err("warning: " + key.warning());
      if (!e.empty()) {
        err(e);
        return 2;
      }
      client.set_key(&key);
    }
    hal::HelloInfo hi;
    e = client.hello(hi);
    if (!e.empty()) {
      err(e);
      return 1;
    }
    if (hi.param_table_hash != core::param_table_hash()) {
      char b[200];
      std::snprintf(b, sizeof b,
                    "the target's parameter table (hash %08x) differs from this harmoni's "
                    "(%08x): use the harmoni built with that firmware",
                    hi.param_table_hash, core::param_table_hash());
      err(b);
      return 1;
    }
    if (!need_params) return 0;
    std::uint32_t hash = 0;
    e = client.param_values(hash, values);
    if (!e.empty()) {
      err(e);
      return 1;
    }
    return 0;
  }

  double value_of(const core::ParamDef& d) const {
    for (const auto& a : values) {
      if (a.id == d.id) return a.value.value;
    }
    return d.def;
  }

  int apply(const std::vector<core::ParamAssignment>& items) {
    hal::ParamSetReply r;
    const std::string e = client.param_set(items, r);
    if (!e.empty()) {
      if (json) print_json({{"ok", false}, {"error", e}});
      err(e);
      return 1;
    }
    if (!r.result.ok()) {
      if (json) {
        print_json({{"ok", false},
                    {"error", r.reason},
                    {"status", core::param_status_name(r.result.status)}});
      }
      err("refused, nothing changed: " + r.reason);
      return 1;
    }
    // Applied on board but not saved: it is lost at the next start, and the exit status says so.
    const bool lost = r.saved == hal::link::SaveStatus::kFailed;
    if (json) {
      Json changed = Json::object();
      for (const auto& a : items) {
        const core::ParamDef* d = core::find_param(a.id);
        changed[d->name] = json_value(*d, a.value.value);
      }
      Json j = {{"ok", true}, {"frame", r.frame}, {"changed", changed}, {"note", r.note}};
      j["persisted"] = r.saved == hal::link::SaveStatus::kSaved;
      if (lost) j["error"] = "the change will not survive a restart: " + r.save_error;
      print_json(j);
      return lost ? 1 : 0;
    }
    std::printf("applied at frame %" PRIu64 ":", r.frame);
    for (const auto& a : items) {
      const core::ParamDef* d = core::find_param(a.id);
      std::printf(" %s = %s", d->name, param_toml_value(*d, a.value.value).c_str());
    }
    std::printf("\n");
    if (lost) {
      err("the change is applied on board but will not survive a restart: the target could not "
          "save it (" +
          r.save_error + ")");
      return 1;
    }
    if (!r.note.empty()) std::printf("%s\n", r.note.c_str());
    return 0;
  }

  int param_list() {
    if (json) {
      char hash[16];
      std::snprintf(hash, sizeof hash, "%08x", core::param_table_hash());
      Json params = Json::array();
      for (const auto& d : core::kParamTable) {
        params.push_back({{"name", d.name},
                          {"value", json_value(d, value_of(d))},
                          {"default", json_value(d, d.def)},
                          {"min", d.min},
                          {"max", d.max},
                          {"unit", d.unit},
                          {"live", d.live},
                          {"type", core::param_type_name(d.type)}});
      }
      print_json({{"table_hash", hash}, {"params", params}});
      return 0;
    }
    std::printf("%-34s %12s %12s  %-22s %-10s %s\n", "name", "value", "default", "range", "unit",
                "live");
    for (const auto& d : core::kParamTable) {
      const double v = value_of(d);
      char range[64];
      std::snprintf(range, sizeof range, "[%g, %g]", d.min, d.max);
      std::printf("%-34s %12s %12s  %-22s %-10s %s%s\n", d.name, param_toml_value(d, v).c_str(),
                  param_toml_value(d, d.def).c_str(), range, d.unit, d.live ? "yes" : "no",
                  v != d.def ? "  *" : "");
    }
    return 0;
  }

  int param_get(const std::string& name) {
    const core::ParamDef* d = core::find_param(name.c_str());
    if (d == nullptr) {
      err(unknown_param(name));
      return 2;
    }
    const double v = value_of(*d);
    if (json) {
      print_json({{"name", d->name},
                  {"value", json_value(*d, v)},
                  {"default", json_value(*d, d->def)},
                  {"min", d->min},
                  {"max", d->max},
                  {"unit", d->unit},
                  {"live", d->live}});
    } else {
      std::printf("%s = %s %s\n", d->name, param_toml_value(*d, v).c_str(), d->unit);
    }
    return 0;
  }

  int param_save(const std::string& path) {
    // Written beside the target path and renamed over it: a failed save leaves the old file.
    hal::AtomicFile af;
    if (const std::string e = af.open(path); !e.empty()) {
      err(e);
      return 1;
    }
    write_param_toml(af.file(), client.endpoint(),
                     [&](const core::ParamDef& d) { return value_of(d); });
    if (const std::string e = af.commit(); !e.empty()) {
      err(e);
      return 1;
    }
    if (json) {
      print_json({{"ok", true}, {"file", path}, {"params", core::kParamCount}});
    } else {
      std::printf("saved %zu parameters to %s\n", core::kParamCount, path.c_str());
    }
    return 0;
  }

  int param_diff(const std::string& path) {
    std::vector<ParamTomlEntry> entries;
    const std::string e = read_param_toml(path, unknown_param, entries);
    if (!e.empty()) {
      err(e);
      return 2;
    }
    int differ = 0;
    Json differences = Json::array();
    for (const auto& t : entries) {
      const double target = value_of(*t.def);
      if (target == t.value.value) continue;
      if (json) {
        differences.push_back({{"name", t.def->name},
                               {"file", json_value(*t.def, t.value.value)},
                               {"target", json_value(*t.def, target)}});
      } else {
        std::printf("%-34s file %-12s target %s\n", t.def->name,
                    param_toml_value(*t.def, t.value.value).c_str(),
                    param_toml_value(*t.def, target).c_str());
      }
      ++differ;
    }
    if (json) {
      print_json({{"file", path}, {"differences", differences}, {"identical", differ == 0}});
    } else if (differ == 0) {
      std::printf("identical: the target has every value in %s\n", path.c_str());
    } else {
      std::printf("%d of %zu values in %s differ from the target\n", differ, entries.size(),
                  path.c_str());
    }
    return differ ? 1 : 0;
  }

  int param_load(const std::string& path) {
    std::vector<ParamTomlEntry> entries;
    const std::string e = read_param_toml(path, unknown_param, entries);
    if (!e.empty()) {
      err(e);
      return 2;
    }
    std::vector<core::ParamAssignment> changes;
    for (const auto& t : entries) {
      if (value_of(*t.def) == t.value.value) continue;
      changes.push_back({t.def->id, t.value});
    }
    if (changes.empty()) {
      if (json) {
        print_json({{"ok", true}, {"changed", Json::object()}, {"note", "nothing to change"}});
      } else {
        std::printf("nothing to change: the target already has every value in %s\n", path.c_str());
      }
      return 0;
    }
    if (changes.size() > core::kMaxParamBatch) {
      err(path + " changes " + std::to_string(changes.size()) + " parameters; at most " +
          std::to_string(core::kMaxParamBatch) +
          " can change in one all-or-none change: split the file");
      return 2;
    }
    return apply(changes);
  }

  int status() {
    std::vector<hal::StatusEntry> st;
    const std::string e = client.status(st);
    if (!e.empty()) {
      err(e);
      return 1;
    }
    if (json) {
      // Counters as integers, measurements to 3 decimals (not finite: null), text as strings;
      // the real devices' lines as the array "devices".
      Json j = Json::object();
      Json devices = Json::array();
      for (const auto& s : st) {
        if (s.name == "device") {
          devices.push_back(s.text);
        } else if (s.kind == hal::link::StatusKind::kU64) {
          j[s.name] = s.u;
        } else if (s.kind == hal::link::StatusKind::kF64) {
          j[s.name] = rounded(s.f, 3);
        } else {
          j[s.name] = s.text;
        }
      }
      j["devices"] = devices;
      print_json(j);
      return 0;
    }
    for (const auto& s : st) {
      char v[64];
      if (s.kind == hal::link::StatusKind::kU64) {
        std::snprintf(v, sizeof v, "%" PRIu64, s.u);
      } else if (s.kind == hal::link::StatusKind::kF64) {
        std::snprintf(v, sizeof v, "%.3f", s.f);
      }
      const std::string val = s.kind == hal::link::StatusKind::kText ? s.text : std::string(v);
      if (s.name == "fault_flags") {
        std::printf("%-28s 0x%08" PRIx64 "\n", s.name.c_str(), s.u);
      } else {
        std::printf("%-28s %s\n", s.name.c_str(), val.c_str());
      }
    }
    return 0;
  }

  int send_key(const std::string& k) {
    const std::uint8_t keys = k == "g" ? app::kKeyGrasp : app::kKeyDrop;
    std::uint64_t frame = 0;
    const std::string e = client.key(keys, frame);
    if (!e.empty()) {
      if (json) print_json({{"ok", false}, {"error", e}});
      err(e);
      return 1;
    }
    if (json) {
      print_json({{"ok", true}, {"key", k}, {"frame", frame}});
    } else {
      std::printf("key %s delivered to the controller at frame %" PRIu64 "\n", k.c_str(), frame);
    }
    return 0;
  }

  int recover() {
    std::string message;
    const std::string e = client.recover(message);
    if (!e.empty()) {
      if (json) print_json({{"ok", false}, {"error", e}});
      err(e);
      return 1;
    }
    if (json) {
      print_json({{"ok", true}, {"message", message}});
    } else {
      std::printf("%s\n", message.c_str());
    }
    return 0;
  }

  int mode_force(const std::string& m) {
    const std::uint8_t mode = m == "nav" ? 1 : m == "manip" ? 2 : 0;
    if (mode == 0) {
      err("mode force needs nav or manip, got '" + m + "'");
      return 2;
    }
    std::uint64_t frame = 0;
    const std::string e = client.mode_force(mode, frame);
    if (!e.empty()) {
      if (json) print_json({{"ok", false}, {"error", e}});
      err(e);
      return 1;
    }
    if (json) {
      print_json({{"ok", true}, {"mode", m}, {"frame", frame}});
    } else {
      std::printf("mode force %s delivered to the controller at frame %" PRIu64 "\n", m.c_str(),
                  frame);
    }
    return 0;
  }
};

}  // namespace

int cmd_ctl(int argc, char** argv) {
  Ctl c;
  std::vector<std::string> args;
  CLI::App app{kDescription, "harmoni ctl"};
  hal::cli::set_defaults(app);
  app.footer(kCommands);
  app.add_option("--link", c.endpoint, "the target (default 127.0.0.1:47800)")
      ->type_name("ADDR:PORT");
  app.add_option("--key", c.key_path, "the shared key; commands that change anything need it")
      ->type_name("FILE");
  app.add_flag("--json", c.json, "print one JSON object");
  hal::cli::add_ms(app, "--timeout", c.timeout_ms, 10, 60000,
                   "how long to wait for each answer (default 1000)");
  app.add_option("command", args, "the command and its arguments (below)")->type_name("COMMAND");
  if (const int rc = hal::cli::parse(app, argc, argv); rc >= 0) return rc;
  const auto is = [&](std::size_t n, const char* a, const char* b = nullptr) {
    return args.size() >= n && args[0] == a && (b == nullptr || args[1] == b);
  };
  if (is(2, "keygen") && args.size() == 2) {
    bool replaced = false;
    const std::string e = hal::write_new_key(args[1], &replaced);
    if (!e.empty()) {
      err(e);
      return 1;
    }
    std::printf("wrote a new 32-byte key to %s%s\n", args[1].c_str(),
                replaced ? " (replacing a damaged key file that held no key)" : "");
    return 0;
  }
  if (args.empty()) {
    err("give a command ('harmoni ctl --help' lists them)");
    return 2;
  }
  // Check the command's shape before touching the network.
  std::vector<core::ParamAssignment> set_items;
  if (is(2, "param", "set")) {
    if (args.size() < 4 || args.size() % 2 != 0) {
      err("param set needs NAME VALUE pairs");
      return 2;
    }
    for (std::size_t i = 2; i + 1 < args.size(); i += 2) {
      const core::ParamDef* d = core::find_param(args[i].c_str());
      if (d == nullptr) {
        err(unknown_param(args[i]) + "; nothing was changed");
        return 2;
      }
      core::ParamValue v;
      if (!parse_value(args[i + 1], v)) {
        err(bad_value(args[i + 1], args[i]) + "; nothing was changed");
        return 2;
      }
      set_items.push_back({d->id, v});
    }
  } else if (is(2, "param", "get") || is(2, "param", "diff") || is(2, "param", "save") ||
             is(2, "param", "load")) {
    if (args.size() != 3) {
      err("param " + args[1] + " takes one argument");
      return 2;
    }
    if (args[1] == "get" && core::find_param(args[2].c_str()) == nullptr) {
      err(unknown_param(args[2]));
      return 2;
    }
  } else if (is(2, "param", "list") || is(1, "status") || is(1, "watch") || is(1, "recover")) {
    if (args.size() != (args[0] == "param" ? 2u : 1u)) {
      err("too many arguments");
      return 2;
    }
  } else if (is(1, "key")) {
    if (args.size() != 2 || (args[1] != "o" && args[1] != "g")) {
      err("key takes o (drop) or g (grasp)" +
          (args.size() == 2 ? ", not '" + args[1] + "'" : std::string()));
      return 2;
    }
  } else if (is(2, "mode", "force")) {
    if (args.size() != 3 || (args[2] != "nav" && args[2] != "manip")) {
      err("mode force takes nav|manip" + (args.size() == 3 ? ", not '" + args[2] + "'" : ""));
      return 2;
    }
  } else {
    std::string what;
    for (const auto& a : args) what += (what.empty() ? "" : " ") + a;
    err("unknown command '" + what + "' ('harmoni ctl --help' lists them)");
    return 2;
  }
  const bool need_params = args[0] == "param" && args[1] != "set";
  const int rc = c.connect(need_params);
  if (rc != 0) return rc;
  if (args[0] == "status") return c.status();
  if (args[0] == "watch") return ctl_watch(c.client, c.json);
  if (args[0] == "key") return c.send_key(args[1]);
  if (args[0] == "recover") return c.recover();
  if (args[0] == "mode") return c.mode_force(args[2]);
  if (args[1] == "list") return c.param_list();
  if (args[1] == "get") return c.param_get(args[2]);
  if (args[1] == "set") return c.apply(set_items);
  if (args[1] == "diff") return c.param_diff(args[2]);
  if (args[1] == "save") return c.param_save(args[2]);
  return c.param_load(args[2]);
}

HARMONI_CLI_COMMAND("ctl", cmd_ctl, "talk to harmoni-fw or harmoni sim --link over the host link");

}  // namespace harmoni::cli
