// toml_text_check (hal/common/toml_fields.hpp): the text walked the way toml++ 3.3 walks it, and
// refused where toml++ would assume what malformed text breaks (undefined behaviour upstream).
#include <algorithm>
#include <cctype>
#include <cstring>
#include <limits>
#include <string>

#include "hal/common/toml_fields.hpp"

namespace harmoni::hal {
namespace {

constexpr const char* kNonAscii = "a non-ASCII byte outside a string or comment";
constexpr const char* kEscapedNonAscii =
    "a backslash before a non-ASCII character (TOML has no such escape)";
// toml++ builds, walks and frees the tables a dotted key and nested values make recursively: a
// few hundred thousand parts overflow the stack, so they are limited far below that.
constexpr int kMaxKeyParts = 32;
constexpr std::size_t kMaxNesting = 32;     // arrays and inline tables, one in another
constexpr std::size_t kMaxBareValue = 100;  // characters; toml++ 3.3 scans at most 127

// toml_text_check after its control-character pass: the text walked the way toml++ 3.3's parser
// (parser.inl) walks it, so that a quote opens a string only where toml++ reads one (where a key
// segment or a value starts; anywhere else it is part of a value, or an error), a bare value ends
// where toml++'s does (at the next terminator: blank, line end, ',', ']', '}', '#'), and each
// array and inline table is known. What toml++ assumes of a position and does not check is
// refused here:
// - a non-ASCII byte outside a string or comment (toml++ tests it for Unicode whitespace, which
//   reaches TOML_UNREACHABLE for U+00A1..U+0499 and others), and, in a """ string, one after a
//   backslash or first after a line-ending backslash (the same test);
// - a value position that starts with a terminator: parse_array hands parse_value a '}', and
//   parse_value TOML_ASSERT_ASSUMEs it holds none; ',' and missing values are refused with it;
// - "1979-05-27 0" before a terminator: parse_value scans on after the space and the digit and
//   TOML_ASSERT_ASSUMEs no terminator follows; "1979-05-27T" before a non-digit: parse_time
//   TOML_ASSERT_ASSUMEs a digit; a value too long for toml++'s 127-character history.
// toml++ stops at its first error; where the walk reaches one toml++ reports itself (the rest of a
// top-level line), it reads on from the next line.
class TextLexer {
 public:
  TextLexer(const std::string& text, std::size_t begin) : t_(text), i_(begin) {}
  std::string run();

 private:
  enum class In { kArray, kTable };
  enum class State { kLineStart, kKey, kValue, kArrayValue, kTableKey, kAfterValue, kRest };

  unsigned char at(std::size_t k) const {
    return k < t_.size() ? static_cast<unsigned char>(t_[k]) : 0;  // the text holds no NUL
  }
  unsigned char cur() const { return at(i_); }
  bool eof() const { return i_ >= t_.size(); }
  std::string fail(const char* what) const { return std::to_string(line_) + ": " + what; }
  static bool terminator(unsigned char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == ',' || c == ']' || c == '}' ||
           c == '#';
  }
  static bool blank(unsigned char c) { return c == ' ' || c == '\t'; }
  void skip_blanks() {
    while (blank(cur())) ++i_;
  }
  void skip_comment() {
    while (!eof() && cur() != '\n') ++i_;
  }
  void skip_array_space();
  std::string array_value();
  std::string table_key();
  std::string rest_of_line();
  std::string header_name();
  std::string key_char();
  std::string value();
  std::string bare_value();
  std::string after_value();
  std::string string_token();
  std::string multi_line_string(unsigned char quote);
  std::string line_ending_backslash();

