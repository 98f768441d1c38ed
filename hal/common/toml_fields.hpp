#pragma once
// TOML files (simulator scenarios, `harmoni ctl` parameter files), parsed by toml++ and laid out
// for readers that check every field: each value under its dotted name ("obstacles.box1.x"),
// with its line, in file order, so a reader can name the line and the field it refuses.
#include <toml++/toml.h>

#include <string>
#include <vector>

namespace harmoni::hal {

struct TomlField {
  std::string key;                   // dotted, from the document's root
  const toml::node* node = nullptr;  // in TomlFields::doc
  int line = 0;                      // of the key
};

struct TomlFields {
  toml::table doc;
  std::vector<TomlField> values;  // every value that is not a table (arrays included)
  std::vector<TomlField> tables;  // every table ([a.b], implicit, dotted or inline)
};

// An integer or float node's value as a double (every integer, rounded where it has to be);
// NaN for any other node.
double toml_number(const toml::node& n);

// What toml++ 3.3 (Debian 12's) must not be given: it reaches TOML_UNREACHABLE, undefined
// behaviour in a release build, for a character that is not ASCII where it looks for
// whitespace (marzer/tomlplusplus#190; found by tests/fuzz). TOML allows such characters only in
// strings and comments, so one anywhere else is refused here first, and so is one right after a
// line-ending backslash in a """ string. Returns "" or "LINE: what is wrong".
std::string toml_text_check(const std::string& text);

// Parses `text` (`source` names it in toml++'s own messages); returns "" on success, else
// "LINE: what is wrong".
std::string parse_toml_fields(const std::string& text, const std::string& source, TomlFields& out);

}  // namespace harmoni::hal
