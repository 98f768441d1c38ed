// The command-line conventions of harmoni-fw and every harmoni command (hal/posix/cli_args.hpp):
// a bad argument is one line naming the flag and the value, exit status 2; --help exits 0. And
// the --json output (host/cli/json_out.hpp): valid JSON whatever the strings and numbers hold.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "hal/sim/scenario.hpp"
#include "host/cli/json_out.hpp"
#include "tests/host/e2e_util.hpp"

namespace harmoni::e2e {
namespace {

struct Outcome {
  int rc = -1;
  std::string out;  // stdout alone
  std::string err;
};

// Runs `BIN ARGS` through the shell with stdout and stderr apart.
Outcome run(const std::string& bin, const std::string& args) {
  const std::string err_path = temp_dir() + "/cli_args_stderr.txt";
  const RunResult res = run_shell("timeout 60 " + bin + " " + args + " 2>" + err_path);
  Outcome r;
  r.rc = res.rc;
  r.out = res.out;
  r.err = read_text(err_path);
  return r;
}
Outcome fw(const std::string& args) { return run(HARMONI_FW_BIN, args); }
Outcome tool(const std::string& args) { return run(HARMONI_CLI_BIN, args); }

const std::vector<std::string> kCommands = {"ctl",    "hunter-emu", "kin", "log",
                                            "params", "replay",     "sim", "trace"};

// One refusal: exit status 2, nothing on stdout, one line on stderr holding every `want`.
void expect_refused(const Outcome& r, const std::string& what,
                    const std::vector<std::string>& want) {
  EXPECT_EQ(r.rc, 2) << what << "\n" << r.out << r.err;
  EXPECT_EQ(r.out, "") << what;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << ": " << r.err;
  for (const auto& w : want) EXPECT_NE(r.err.find(w), std::string::npos) << what << ": " << r.err;
}

TEST(CliArgs, FirmwareRefusesANegativeSeedAsHarmoniSimDoes) {
  // strtoull (and CLI11's unsigned conversion) read "-1" as 2^64-1: it must be refused.
  expect_refused(fw("--synthetic 0.01 --seed -1"), "harmoni-fw --seed -1",
                 {"harmoni-fw: ", "--seed", "'-1'"});
  expect_refused(fw("--synthetic 0.01 --seed=-1"), "harmoni-fw --seed=-1", {"--seed", "'-1'"});
  expect_refused(fw("--synthetic 0.01 --seed 18446744073709551616"), "harmoni-fw --seed 2^64",
                 {"--seed", "'18446744073709551616'"});
  expect_refused(fw("--synthetic 0.01 --seed 0x10"), "harmoni-fw --seed 0x10",
                 {"--seed", "'0x10'"});
  // One sentence for one mistake, whichever program.
  const Outcome f = fw("--synthetic 0.01 --seed -1");
  const Outcome s = tool("sim --seed -1");
  const Outcome t = tool("trace synth --frames 10 --seed -1 -o x.trace");
  expect_refused(s, "harmoni sim --seed -1", {"harmoni sim: "});
  expect_refused(t, "harmoni trace --seed -1", {"harmoni trace: "});
  EXPECT_EQ(f.err.substr(f.err.find(':')), s.err.substr(s.err.find(':')));
  EXPECT_EQ(s.err.substr(s.err.find(':')), t.err.substr(t.err.find(':')));
  // A decimal seed with a leading zero is decimal, not octal: seed 010 is seed 10.
  const Outcome ten = fw("--synthetic 0.01 --seed 010");
  EXPECT_EQ(ten.rc, 0) << ten.out << ten.err;
}

TEST(CliArgs, AnUnknownFlagNamesItself) {
  expect_refused(fw("--synthetic 1 --no-such-flag"), "harmoni-fw", {"--no-such-flag"});
  for (const auto& c : kCommands) {
    std::string args = c + " --no-such-flag";
    if (c == "kin") args = "kin fk --q 0,0,0,0,0,0,0 --no-such-flag";
    if (c == "trace") args = "trace synth --frames 1 -o x.trace --no-such-flag";
    if (c == "ctl") args = "ctl --no-such-flag status";
    expect_refused(tool(args), "harmoni " + args, {"harmoni " + c + ": ", "--no-such-flag"});
  }
  expect_refused(tool("--no-such-flag"), "harmoni --no-such-flag", {"--no-such-flag"});
  expect_refused(tool("no-such-command"), "harmoni no-such-command", {"'no-such-command'"});
}

TEST(CliArgs, AMissingValueNamesTheFlag) {
  // The flag is the last argument, so its value is missing.
  expect_refused(fw("--synthetic 1 --seed"), "harmoni-fw --seed", {"--seed needs a value"});
  expect_refused(fw("--replay"), "harmoni-fw --replay", {"--replay needs a value"});
  for (const std::string& args :
       {std::string("sim --log"), std::string("sim --linger"), std::string("ctl status --link"),
        std::string("kin fk --q"), std::string("log download -o"),
        std::string("replay t.trace --out"), std::string("trace synth --frames"),
        std::string("hunter-emu --can")}) {
    const std::string flag = args.substr(args.rfind(' ') + 1);
    const std::string cmd = args.substr(0, args.find(' '));
    expect_refused(tool(args), "harmoni " + args,
                   {"harmoni " + cmd + ": ", flag + " needs a value"});
  }
}

TEST(CliArgs, BadDurationsAreRefusedByTheSharedChecks) {
  // hal::parse_run_length_s: at least one frame; hal::parse_duration_s: 0 < s <= 86400.
  expect_refused(fw("--synthetic 0.0005"), "harmoni-fw --synthetic 0.0005",
                 {"--synthetic", "'0.0005'", "at least one frame"});
  expect_refused(fw("--jitter-test abc"), "harmoni-fw --jitter-test abc",
                 {"--jitter-test", "'abc'"});
  expect_refused(fw("--synthetic 1 --linger 0"), "harmoni-fw --linger 0", {"--linger", "'0'"});
  expect_refused(tool("sim --max-time 0.0005"), "harmoni sim --max-time 0.0005",
                 {"--max-time", "'0.0005'", "at least one frame"});
  expect_refused(tool("sim --linger 1e9"), "harmoni sim --linger 1e9", {"--linger", "'1e9'"});
  expect_refused(tool("ctl --timeout 5 status"), "harmoni ctl --timeout 5", {"--timeout", "'5'"});
  expect_refused(tool("log --timeout 99999 download -o x"), "harmoni log --timeout 99999",
                 {"--timeout", "'99999'"});
}

// Numbers are read whole and range-checked everywhere: one row per program, flag and bad value,
// each refused with the flag and the value named (issue 18).
TEST(CliArgs, NumbersAreReadWholeAndRangeChecked) {
  struct Row {
    bool fw;           // harmoni-fw, else harmoni
    std::string args;  // the whole command line after the program
    std::string want;  // in the one line on stderr
  };
  const std::vector<Row> rows = {
      {true, "--synthetic ' 1'", "' 1'"},    // strtod skips leading spaces
      {true, "--synthetic 0x10", "'0x10'"},  // strtod reads hex
      {true, "--synthetic 1abc", "'1abc'"},
      {true, "--synthetic nan", "'nan'"},
      {true, "--synthetic inf", "'inf'"},
      {true, "--synthetic 1 --linger ' 2'", "--linger"},
      {false, "sim --max-time 5s", "'5s'"},
      {false, "sim --max-time 0x1p3", "'0x1p3'"},
      {false, "sim --seed 7.5", "'7.5'"},    // not silently 7
      {false, "sim --seed ' -1'", "' -1'"},  // not 2^64-1
      {false, "sim --seed 100abc", "'100abc'"},
      {false, "trace synth --frames 7.5 -o x.trace", "'7.5'"},
      {false, "trace synth --frames nan -o x.trace", "'nan'"},
      {false, "trace synth --frames ' 5' -o x.trace", "' 5'"},
      {false, "hunter-emu --can vcan0 --seconds ' 5'", "' 5'"},
      {false, "hunter-emu --can vcan0 --seconds 0x10", "'0x10'"},
      {false, "hunter-emu --can vcan0 --seconds nan", "'nan'"},
      {false, "kin fk --q 0,0,0,0,0,0,0x1", "'0x1'"},
      {false, "kin fk --q 0,0,0,0,0,0,nan", "'nan'"},
      {false, "kin fk --q 0,0,0,0,0,0,1e999", "'1e999'"},
      {false, "ctl --timeout 10.5 status", "'10.5'"},
      {false, "ctl --timeout ' 100' status", "' 100'"},
      {false, "ctl param set log.cycle_divider 0x10", "'0x10'"},
      {false, "ctl param set log.cycle_divider ' 5'", "' 5'"},
      {false, "ctl param set log.cycle_divider 100abc", "'100abc'"},
      {false, "ctl param set log.cycle_divider nan", "'nan'"},
      {false, "ctl param set log.cycle_divider inf", "'inf'"},
      {false, "ctl param set log.cycle_divider 1e999", "'1e999'"},
  };
  for (const Row& r : rows) {
    const std::string cmd = r.fw ? "harmoni-fw" : "harmoni " + r.args.substr(0, r.args.find(' '));
    expect_refused(r.fw ? fw(r.args) : tool(r.args), cmd + " " + r.args, {cmd + ": ", r.want});
  }
}

TEST(CliArgs, EmptyValuesAreRefusedNamingTheFlag) {
  for (const std::string& args :
       {std::string("sim --log ''"), std::string("sim --trace ''"),
        std::string("sim --scenario ''"), std::string("sim --robot ''"),
        std::string("replay t.trace --out ''"), std::string("trace synth --frames 5 -o ''"),
        std::string("log csv x.hlog -o ''"), std::string("ctl --link '' status"),
        std::string("kin fk --q ''"), std::string("hunter-emu --can ''")}) {
    const std::string cmd = args.substr(0, args.find(' '));
    std::string flag = args.substr(0, args.find(" ''"));
    flag = flag.substr(flag.rfind(' ') + 1);
    expect_refused(tool(args), "harmoni " + args,
                   {"harmoni " + cmd + ": ", flag + " needs a value, got an empty one"});
  }
  expect_refused(fw("--synthetic 1 --log ''"), "harmoni-fw --log ''",
                 {"--log needs a value, got an empty one"});
  expect_refused(fw("--replay ''"), "harmoni-fw --replay ''",
                 {"--replay needs a value, got an empty one"});
}

TEST(CliArgs, FlagsThatDoNothingInTheChosenModeAreRefused) {
  const std::vector<std::pair<std::string, std::string>> tool_rows = {
      {"sim --write-map m.yaml --log x.hlog", "--log does nothing with it"},
      {"sim --write-map m.yaml --max-time 5", "--max-time does nothing with it"},
      {"sim --write-map m.yaml --seed 3", "--seed does nothing with it"},
      {"sim --fast", "--fast only matters with --link"},
      {"log info x.hlog --link 127.0.0.1:1", "--link goes with log download, not log info"},
      {"log csv x.hlog -o d --timeout 50", "--timeout goes with log download, not log csv"},
      {"log info x.hlog -o out.txt", "-o goes with csv, report and download"},
  };
  for (const auto& [args, want] : tool_rows) {
    const std::string cmd = args.substr(0, args.find(' '));
    expect_refused(tool(args), "harmoni " + args, {"harmoni " + cmd + ": ", want});
  }
  expect_refused(fw("--replay t.trace --seed 3"), "harmoni-fw --replay --seed",
                 {"--seed goes with --synthetic"});
  expect_refused(fw("--jitter-test 1 --seed 3"), "harmoni-fw --jitter-test --seed",
                 {"--seed goes with --synthetic"});
  expect_refused(fw("--jitter-test 1 --log x.hlog"), "harmoni-fw --jitter-test --log",
                 {"--jitter-test", "drop --log"});
}

TEST(CliArgs, HelpListsTheCommandsAndEveryCommandsHelpExitsZero) {
  for (const std::string& args : {std::string("--help"), std::string("-h"), std::string("help")}) {
    const Outcome top = tool(args);
    EXPECT_EQ(top.rc, 0) << args << ": " << top.err;
    EXPECT_EQ(top.err, "");
    for (const auto& c : kCommands) {
      EXPECT_NE(top.out.find("  " + c + " "), std::string::npos) << c << " in\n" << top.out;
    }
  }
  for (const auto& c : kCommands) {
    for (const std::string& h : {std::string(" --help"), std::string(" -h")}) {
      const Outcome r = tool(c + h);
      EXPECT_EQ(r.rc, 0) << c << h << ": " << r.err;
      EXPECT_EQ(r.err, "") << c << h;
      EXPECT_NE(r.out.find("Usage: harmoni " + c), std::string::npos) << c << h << ":\n" << r.out;
    }
  }
  const Outcome f = fw("--help");
  EXPECT_EQ(f.rc, 0) << f.err;
  EXPECT_EQ(f.err, "");
  for (const char* flag : {"--jitter-test", "--replay", "--synthetic", "--seed", "--log", "--link",
                           "--key", "--params", "--linger"}) {
    EXPECT_NE(f.out.find(flag), std::string::npos) << flag << " in\n" << f.out;
  }
}

TEST(JsonOutput, NonFiniteNumbersAreNullAndStringsAreEscaped) {
  cli::Json j;
  j["nan"] = std::numeric_limits<double>::quiet_NaN();
  j["inf"] = std::numeric_limits<double>::infinity();
  j["rounded"] = cli::rounded(0.123456, 3);
  j["text"] = std::string("a\"b\\c\nd\xff");  // the last byte is not UTF-8
  const std::string text = cli::json_text(j);
  EXPECT_EQ(text.find('\n'), std::string::npos) << "one line: " << text;
  const auto back = nlohmann::json::parse(text);
  EXPECT_TRUE(back["nan"].is_null());
  EXPECT_TRUE(back["inf"].is_null());
  EXPECT_EQ(back["rounded"].get<double>(), 0.123);
  EXPECT_EQ(back["text"], "a\"b\\c\nd\xEF\xBF\xBD");  // U+FFFD
}

// The sim summary printed the scenario's name (and the outcome) unescaped.
TEST(JsonOutput, AScenarioNameWithAQuoteAndABackslashRoundTrips) {
  std::istringstream paper(
      read_text(std::string(HARMONI_SOURCE_DIR) + "/hal/sim/scenarios/paper.toml"));
  std::string toml;
  std::string line;
  while (std::getline(paper, line)) {
    if (line.rfind("name = ", 0) == 0) line = R"(name = "the \"odd\" room \\ one")";
    if (line == "[map]" || line.rfind("yaml = ", 0) == 0) continue;  // rasterise the walls
    toml += line + "\n";
  }
  const std::string file = temp_dir() + "/odd_name.toml";
  write_text(file, toml);
  hal::Scenario sc;
  ASSERT_EQ(hal::load_scenario(file, sc), "");
  ASSERT_NE(sc.name.find('"'), std::string::npos) << sc.name;
  ASSERT_NE(sc.name.find('\\'), std::string::npos) << sc.name;
  const Outcome r = tool("sim --quiet --json --max-time 0.05 --scenario " + file);
  EXPECT_EQ(r.rc, 1) << r.err;  // not completed in 50 ms
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["scenario"], sc.name);
  EXPECT_EQ(j["completed"], false);
  EXPECT_TRUE(j["outcome"].is_string());
  EXPECT_TRUE(j["frames"].is_number_unsigned());
  EXPECT_TRUE(j["nav_time_s"].is_number());
}

// ctl's JSON names the file it wrote: a name with a quote, a backslash and a newline.
TEST(JsonOutput, ACtlFileNameWithAQuoteABackslashAndANewlineRoundTrips) {
  Target target(TargetKind::kFirmware);
  ASSERT_TRUE(target.start(20, "")) << target.output();
  const std::string path = temp_dir() + "/say \"hi\" \\ to\nme.toml";
  const Outcome r = tool("ctl " + target.link() + " --json param save '" + path + "'");
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["ok"], true);
  EXPECT_EQ(j["file"], path);
  EXPECT_FALSE(read_text(path).empty());
  const Outcome d = tool("ctl " + target.link() + " --json param diff '" + path + "'");
  EXPECT_EQ(d.rc, 0) << d.out << d.err;
  const auto dj = nlohmann::json::parse(d.out);
  EXPECT_EQ(dj["file"], path);
  EXPECT_EQ(dj["identical"], true);
  EXPECT_TRUE(dj["differences"].empty());
}

}  // namespace
}  // namespace harmoni::e2e
