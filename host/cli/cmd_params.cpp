// harmoni params [--json]: the firmware's parameter table, as compiled into this build.
#include <cmath>
#include <cstdio>

#include "firmware/core/params.hpp"
#include "hal/posix/cli_args.hpp"
#include "host/cli/commands.hpp"
#include "host/cli/json_out.hpp"

namespace harmoni::cli {

namespace {

// An int or bool parameter's numbers as JSON integers (20, not 20.0), a float's as they are.
Json number(const core::ParamDef& d, double v) {
  if (d.type != core::ParamType::Float && std::isfinite(v)) return static_cast<long long>(v);
  return v;
}

}  // namespace

int cmd_params(int argc, char** argv) {
  bool json = false;
  CLI::App app{"harmoni params: the parameter table compiled into this build.", "harmoni params"};
  hal::cli::set_defaults(app);
  app.add_flag("--json", json, "print one JSON object (min and max that are infinite: null)");
  if (const int rc = hal::cli::parse(app, argc, argv); rc >= 0) return rc;
  if (json) {
    char hash[16];
    std::snprintf(hash, sizeof hash, "%08x", core::param_table_hash());
    Json params = Json::array();
    for (const auto& d : core::kParamTable) {
      Json p;
      p["id"] = static_cast<unsigned>(d.id);
      p["name"] = d.name;
      p["type"] = core::param_type_name(d.type);
      p["default"] = number(d, d.def);
      p["min"] = number(d, d.min);
      p["max"] = number(d, d.max);
      p["unit"] = d.unit;
      p["live"] = d.live;
      p["description"] = d.description;
      params.push_back(p);
    }
    Json j;
    j["table_hash"] = hash;
    j["params"] = params;
    print_json(j);
    return 0;
  }
  std::printf("%-4s %-30s %-6s %10s %10s %10s %-10s %-4s %s\n", "id", "name", "type", "default",
              "min", "max", "unit", "live", "description");
  for (const auto& d : core::kParamTable) {
    std::printf("%-4u %-30s %-6s %10g %10g %10g %-10s %-4s %s\n", static_cast<unsigned>(d.id),
                d.name, core::param_type_name(d.type), d.def, d.min, d.max, d.unit,
                d.live ? "yes" : "no", d.description);
  }
  return 0;
}

HARMONI_CLI_COMMAND("params", cmd_params, "list the firmware's parameter table");

}  // namespace harmoni::cli
