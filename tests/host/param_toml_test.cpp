// `harmoni ctl param diff|load|save` files (host/cli/param_toml.hpp): what save writes reads back
// value for value and type for type; a bad file's error names the file, the line and the field.
#include "host/cli/param_toml.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace harmoni::cli {
namespace {

std::string temp_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "harmoni_param_toml_" + name;
  std::ofstream(path) << text;
  return path;
}

std::string unknown(const std::string& name) { return "no parameter '" + name + "'"; }

// A parameter of each type, and its section and last name part.
const core::ParamDef& first_of(core::ParamType type) {
  for (const auto& d : core::kParamTable) {
    if (d.type == type) return d;
  }
  ADD_FAILURE() << "no parameter of this type";
  return core::kParamTable[0];
}
std::string section(const core::ParamDef& d) {
  const std::string n = d.name;
  return n.substr(0, n.rfind('.'));
}
std::string leaf(const core::ParamDef& d) {
  const std::string n = d.name;
  return n.substr(n.rfind('.') + 1);
}

TEST(ParamToml, WhatSaveWritesReadsBackValueForValueAndTypeForType) {
  // Values other than the defaults (ranges are the target's to check, not the file's): the
  // midpoint, cut to a whole number for an Int and for every third Float (so "2.0" must read
  // back as a Float), and the other bool.
  auto value_of = [](const core::ParamDef& d) {
    if (d.type == core::ParamType::Bool) return d.def != 0.0 ? 0.0 : 1.0;
    const double mid = d.min + (d.max - d.min) / 2;
    return d.type == core::ParamType::Int || d.id % 3 == 0
               ? static_cast<double>(static_cast<long long>(mid))
               : mid;
  };
  const std::string path = ::testing::TempDir() + "harmoni_param_toml_saved.toml";
  std::FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  write_param_toml(f, "127.0.0.1:47800", value_of);
  std::fclose(f);
  std::vector<ParamTomlEntry> entries;
  ASSERT_EQ(read_param_toml(path, unknown, entries), "");
  ASSERT_EQ(entries.size(), core::kParamCount);
  std::vector<bool> seen(core::kParamCount, false);
  int last_line = 0;
  for (const ParamTomlEntry& e : entries) {
    ASSERT_NE(e.def, nullptr);
    const auto k = static_cast<std::size_t>(e.def - core::kParamTable);
    EXPECT_FALSE(seen[k]) << e.def->name;
    seen[k] = true;
    EXPECT_EQ(e.value.type, e.def->type) << e.def->name;
    EXPECT_EQ(e.value.value, value_of(*e.def)) << e.def->name;
    EXPECT_GT(e.line, last_line) << "file order";
    last_line = e.line;
  }
}

TEST(ParamToml, ValuesAreReadInFileOrderWithTheirTypes) {
  const core::ParamDef& fl = first_of(core::ParamType::Float);
  const core::ParamDef& in = first_of(core::ParamType::Int);
  const core::ParamDef& bo = first_of(core::ParamType::Bool);
  // Written against the alphabet (toml++ keeps tables sorted) and as dotted root keys.
  const std::string text =
      std::string(in.name) + " = 7\n" + bo.name + " = false\n" + fl.name + " = 1e-1\n";
  std::vector<ParamTomlEntry> e;
  ASSERT_EQ(read_param_toml(temp_file("order.toml", text), unknown, e), "");
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].def, &in);
  EXPECT_EQ(e[0].value.type, core::ParamType::Int);
  EXPECT_EQ(e[0].value.value, 7.0);
  EXPECT_EQ(e[0].line, 1);
  EXPECT_EQ(e[1].def, &bo);
  EXPECT_EQ(e[1].value.type, core::ParamType::Bool);
  EXPECT_EQ(e[1].value.value, 0.0);
  EXPECT_EQ(e[2].def, &fl);
  EXPECT_EQ(e[2].value.type, core::ParamType::Float);
  EXPECT_EQ(e[2].value.value, 0.1);
  EXPECT_EQ(e[2].line, 3);
}

TEST(ParamToml, ABadFilesErrorNamesTheFileTheLineAndTheField) {
  const core::ParamDef& fl = first_of(core::ParamType::Float);
  const std::string head = "# tuning\n[" + section(fl) + "]\n";
  std::vector<ParamTomlEntry> e;
  std::string p = temp_file("string.toml", head + leaf(fl) + " = \"fast\"\n");
  EXPECT_EQ(read_param_toml(p, unknown, e),
            p + ":3: " + fl.name + " needs a number, true or false");
  p = temp_file("unknown.toml", head + leaf(fl) + " = 0.5\nnot_a_param = 1\n");
  EXPECT_EQ(read_param_toml(p, unknown, e),
            p + ":4: no parameter '" + section(fl) + ".not_a_param'");
  p = temp_file("syntax.toml", head + "no_equals_here\n");
  EXPECT_EQ(read_param_toml(p, unknown, e).rfind(p + ":3: Error while parsing key-value pair", 0),
            0u);
  p = temp_file("twice.toml", head + leaf(fl) + " = 0.5\n" + leaf(fl) + " = 0.6\n");
  EXPECT_EQ(read_param_toml(p, unknown, e).rfind(p + ":4: ", 0), 0u);
  EXPECT_TRUE(e.empty()) << "nothing read from a bad file";
  EXPECT_EQ(read_param_toml("/no/such/params.toml", unknown, e).rfind("cannot read", 0), 0u);
}

TEST(ParamToml, AFloatKeepsItsDecimalPoint) {
  const core::ParamDef& fl = first_of(core::ParamType::Float);
  const core::ParamDef& in = first_of(core::ParamType::Int);
  const core::ParamDef& bo = first_of(core::ParamType::Bool);
  EXPECT_EQ(param_toml_value(fl, 2.0), "2.0");
  EXPECT_EQ(param_toml_value(fl, 0.1), "0.1");
  EXPECT_EQ(param_toml_value(in, 20.0), "20");
  EXPECT_EQ(param_toml_value(bo, 1.0), "true");
}

TEST(ParamToml, NanAndInfinityAreRefusedAtTheirLine) {
  const core::ParamDef& fl = first_of(core::ParamType::Float);
  const core::ParamDef& in = first_of(core::ParamType::Int);
  std::vector<ParamTomlEntry> e;
  EXPECT_EQ(parse_param_toml(std::string(fl.name) + " = nan\n", "f.toml", unknown, e),
            std::string("f.toml:1: ") + fl.name + " = nan is not a finite number");
  EXPECT_EQ(parse_param_toml(std::string("\n") + in.name + " = -inf\n", "f.toml", unknown, e),
            std::string("f.toml:2: ") + in.name + " = -inf is not a finite number");
  EXPECT_TRUE(e.empty());
}

TEST(ParamToml, AUtf8ByteOrderMarkIsRead) {
  const core::ParamDef& in = first_of(core::ParamType::Int);
  std::vector<ParamTomlEntry> e;
  EXPECT_EQ(
      parse_param_toml("\xEF\xBB\xBF" + std::string(in.name) + " = 7\n", "f.toml", unknown, e), "");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].value.value, 7.0);
}

}  // namespace
}  // namespace harmoni::cli
