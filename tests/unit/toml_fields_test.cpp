// hal/common/toml_fields: toml_text_check refuses, with the line and a sentence, the text that
// toml++ 3.3 (Debian 12's) would meet with undefined behaviour, and passes the TOML the project
// writes and reads; parse_toml_fields puts it in front of every reader.
#include "hal/common/toml_fields.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace harmoni::hal {
namespace {

constexpr const char* kNonAscii = "a non-ASCII byte outside a string or comment";

std::string parse(const std::string& text) {
  TomlFields f;
  return parse_toml_fields(text, "t.toml", f);
}

TEST(TomlTextCheck, TheTwoFuzzFindingsAreRefusedWithASentence) {
  // base64 MT0xIs64CkJPIi80: toml++ reads the quote as part of the number and tests the theta for
  // Unicode whitespace (TOML_UNREACHABLE in is_non_ascii_horizontal_whitespace).
  const std::string unreachable = "1=1\"\xCE\xB8\nBO\"/4";
  EXPECT_EQ(toml_text_check(unreachable), std::string("1: ") + kNonAscii);
  EXPECT_EQ(parse(unreachable), std::string("1: ") + kNonAscii);
  // base64 Vj1bW319fX1QOCcuXHQ=: parse_array hands parse_value a '}' (assertion
  // !is_value_terminator(*cp)).
  const std::string assertion = "V=[[}}}}P8'.\\t";
  EXPECT_EQ(toml_text_check(assertion),
            "1: an array holds a '}' where a value belongs (it ends with ']')");
  EXPECT_EQ(parse(assertion), toml_text_check(assertion));
}

TEST(TomlTextCheck, NonAsciiInStringsAndCommentsIsAccepted) {
  const std::string text =
      "# caf\xC3\xA9 \xE2\x80\x94 \xCE\xB8\n"
      "\"\xCE\xB8 key\" = \"\xCE\xB8\" # \xC3\x97\n"
      "lit = '\xCE\xB8'\n"
      "multi = \"\"\"\n\xCE\xB8\n\xEF\xBC\xA1\"\"\"\n"
      "raw = '''\xCE\xB8\n\xCE\xB8'''\n"
      "list = [\"\xCE\xB8\", # \xCE\xB8\n  '\xCE\xB8']\n"
      "inline = { \"\xCE\xB8\" = \"\xCE\xB8\" }\n"
      "[\"\xCE\xB8\".'\xCE\xB8']\n"
      "x = 1\n";
  EXPECT_EQ(toml_text_check(text), "");
  TomlFields f;
  ASSERT_EQ(parse_toml_fields(text, "t.toml", f), "");
  EXPECT_EQ(f.doc["\xCE\xB8 key"].value_or(std::string()), "\xCE\xB8");
  EXPECT_EQ(f.doc["multi"].value_or(std::string()), "\xCE\xB8\n\xEF\xBC\xA1");
  EXPECT_EQ(f.doc["\xCE\xB8"]["\xCE\xB8"]["x"].value_or(0), 1);
}

TEST(TomlTextCheck, NonAsciiOutsideStringsAndCommentsIsRefusedAtItsLine) {
  const std::string at2 = std::string("2: ") + kNonAscii;
  EXPECT_EQ(toml_text_check("a = 1\n\xCE\xB8 = 1\n"), at2);                 // a key
  EXPECT_EQ(toml_text_check("a = 1\nb\xCE\xB8 = 1\n"), at2);                // inside a bare key
  EXPECT_EQ(toml_text_check("a = 1\n\"b\"\xCE\xB8 = 1\n"), at2);            // after a quoted one
  EXPECT_EQ(toml_text_check("a = 1\nb = 1\xCE\xB8\n"), at2);                // in a value
  EXPECT_EQ(toml_text_check("a = 1\nb = \"x\" \xCE\xB8\n"), at2);           // after a value
  EXPECT_EQ(toml_text_check("a = 1\nb = tr\"\xCE\xB8\"\n"), at2);           // a quote mid-value
  EXPECT_EQ(toml_text_check("a = 1\n[t\xCE\xB8]\n"), at2);                  // a header
  EXPECT_EQ(toml_text_check("a = 1\n[t] \xCE\xB8\n"), at2);                 // after a header
  EXPECT_EQ(toml_text_check("a = 1\nb = [1, \xCE\xB8]\n"), at2);            // an array element
  EXPECT_EQ(toml_text_check("a = 1\nb = { \xCE\xB8 = 1 }\n"), at2);         // an inline key
  EXPECT_EQ(toml_text_check("a = 1\nb = \"\"\xCE\xB8\n"), at2);             // after ""
  EXPECT_EQ(toml_text_check("a = 1\nb = \"\"\"x\"\"\"\"\"\"\xCE\xB8\"\n"),  // five close """
            at2);
}

TEST(TomlTextCheck, ABackslashBeforeNonAsciiInABasicStringIsRefused) {
  EXPECT_EQ(toml_text_check("a = \"\\\xCE\xB8\"\n"),
            "1: a backslash before a non-ASCII character (TOML has no such escape)");
  EXPECT_EQ(toml_text_check("a = \"\"\"\n\\\xCE\xB8\"\"\"\n"),
            "2: a backslash before a non-ASCII character (TOML has no such escape)");
  EXPECT_EQ(toml_text_check("a = \"\"\"\\ \xCE\xB8\n\"\"\"\n"),
            "1: a line-ending backslash is followed by a non-ASCII character on its line");
  EXPECT_EQ(toml_text_check("a = \"\"\"\\  \n\n  \xCE\xB8\"\"\"\n"),
            "3: a line-ending backslash is followed by a non-ASCII character; put the character "
            "on the backslash's line");
  EXPECT_EQ(toml_text_check("a = \"\"\"x \\ y\n\"\"\"\n"),
            "1: a line-ending backslash must be the last thing on its line (only blanks may "
            "follow it)");
  // A literal string has no escapes; a line-ending backslash before ASCII trims as TOML says.
  EXPECT_EQ(parse("a = '\\\xCE\xB8'\nb = '''\\\xCE\xB8'''\n"), "");
  TomlFields f;
  ASSERT_EQ(parse_toml_fields("a = \"\"\"x \\  \n   y \xCE\xB8\"\"\"\n", "t.toml", f), "");
  EXPECT_EQ(f.doc["a"].value_or(std::string()), "x y \xCE\xB8");
}

TEST(TomlTextCheck, AValuePositionHoldingATerminatorIsRefused) {
  EXPECT_EQ(toml_text_check("a =\nb = 1\n"), "1: a value is missing after '='");
  EXPECT_EQ(toml_text_check("a = # none\n"), "1: a value is missing after '='");
  EXPECT_EQ(toml_text_check("a = , 1\n"), "1: a value is missing after '='");
  EXPECT_EQ(toml_text_check("a = ]\n"), "1: a value is missing after '='");
  EXPECT_EQ(toml_text_check("a = "), "1: a value is missing after '='");
  EXPECT_EQ(toml_text_check("t = { a = }\n"), "1: a value is missing after '='");
  EXPECT_EQ(toml_text_check("a = [1,\n}]\n"),
            "2: an array holds a '}' where a value belongs (it ends with ']')");
  EXPECT_EQ(toml_text_check("a = [1 }\n"), "1: an array holds a '}' (it ends with ']')");
  EXPECT_EQ(toml_text_check("a = [,]\n"), "1: an array holds a ',' where a value belongs");
  EXPECT_EQ(toml_text_check("a = [1,,2]\n"), "1: an array holds a ',' where a value belongs");
  EXPECT_EQ(toml_text_check("a = [1 2]\n").rfind("1: a value is followed by a space", 0), 0u);
  EXPECT_EQ(toml_text_check("a = [1, \"x\" y]\n"),
            "1: a value in an array must be followed by ',' or ']'");
  EXPECT_EQ(toml_text_check("a = [1,\n2\n"),
            "3: the text ends inside an array (its ']' is missing)");
  EXPECT_EQ(toml_text_check("t = { , }\n"), "1: an inline table holds a ',' where a key belongs");
  EXPECT_EQ(toml_text_check("t = { a = 1, }\n"), "1: an inline table has a ',' before its '}'");
  EXPECT_EQ(toml_text_check("t = { a = 1 b = 2 }\n"),
            "1: a value in an inline table must be followed by ',' or '}'");
  EXPECT_EQ(toml_text_check("t = { a }\n"), "1: a key in an inline table needs '=' and a value");
  // TOML 1.0 (and toml++ 3.3) keeps an inline table on one line.
  EXPECT_EQ(toml_text_check("t = {\n}\n"),
            "1: an inline table must be closed with '}' on the line where it opens");
  EXPECT_EQ(toml_text_check("t = { a = 1 # c\n}\n"),
            "1: an inline table must be closed with '}' on the line where it opens");
  // What TOML allows in those positions passes.
  EXPECT_EQ(parse("a = []\nb = [\n]\nc = [1, 2,]\nd = [ # c\n 1, # c\n\n 2 ]\nt = {}\n"), "");
}

TEST(TomlTextCheck, DatesAndValuesTomlWouldScanPastAreRefused) {
  // toml++ reads on after "1979-05-27 0" for a date-time, assuming no terminator follows.
  const std::string why =
      "1: a value is followed by a space and a single digit (values are separated by ','; a "
      "date-time is written 1979-05-27 07:32:00)";
  EXPECT_EQ(toml_text_check("a = 1979-05-27 0\n"), why);
  EXPECT_EQ(toml_text_check("a = [1979-05-27 0]\n"), why);
  EXPECT_EQ(toml_text_check("a = 1_979-05-27 0,\n"), why);
  EXPECT_EQ(toml_text_check("a = 1979-05-27 0"), why);
  // Found by fuzz_param_toml: after a date's 'T' toml++ assumes the time's digit.
  EXPECT_EQ(toml_text_check("a = 1979-04-27T(7:6:400Z\n"),
            "1: a date-time needs a time right after its 'T' (1979-05-27T07:32:00)");
  EXPECT_EQ(toml_text_check("a = [1979-05-27t:32:00]\n"),
            "1: a date-time needs a time right after its 'T' (1979-05-27T07:32:00)");
  // toml++ steps back over the whole scanned value, past its history for 125 characters.
  EXPECT_EQ(toml_text_check("a = 1" + std::string(115, '_') + "979-05-27 00:00:00\n"),
            "1: a value longer than 100 characters (only strings may be that long)");
  EXPECT_EQ(toml_text_check("a = [1, " + std::string(101, '9') + "]\n"),
            "1: a value longer than 100 characters (only strings may be that long)");
  EXPECT_EQ(toml_text_check("a = " + std::string(100, '9') + "\n"), "");
  TomlFields f;
  ASSERT_EQ(parse_toml_fields("a = 1979-05-27 07:32:00\nb = [1979-05-27 07:32:00Z, 1979-05-27]\n",
                              "t.toml", f),
            "");
  ASSERT_NE(f.doc["a"].as_date_time(), nullptr);
  EXPECT_EQ(f.doc["a"].as_date_time()->get().time.minute, 32);
}

TEST(TomlTextCheck, KeysAndNestingDeepEnoughToOverflowTomlsRecursionAreRefused) {
  // toml++ builds, walks and frees nested tables recursively: 300000 dotted parts overflowed the
  // stack. 32 parts and 32 nested arrays or inline tables are the most the check passes.
  std::string key = "a";
  for (int k = 1; k < 32; ++k) key += ".a";
  EXPECT_EQ(parse(key + " = 1\n"), "");
  EXPECT_EQ(parse("[" + key + "]\nb = 1\n"), "");
  EXPECT_EQ(toml_text_check(key + ".a = 1\n"), "1: a key of more than 32 dotted parts");
  EXPECT_EQ(toml_text_check("x = 1\n[" + key + ".a]\n"), "2: a key of more than 32 dotted parts");
  EXPECT_EQ(toml_text_check("t = { " + key + ".a = 1 }\n"),
            "1: a key of more than 32 dotted parts");
  EXPECT_EQ(parse("a = " + std::string(32, '[') + std::string(32, ']') + "\n"), "");
  EXPECT_EQ(toml_text_check("a = " + std::string(33, '[') + std::string(33, ']') + "\n"),
            "1: arrays and inline tables nested deeper than 32");
  std::string tables;
  for (int k = 0; k < 33; ++k) tables += "{ a = ";
  EXPECT_EQ(toml_text_check("t = " + tables + "1" + std::string(33, '}') + "\n"),
            "1: arrays and inline tables nested deeper than 32");
}

TEST(TomlTextCheck, SyntaxErrorsTheCheckNeedNotSeeGetTomlsOwnMessage) {
  // Where toml++ stops cleanly the check stays out of its way.
  EXPECT_EQ(toml_text_check("no_equals_here\n"), "");
  EXPECT_EQ(parse("no_equals_here\n").rfind("1: Error while parsing key-value pair", 0), 0u);
  EXPECT_EQ(toml_text_check("[start\n"), "");
  EXPECT_EQ(toml_text_check("a = 1 x\n"), "");
  EXPECT_NE(parse("a = 1 x\n"), "");
  EXPECT_EQ(toml_text_check("a = \"open\n"), "1: a string is not closed on its line");
  EXPECT_EQ(toml_text_check("a = '''open\n"), "2: the text ends inside a multi-line string");
}

TEST(TomlTextCheck, ValidTomlOfEveryKindPasses) {
  const std::string text =
      "title = \"T\" # c\n"
      "'lit key' = 2\na.b.\"c d\".e = 3\na . f = 4\n"
      "s1 = \"tab\\t \\\"q\\\" \\u00E9\"\n"
      "s2 = \"\"\"\nRoses\nViolets\"\"\"\n"
      "s3 = \"\"\"\\\n   The quick \\\n   fox.\\\n   \"\"\"\n"
      "s4 = \"\"\"two: \"\". three: \"\"\\\".\"\"\"\n"
      "s5 = \"\"\"\"quoted,\" she said\"\"\"\"\n"
      "p = 'C:\\Users\\x'\nq = '''I [dw]on't need \\d{2}'''\n"
      "r = ''''That,' she said''''\n"
      "i = [+99, 42, 0, -17, 1_000, 0xDEAD_BEEF, 0o755, 0b1101]\n"
      "f = [+1.0, 3.14, -0.01, 5e+22, 6.626e-34, 224_617.445_991, inf, -inf, nan]\n"
      "b = [true, false]\n"
      "d = [1979-05-27T07:32:00Z, 1979-05-27T00:32:00.999-07:00, 1979-05-27 07:32:00, "
      "1979-05-27, 07:32:00, 00:32:00.999999]\n"
      "n = [ [ 1, 2 ], [\"a\", 'b'], [] ]\n"
      "m = [\n  \"x\", # c\n  { name = \"B\", url = \"u\" },\n]\n"
      "t = { first = \"Tom\", pt = { x = 1, y = [2, 3] }, type.name = \"pug\" }\n"
      "[table-1]\nkey1 = \"v\"\n[ dog.\"tater.man\" ]\ntype.name = \"pug\"\n"
      "[[products]]\nname = \"Hammer\"\n[[products]]  # empty\n"
      "[[ fruits ]]\nname = \"apple\"\n[fruits.physical]\ncolor = \"red\"\n";
  EXPECT_EQ(toml_text_check(text), "");
  EXPECT_EQ(parse(text), "");
  // CRLF line ends, and a BOM.
  EXPECT_EQ(parse("\xEF\xBB\xBF"
                  "a = 1\r\nb = [\r\n 1,\r\n]\r\ns = \"\"\"x\\\r\n  y\"\"\"\r\n"),
            "");
}

TEST(TomlTextCheck, EveryTomlFileInTheRepositoryPasses) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  const fs::path root(HARMONI_SOURCE_DIR);
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator();
       ++it) {
    const std::string name = it->path().filename().string();
    if (it->is_directory() && (name.rfind("build", 0) == 0 || name[0] == '.')) {
      it.disable_recursion_pending();  // build trees and .git are not the repository's files
    } else if (it->is_regular_file() && it->path().extension() == ".toml") {
      files.push_back(it->path());
    }
  }
  ASSERT_GE(files.size(), 2u);  // the robot file and the paper scenario at least
  for (const fs::path& p : files) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    EXPECT_EQ(toml_text_check(ss.str()), "") << p;
    EXPECT_EQ(parse(ss.str()), "") << p;
  }
}

}  // namespace
}  // namespace harmoni::hal
