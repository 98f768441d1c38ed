#include "hal/sim/map_loader.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "hal/common/read_file.hpp"

namespace harmoni::hal {
namespace {

MapLoadResult fail(std::string why) { return {false, std::move(why)}; }

std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

// Drops a trailing comment that is not inside quotes.
std::string strip_comment(const std::string& s) {
  char quote = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '#' && (i == 0 || std::isspace(static_cast<unsigned char>(s[i - 1])))) {
      return s.substr(0, i);
    }
  }
  return s;
}

std::string unquote(const std::string& s) {
  if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front())
    return s.substr(1, s.size() - 2);
  return s;
}

bool parse_number(const std::string& text, double& v) {
  const std::string t = trim(text);
  if (t.empty()) return false;
  errno = 0;
  char* end = nullptr;
  v = std::strtod(t.c_str(), &end);
  return errno == 0 && end == t.c_str() + t.size() && std::isfinite(v);
}

}  // namespace

MapLoadResult parse_map_yaml(const std::string& text, MapYaml& out) {
  // A UTF-8 byte order mark (some Windows editors write one) is read as what it is: no text.
  const bool bom = text.compare(0, 3, "\xEF\xBB\xBF") == 0;
  std::istringstream in(bom ? text.substr(3) : text);
  std::string line;
  std::set<std::string> seen;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string body = trim(strip_comment(line));
    if (body.empty() || body == "---") continue;
    const std::size_t colon = body.find(':');
    if (colon == std::string::npos)
      return fail("line " + std::to_string(lineno) + " is not 'key: value': " + body);
    const std::string key = trim(body.substr(0, colon));
    const std::string value = trim(body.substr(colon + 1));
    if (!seen.insert(key).second) return fail("key '" + key + "' appears twice");
    const std::string where = "key '" + key + "' (line " + std::to_string(lineno) + ")";
    if (key == "image") {
      out.image = unquote(value);
      if (out.image.empty()) return fail(where + " names no image file");
    } else if (key == "resolution") {
      if (!parse_number(value, out.resolution_m) || out.resolution_m <= 0.0)
        return fail(where + " must be a positive number of metres per cell, got '" + value + "'");
    } else if (key == "origin") {
      if (value.size() < 2 || value.front() != '[' || value.back() != ']')
        return fail(where + " must be a list [x, y, yaw], got '" + value + "'");
      std::vector<std::string> parts;
      std::stringstream ss(value.substr(1, value.size() - 2));
      std::string item;
      while (std::getline(ss, item, ',')) parts.push_back(item);
      if (parts.size() != 3)
        return fail(where + " must have 3 numbers [x, y, yaw], got " +
                    std::to_string(parts.size()));
      for (int i = 0; i < 3; ++i)
        if (!parse_number(parts[i], out.origin[i]))
          return fail(where + " has a bad number '" + trim(parts[i]) + "'");
      if (out.origin[2] != 0.0)
        return fail(where + " has yaw " + trim(parts[2]) +
                    "; rotated maps are not supported, use 0");
    } else if (key == "occupied_thresh" || key == "free_thresh") {
      double v = 0.0;
      if (!parse_number(value, v) || v < 0.0 || v > 1.0)
        return fail(where + " must be a number from 0 to 1, got '" + value + "'");
      (key == "occupied_thresh" ? out.occupied_thresh : out.free_thresh) = v;
    } else if (key == "negate") {
      if (value == "0" || value == "false") {
        out.negate = false;
      } else if (value == "1" || value == "true") {
        out.negate = true;
      } else {
        return fail(where + " must be 0 or 1, got '" + value + "'");
      }
    } else if (key == "mode") {
      if (unquote(value) != "trinary")
        return fail(where + " is '" + value + "'; only trinary maps are supported");
    }
    // Other keys (e.g. written by newer tools) are ignored, as map_server does.
  }
  for (const char* k :
       {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"})
    if (!seen.count(k)) return fail(std::string("missing key '") + k + "'");
  if (out.free_thresh >= out.occupied_thresh)
    return fail("free_thresh must be below occupied_thresh");
  return {true, {}};
}

MapLoadResult decode_pgm(const std::string& bytes, const MapYaml& meta, nav::OccupancyGrid& out) {
  std::size_t pos = 0;
  // Next header token, skipping whitespace and comments.
  auto token = [&](std::string& tok) {
    for (;;) {
      while (pos < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[pos]))) ++pos;
      if (pos < bytes.size() && bytes[pos] == '#') {
        while (pos < bytes.size() && bytes[pos] != '\n') ++pos;
        continue;
      }
      break;
    }
    const std::size_t start = pos;
    while (pos < bytes.size() && !std::isspace(static_cast<unsigned char>(bytes[pos]))) ++pos;
    tok = bytes.substr(start, pos - start);
    return !tok.empty();
  };
  auto header_int = [&](const char* what, long& v) -> MapLoadResult {
    std::string tok;
    if (!token(tok)) return fail(std::string("the PGM header ends before its ") + what);
    char* end = nullptr;
    v = std::strtol(tok.c_str(), &end, 10);
    if (end != tok.c_str() + tok.size() || v <= 0)
      return fail(std::string("the PGM ") + what + " is not a positive integer: '" + tok + "'");
    return {true, {}};
  };
  std::string magic;
  if (!token(magic) || (magic != "P5" && magic != "P2"))
    return fail("the image is not a PGM file (magic '" + magic.substr(0, 8) +
                "', expected P5 or P2)");
  long w = 0, h = 0, maxval = 0;
  if (auto r = header_int("width", w); !r.ok) return r;
  if (auto r = header_int("height", h); !r.ok) return r;
  if (auto r = header_int("maximum value", maxval); !r.ok) return r;
  if (maxval > 255)
    return fail("16-bit PGM images are not supported (maximum value " + std::to_string(maxval) +
                ")");
  if (w > nav::kMaxGridWidth || h > nav::kMaxGridHeight)
    return fail("the image is " + std::to_string(w) + " x " + std::to_string(h) +
                " pixels; the firmware holds at most 400 x 400 cells");
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  std::vector<int> pixels(n);
  if (magic == "P5") {
    ++pos;  // the single whitespace after maxval
    if (bytes.size() - std::min(pos, bytes.size()) < n)
      return fail("the PGM data is shorter than " + std::to_string(w) + " x " + std::to_string(h) +
                  " pixels (" + std::to_string(bytes.size() - pos) + " bytes)");
    for (std::size_t i = 0; i < n; ++i) {
      pixels[i] = static_cast<unsigned char>(bytes[pos + i]);
      if (pixels[i] > maxval)
        return fail("PGM pixel " + std::to_string(i) + " is " + std::to_string(pixels[i]) +
                    ", above the header's maximum value " + std::to_string(maxval));
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      std::string tok;
      if (!token(tok))
        return fail("the PGM data has " + std::to_string(i) + " pixels, expected " +
                    std::to_string(n));
      char* end = nullptr;
      const long v = std::strtol(tok.c_str(), &end, 10);
      if (end != tok.c_str() + tok.size() || v < 0 || v > maxval)
        return fail("PGM pixel " + std::to_string(i) + " is not a value from 0 to " +
                    std::to_string(maxval) + ": '" + tok + "'");
      pixels[i] = static_cast<int>(v);
    }
  }
  out.geometry.width = static_cast<int>(w);
  out.geometry.height = static_cast<int>(h);
  out.geometry.resolution_m = meta.resolution_m;
  out.geometry.origin_x_m = meta.origin[0];
  out.geometry.origin_y_m = meta.origin[1];
  if (const char* e = nav::check_geometry(out.geometry)) return fail(e);
  for (long row = 0; row < h; ++row) {
    const long cy = h - 1 - row;  // image rows run top-down, map rows bottom-up
    for (long cx = 0; cx < w; ++cx) {
      const double v =
          pixels[static_cast<std::size_t>(row * w + cx)] * 255.0 / static_cast<double>(maxval);
      const double p = meta.negate ? v / 255.0 : (255.0 - v) / 255.0;
      std::uint8_t occ = nav::kOccUnknown;
      if (p > meta.occupied_thresh) {
        occ = nav::kOccOccupied;
      } else if (p < meta.free_thresh) {
        occ = nav::kOccFree;
      }
      out.set(static_cast<int>(cx), static_cast<int>(cy), occ);
    }
  }
  return {true, {}};
}

MapLoadResult load_ros_map(const std::string& yaml_path, nav::OccupancyGrid& out) {
  std::string ytext;
  if (std::string e = read_regular_file(yaml_path, kMaxTextFileBytes, ytext, "map file");
      !e.empty()) {
    return fail(e);
  }
  MapYaml meta;
  if (auto r = parse_map_yaml(ytext, meta); !r.ok) return fail(yaml_path + ": " + r.error);
  std::string image = meta.image;
  if (image.front() != '/') {
    const std::size_t slash = yaml_path.find_last_of('/');
    if (slash != std::string::npos) image = yaml_path.substr(0, slash + 1) + image;
  }
  std::string ptext;
  if (std::string e = read_regular_file(image, kMaxTextFileBytes, ptext, "its image"); !e.empty()) {
    return fail(yaml_path + ": " + e);
  }
  if (auto r = decode_pgm(ptext, meta, out); !r.ok) return fail(image + ": " + r.error);
  return {true, {}};
}

}  // namespace harmoni::hal
