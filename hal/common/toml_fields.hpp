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

// What toml++ 3.3 (Debian 12's) must not be given: text on which its parser reaches
// TOML_UNREACHABLE or breaks a TOML_ASSERT_ASSUME, undefined behaviour in a release build
// (marzer/tomlplusplus#190; found by tests/fuzz). The text is walked the way toml++ walks it
// (strings, comments, keys, values, arrays, inline tables) and refused where it would break one
// of those assumptions: a control character; a non-ASCII byte outside a string or comment (TOML
// allows none there), or after a backslash in a string; a value position holding a terminator
// (a ',', ']', '}', '#' or line end after '=', a '}' or ',' where an array needs a value, a
// ',' where an inline table needs a key); a table header without a name; a date followed by a
// space and one digit, or a 'T' and no digit; a number, date or time over 100 characters; a key
// of more than 32 dotted parts, or arrays and inline tables nested deeper than 32 (toml++ recurses
// through them). Valid TOML within those limits passes. Returns "" or "LINE: what is wrong".
std::string toml_text_check(const std::string& text);

// Parses `text` (`source` names it in toml++'s own messages); returns "" on success, else
// "LINE: what is wrong".
std::string parse_toml_fields(const std::string& text, const std::string& source, TomlFields& out);

}  // namespace harmoni::hal
