#pragma once
// Command-line parsing shared by harmoni-fw and every `harmoni` command (CLI11, header-only, so
// it builds for the aarch64 target too). One convention everywhere: a bad argument gets one
// sentence on stderr, "PROGRAM: what was wrong" naming the flag and the bad value, and exit
// status 2; --help prints the usage on stdout and exits 0. A flag given twice takes its last
// value, as the hand-written parsers did.
#include <CLI/CLI.hpp>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "hal/posix/link_setup.hpp"

namespace harmoni::hal::cli {

// A refused value whose message is the whole sentence. Thrown from a check, it leaves the parse
// as it is (CLI11 would otherwise prefix its own "--flag: " to a validator's message).
class BadValue : public CLI::ParseError {
 public:
  explicit BadValue(const std::string& msg) : CLI::ParseError("BadValue", msg, 2) {}
};

// The project's defaults for a new App: last value wins, no "--flag=value" for plain flags.
inline void set_defaults(CLI::App& app) {
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.option_defaults()->disable_flag_override();
}

// An option given with an empty value ("--log ''", "--log="): "FLAG needs a value, got an empty
// one". A flag without a value (--json) is not one of them.
inline void refuse_empty_values(const CLI::App& app) {
  for (const CLI::Option* o : app.get_options()) {
    if (!o->nonpositional() || o->get_type_size_min() == 0 || o->count() == 0) continue;
    for (const std::string& v : o->results()) {
      if (v.empty()) throw BadValue(o->get_name() + " needs a value, got an empty one");
    }
  }
}

// Parses args (without the program or command name). Returns -1 when the caller goes on, or
// the exit status: 0 after --help (usage printed), 2 after a bad argument (one line printed).
inline int parse(CLI::App& app, const std::vector<std::string>& args) {
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 pops from the back
  try {
    app.parse(reversed);
    refuse_empty_values(app);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);  // the selected subcommand's help, if one was named
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::fputs(app.help("", CLI::AppFormatMode::All).c_str(), stdout);
    return 0;
  } catch (const CLI::ParseError& e) {
    std::string msg = e.what();
    // "--seed: 1 required N missing" (the flag was the last argument) reads "--seed needs a
    // value (N)".
    const std::size_t colon = msg.find(": 1 required ");
    if (dynamic_cast<const CLI::ArgumentMismatch*>(&e) != nullptr && colon != std::string::npos &&
        msg.size() > 8 && msg.compare(msg.size() - 8, 8, " missing") == 0) {
      const std::size_t type_at = colon + 13;
      msg = msg.substr(0, colon) + " needs a value (" +
            msg.substr(type_at, msg.size() - 8 - type_at) + ")";
    }
    // CLI11 starts its sentences with a capital ("The following argument ..."); the project's
    // messages follow "PROGRAM: " in lower case.
    if (msg.size() > 1 && std::isupper(static_cast<unsigned char>(msg[0])) &&
        !std::isupper(static_cast<unsigned char>(msg[1]))) {
      msg[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(msg[0])));
    }
    std::fprintf(stderr, "%s: %s\n", app.get_name().c_str(), msg.c_str());
    return 2;
  }
  return -1;
}

inline int parse(CLI::App& app, int argc, char** argv) {
  return parse(app, std::vector<std::string>(argv, argv + argc));
}

// A whole number 0..2^64-1 in decimal ("-1", "1e3", "0x10" and out-of-range values refused;
// CLI11's own unsigned conversion would read "-1" as 2^64-1 and "010" as octal).
inline bool parse_u64(const std::string& s, std::uint64_t& out) {
  if (s.empty()) return false;
  for (const char c : s) {
    if (c < '0' || c > '9') return false;
  }
  char* end = nullptr;
  errno = 0;
  out = std::strtoull(s.c_str(), &end, 10);
  return errno == 0 && *end == '\0';
}

// A decimal number as a person writes it: [+-]digits[.digits][e[+-]digits], or .5; nothing
// around it. No hex ("0x10"), no "inf" or "nan", no spaces (strtod takes all three).
inline bool is_decimal(const std::string& s) {
  std::size_t i = 0;
  const auto digits = [&s, &i] {
    const std::size_t from = i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i;
    return i - from;
  };
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t n = digits();
  if (i < s.size() && s[i] == '.') {
    ++i;
    n += digits();
  }
  if (n == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == s.size();
}

// A finite decimal number (is_decimal), read whole: "100abc", " 5", "0x10", "nan", "1e999"
// refused.
inline bool parse_real(const std::string& s, double& out) {
  if (!is_decimal(s)) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (errno == ERANGE || *end != '\0' || !std::isfinite(v)) return false;
  out = v;
  return true;
}

// --seed N and the like: "FLAG needs a whole number, got 'TEXT'".
inline CLI::Option* add_u64(CLI::App& app, const std::string& flag, std::uint64_t& out,
                            const std::string& help) {
  return app
      .add_option_function<std::string>(
          flag,
          [&out, flag](const std::string& v) {
            if (!parse_u64(v, out)) throw BadValue(flag + " needs a whole number, got '" + v + "'");
          },
          help)
      ->type_name("N");
}

// A duration in seconds, checked by hal::parse_duration_s (0 < s <= 86400): --linger.
inline CLI::Option* add_duration(CLI::App& app, const std::string& flag, double& out_s,
                                 const std::string& help) {
  return app
      .add_option_function<std::string>(
          flag,
          [&out_s, flag](const std::string& v) {
            if (!is_decimal(v) || !parse_duration_s(v.c_str(), out_s)) {
              throw BadValue(flag + " needs seconds (0 < s <= 86400), got '" + v + "'");
            }
          },
          help)
      ->type_name("S");
}

// A run length in seconds, checked by hal::parse_run_length_s (at least one 1 ms frame).
inline CLI::Option* add_run_length(CLI::App& app, const std::string& flag, double& out_s,
                                   const std::string& help) {
  return app
      .add_option_function<std::string>(
          flag,
          [&out_s, flag](const std::string& v) {
            if (!is_decimal(v) || !parse_run_length_s(v.c_str(), out_s)) {
              throw BadValue(flag +
                             " needs a duration in seconds (0.001 <= s <= 86400: at least one "
                             "frame), got '" +
                             v + "'");
            }
          },
          help)
      ->type_name("SECONDS");
}

// Milliseconds lo..hi, e.g. --timeout: "FLAG needs milliseconds (LO..HI), got 'TEXT'".
inline CLI::Option* add_ms(CLI::App& app, const std::string& flag, int& out_ms, long lo, long hi,
                           const std::string& help) {
  return app
      .add_option_function<std::string>(
          flag,
          [&out_ms, flag, lo, hi](const std::string& v) {
            std::uint64_t ms = 0;
            if (!parse_u64(v, ms) || ms < static_cast<std::uint64_t>(lo) ||
                ms > static_cast<std::uint64_t>(hi)) {
              throw BadValue(flag + " needs milliseconds (" + std::to_string(lo) + ".." +
                             std::to_string(hi) + "), got '" + v + "'");
            }
            out_ms = static_cast<int>(ms);
          },
          help)
      ->type_name("MS");
}

}  // namespace harmoni::hal::cli