  const std::string& t_;
  std::size_t i_;
  int line_ = 1;
  State st_ = State::kLineStart;
  bool header_ = false;        // the key being read is a [table] header's name
  bool segment_start_ = true;  // a key segment may start here (a quote opens a string)
  bool after_comma_ = false;   // in an inline table, the key position follows a ','
  int key_parts_ = 1;          // of the key being read
  std::vector<In> open_;       // the arrays and inline tables around i_, innermost last
};

std::string TextLexer::run() {
  for (;;) {
    std::string e;
    switch (st_) {
      case State::kLineStart:
        skip_blanks();
        if (eof()) return {};
        if (cur() == '\n') {
          ++line_;
          ++i_;
        } else if (cur() == '\r') {
          ++i_;
        } else if (cur() == '#') {
          skip_comment();
        } else if (cur() == '[') {
          e = header_name();
        } else {
          header_ = false;
          segment_start_ = true;
          key_parts_ = 1;
          st_ = State::kKey;
        }
        break;
      case State::kKey:
        e = key_char();
        break;
      case State::kValue:  // after a key's '='
        skip_blanks();
        if (eof() || terminator(cur())) return fail("a value is missing after '='");
        e = value();
        break;
      case State::kArrayValue:
        e = array_value();
        break;
      case State::kTableKey:
        e = table_key();
        break;
      case State::kAfterValue:
        e = after_value();
        break;
      case State::kRest:
        e = rest_of_line();
        if (e.empty() && eof()) return {};
        break;
    }
    if (!e.empty()) return e;
  }
}

// Blanks, line ends and comments: what may come between an array's elements.
void TextLexer::skip_array_space() {
  for (;;) {
    const unsigned char c = cur();
    if (blank(c) || c == '\r') {
      ++i_;
    } else if (c == '\n') {
      ++line_;
      ++i_;
    } else if (c == '#') {
      skip_comment();
    } else {
      return;
    }
  }
}

// After an array's '[' or ',': its ']', or a value.
std::string TextLexer::array_value() {
  skip_array_space();
  if (eof()) return fail("the text ends inside an array (its ']' is missing)");
  if (cur() == ',') return fail("an array holds a ',' where a value belongs");
  if (cur() == '}') return fail("an array holds a '}' where a value belongs (it ends with ']')");
  if (cur() != ']') return value();
  ++i_;
  open_.pop_back();
  st_ = State::kAfterValue;
  return {};
}

// After an inline table's '{' or ',': a key, or (after the '{') its '}'.
std::string TextLexer::table_key() {
  skip_blanks();
  if (cur() == '}' && !after_comma_) {
    ++i_;
    open_.pop_back();
    st_ = State::kAfterValue;
    return {};
  }
  if (cur() == '}') return fail("an inline table has a ',' before its '}'");
  if (cur() == ',') return fail("an inline table holds a ',' where a key belongs");
  if (eof() || cur() == '\n' || cur() == '\r' || cur() == '#') {
    return fail("an inline table must be closed with '}' on the line where it opens");
  }
  header_ = false;
  segment_start_ = true;
  key_parts_ = 1;
  st_ = State::kKey;
  return {};
}

// The rest of a top-level line after a value or a header: a comment, or what toml++ refuses.
std::string TextLexer::rest_of_line() {
  if (eof()) return {};
  if (cur() == '\n') {
    ++line_;
    ++i_;
    st_ = State::kLineStart;
  } else if (cur() == '#') {
    skip_comment();
  } else if (cur() >= 0x80) {
    return fail(kNonAscii);
  } else {
    ++i_;
  }
  return {};
}

// At a top-level '[': toml++ assumes (TOML_ASSERT_ASSUME in parse_key) that a key starts after
// the '[' or '[[' and its blanks.
std::string TextLexer::header_name() {
  i_ += at(i_ + 1) == '[' ? 2 : 1;
  skip_blanks();
  const unsigned char h = cur();
  if (!(std::isalnum(h) || h == '_' || h == '-' || h == '"' || h == '\'')) {
    return fail("a table header needs a name right after its [");
  }
  header_ = true;
  segment_start_ = true;
  key_parts_ = 1;
  st_ = State::kKey;
  return {};
}

// One character of a key: a table header's name, or a key up to its '='.
std::string TextLexer::key_char() {
  const unsigned char c = cur();
  const bool top = open_.empty();
  if (eof()) {
    if (top) st_ = State::kRest;
    return top ? std::string() : fail("the text ends inside an inline table (its '}' is missing)");
  }
  if (blank(c)) {
    ++i_;
  } else if (segment_start_ && (c == '"' || c == '\'')) {
    segment_start_ = false;
    return string_token();
  } else if (c == '.') {
    if (++key_parts_ > kMaxKeyParts) return fail("a key of more than 32 dotted parts");
    segment_start_ = true;
    ++i_;
  } else if (c == '=' && !header_) {
    ++i_;
    st_ = State::kValue;
  } else if (c == ']' && header_) {
    ++i_;
    st_ = State::kRest;
  } else if (c == '\n' || c == '#') {
    if (!top) return fail("a key in an inline table needs '=' and a value on its line");
    st_ = State::kRest;  // toml++ refuses the line itself
  } else if (c >= 0x80) {
    return fail(kNonAscii);
  } else if (!top && (c == ',' || c == '}')) {
    return fail("a key in an inline table needs '=' and a value");
  } else {
    segment_start_ = false;
    ++i_;
  }
  return {};
}

// At a value's first character, which is not a terminator.
std::string TextLexer::value() {
  const unsigned char c = cur();
  if (c == '"' || c == '\'') {
    st_ = State::kAfterValue;
    return string_token();
  }
  if (c == '[' || c == '{') {
    if (open_.size() >= kMaxNesting) return fail("arrays and inline tables nested deeper than 32");
    ++i_;
    open_.push_back(c == '[' ? In::kArray : In::kTable);
    st_ = c == '[' ? State::kArrayValue : State::kTableKey;
    after_comma_ = false;
    return {};
  }
  st_ = State::kAfterValue;
  return bare_value();
}

// A number, boolean, date or time (or what toml++ refuses as none): to the next terminator.
std::string TextLexer::bare_value() {
  const bool digit_first = std::isdigit(cur()) != 0;
  // "1979-05-27T07:32:00": toml++ parses a date, its 'T', and then a time, assuming
  // (TOML_ASSERT_ASSUME in parse_time) that a digit follows the 'T'.
  const auto digits = [this](std::size_t k, std::size_t count) {
    for (std::size_t d = 0; d < count; ++d) {
      if (!std::isdigit(at(i_ + k + d))) return false;
    }
    return true;
  };
  if (digits(0, 4) && at(i_ + 4) == '-' && digits(5, 2) && at(i_ + 7) == '-' && digits(8, 2) &&
      (at(i_ + 10) == 'T' || at(i_ + 10) == 't') && !std::isdigit(at(i_ + 11))) {
    return fail("a date-time needs a time right after its 'T' (1979-05-27T07:32:00)");
  }
  bool spaced = false;
  const std::size_t begin = i_;
  for (;; ++i_) {
    const unsigned char c = cur();
    // toml++ scans a value in a history of 127 characters and steps back over what it scanned;
    // for "1979-05-27 07:32:00" it scans on past that (TOML_ASSERT_ASSUME in step_back).
    if (i_ - begin > kMaxBareValue) {
      return fail("a value longer than 100 characters (only strings may be that long)");
    }
    if (eof()) return {};
    if (c >= 0x80) return fail(kNonAscii);
    if (!terminator(c)) continue;
    // "1979-05-27 07:32:00": toml++ reads on after the space and a digit, and scans from the
    // character after that digit assuming it is not a terminator.
    if (digit_first && !spaced && c == ' ' && std::isdigit(at(i_ + 1))) {
      if (i_ + 2 >= t_.size() || terminator(at(i_ + 2))) {
        return fail(
            "a value is followed by a space and a single digit (values are separated by ','; a "
            "date-time is written 1979-05-27 07:32:00)");
      }
      spaced = true;
      ++i_;
      continue;
    }
    return {};
  }
}

// After a value: in an array ',' or ']', in an inline table ',' or '}' (on the same line), at the
// top level the rest of the line.
std::string TextLexer::after_value() {
  if (open_.empty()) {
    st_ = State::kRest;
    return {};
  }
  if (open_.back() == In::kArray) {
    skip_array_space();
    const unsigned char c = cur();
    if (eof()) return fail("the text ends inside an array (its ']' is missing)");
    if (c == ',') {
      ++i_;
      st_ = State::kArrayValue;
    } else if (c == ']') {
      ++i_;
      open_.pop_back();
    } else {
      return fail(c == '}' ? "an array holds a '}' (it ends with ']')"
                           : "a value in an array must be followed by ',' or ']'");
    }
    return {};
  }
  skip_blanks();
  const unsigned char c = cur();
  if (c == ',') {
    ++i_;
    after_comma_ = true;
    st_ = State::kTableKey;
  } else if (c == '}') {
    ++i_;
    open_.pop_back();
  } else if (eof() || c == '\n' || c == '\r' || c == '#') {
    return fail("an inline table must be closed with '}' on the line where it opens");
  } else {
    return fail("a value in an inline table must be followed by ',' or '}'");
  }
  return {};
}

// At a quote where toml++ reads a string. toml++ looks at three characters: two quotes are an
// empty string, three open a multi-line one.
std::string TextLexer::string_token() {
  const unsigned char q = cur();
  if (at(i_ + 1) == q && at(i_ + 2) == q) {
    i_ += 3;
    return multi_line_string(q);
  }
  if (at(i_ + 1) == q) {
    i_ += 2;
    return {};
  }
  for (++i_;; ++i_) {
    const unsigned char c = cur();
    if (eof()) return fail("the text ends inside a string");
    if (c == '\n' || c == '\r') return fail("a string is not closed on its line");
    if (c == q) {
      ++i_;
      return {};
    }
    if (q == '"' && c == '\\') {
      const unsigned char n = at(i_ + 1);
      if (n >= 0x80) return fail(kEscapedNonAscii);
      if (n == 0 || n == '\n' || n == '\r') return fail("a string is not closed on its line");
      ++i_;
    }
  }
}

std::string TextLexer::multi_line_string(unsigned char q) {
  for (;;) {
    const unsigned char c = cur();
    if (eof()) return fail("the text ends inside a multi-line string");
    if (c == q) {
      // toml++ takes up to five: the closing three and two that belong to the string.
      std::size_t run = 0;
      while (at(i_ + run) == q) ++run;
      i_ += std::min<std::size_t>(run, 5);
      if (run >= 3) return {};
    } else if (c == '\n') {
      ++line_;
      ++i_;
    } else if (q == '"' && c == '\\') {
      const unsigned char n = at(i_ + 1);
      if (n >= 0x80) return fail(kEscapedNonAscii);
      if (n == 0) return fail("the text ends inside a multi-line string");
      if (blank(n) || n == '\n' || n == '\r') {
        ++i_;
        if (std::string e = line_ending_backslash(); !e.empty()) return e;
      } else {
        i_ += 2;
      }
    } else {
      ++i_;
    }
  }
}

// After a backslash in a multi-line basic string that whitespace follows: toml++ skips blanks,
// wants a line end, then skips blanks and line ends, testing each character (the first other one
// too) for Unicode whitespace, so that one must be ASCII.
std::string TextLexer::line_ending_backslash() {
  skip_blanks();
  if (cur() == '\r' && at(i_ + 1) == '\n') ++i_;
  if (cur() != '\n') {
    return fail(cur() >= 0x80
                    ? "a line-ending backslash is followed by a non-ASCII character on its line"
                    : "a line-ending backslash must be the last thing on its line (only blanks "
                      "may follow it)");
  }
  while (blank(cur()) || cur() == '\r' || cur() == '\n') {
    if (cur() == '\n') ++line_;
    ++i_;
  }
  if (cur() >= 0x80) {
    return fail(
        "a line-ending backslash is followed by a non-ASCII character; put the character on "
        "the backslash's line");
  }
  return {};
}

}  // namespace

std::string toml_text_check(const std::string& text) {
  std::size_t i = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;  // a BOM toml++ reads itself
  // Control characters (but tab, LF, CR) are not TOML anywhere, and toml++ 3.3 asserts on one in
  // a table header ("[\x02"): refused first.
  int line = 1;
  for (std::size_t k = i; k < text.size(); ++k) {
    const auto c = static_cast<unsigned char>(text[k]);
    if (c == '\n') ++line;
    if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7F) {
      return std::to_string(line) +
             ": a control character (a byte below 0x20 or 0x7F) where TOML allows none";
    }
  }
  return TextLexer(text, i).run();
}

}  // namespace harmoni::hal
