// harmoni: the host CLI. Subcommands live in cmd_*.cpp, one file each, and register themselves;
// main picks the command (CLI11) and hands it the rest of the arguments to parse itself.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "hal/common/atomic_file.hpp"
#include "hal/posix/cli_args.hpp"
#include "host/cli/commands.hpp"

namespace harmoni::cli {
namespace {
Command g_commands[kMaxCommands];
std::size_t g_count = 0;
}  // namespace

bool register_command(const char* name, CommandFn fn, const char* summary) {
  if (g_count == kMaxCommands) return false;
  g_commands[g_count++] = Command{name, fn, summary};
  std::sort(g_commands, g_commands + g_count,
            [](const Command& a, const Command& b) { return std::strcmp(a.name, b.name) < 0; });
  return true;
}
const Command* commands() { return g_commands; }
std::size_t command_count() { return g_count; }

}  // namespace harmoni::cli

namespace {

int run_command(int argc, char** argv) {
  namespace cli = harmoni::cli;
  CLI::App app{"harmoni: the HARMONI host CLI.", "harmoni"};
  harmoni::hal::cli::set_defaults(app);
  app.require_subcommand(1);
  app.footer("'harmoni COMMAND --help' describes one command.");
  for (std::size_t i = 0; i < cli::command_count(); ++i) {
    // Everything after the command's name is the command's own to parse (cmd_*.cpp).
    CLI::App* sub = app.add_subcommand(cli::commands()[i].name, cli::commands()[i].summary);
    sub->prefix_command();
    sub->set_help_flag();
  }
  if (argc < 2) {
    std::fprintf(stderr, "harmoni: give a command ('harmoni --help' lists them)\n");
    return 2;
  }
  const auto known = [](const char* name) {
    for (std::size_t i = 0; i < cli::command_count(); ++i) {
      if (std::strcmp(cli::commands()[i].name, name) == 0) return true;
    }
    return false;
  };
  if (std::strcmp(argv[1], "help") == 0) {  // as --help
    std::fputs(app.help().c_str(), stdout);
    return 0;
  }
  if (argv[1][0] != '-' && !known(argv[1])) {
    std::fprintf(stderr, "harmoni: unknown command '%s' ('harmoni --help' lists them)\n", argv[1]);
    return 2;
  }
  if (argv[1][0] == '-' && std::strcmp(argv[1], "--help") != 0 && std::strcmp(argv[1], "-h") != 0) {
    std::fprintf(
        stderr,
        "harmoni: unknown option '%s': give a command first ('harmoni --help' lists them)\n",
        argv[1]);
    return 2;
  }
  if (const int rc = harmoni::hal::cli::parse(app, argc - 1, argv + 1); rc >= 0) return rc;
  const CLI::App* sub = app.get_subcommands().front();
  std::vector<std::string> rest = sub->remaining();
  std::vector<char*> args;
  for (std::string& a : rest) args.push_back(a.data());
  args.push_back(nullptr);
  for (std::size_t i = 0; i < cli::command_count(); ++i) {
    const auto& c = cli::commands()[i];
    if (sub->get_name() == c.name) return c.fn(static_cast<int>(rest.size()), args.data());
  }
  return 2;  // not reached: every subcommand is a registered command
}

}  // namespace

// What a command printed must have reached stdout: a failed write is never exit status 0.
int main(int argc, char** argv) {
  return harmoni::hal::check_stdout_at_exit("harmoni", run_command(argc, argv));
}
