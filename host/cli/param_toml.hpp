#pragma once
// The parameter files of `harmoni ctl param diff|load|save`: TOML, one [section] per name prefix
// and `name = value` lines (true/false, integers, floats), read with toml++ (hal/common/
// toml_fields.hpp). Not the target's persisted parameter file, which is binary (hal/posix).
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "firmware/core/params.hpp"

namespace harmoni::cli {

struct ParamTomlEntry {
  const core::ParamDef* def = nullptr;
  core::ParamValue value;  // Bool for true/false, Int for an integer, Float for any other number
  int line = 0;
};

// Reads the file's values in file order; returns "" or an error naming the file, the line and
// the field ("FILE:LINE: what is wrong"). `unknown(name)` words the error for a name the
// parameter table does not have. Nothing is returned in `out` on error.
std::string read_param_toml(const std::string& path,
                            const std::function<std::string(const std::string&)>& unknown,
                            std::vector<ParamTomlEntry>& out);
// The same for a file's text (`path` names it in the errors); no file access.
std::string parse_param_toml(const std::string& text, const std::string& path,
                             const std::function<std::string(const std::string&)>& unknown,
                             std::vector<ParamTomlEntry>& out);

// Every parameter of the table with its value and, above it, a comment with its description,
// range and unit; the first line names where the values came from (`source`) and the table's
// hash.
void write_param_toml(std::FILE* f, const std::string& source,
                      const std::function<double(const core::ParamDef&)>& value_of);

// A value as a TOML literal that reads back as the same type and value: a Float keeps its
// decimal point ("2.0"), the shortest of %.15g / %.17g that reads back exactly.
std::string param_toml_value(const core::ParamDef& d, double v);

}  // namespace harmoni::cli
