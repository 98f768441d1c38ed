#include "hal/posix/param_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "firmware/core/byte_codec.hpp"
#include "firmware/core/crc32.hpp"
#include "hal/common/read_file.hpp"

namespace harmoni::hal {
namespace {

constexpr char kMagic[8] = {'H', 'R', 'M', 'N', 'P', 'R', 'M', '2'};
constexpr char kMagicV1[8] = {'H', 'R', 'M', 'N', 'P', 'A', 'R', '\0'};
constexpr std::size_t kV1HeaderSize = 8 + 4 + 4 + 2;
constexpr std::size_t kV1EntrySize = 2 + 8;

constexpr std::size_t copy_size_of_this_table() {
  std::size_t n = 8 + 4 + 2 + 4;
  for (const auto& d : core::kParamTable) {
    const std::size_t len = std::char_traits<char>::length(d.name);
    if (len > 255) return kParamFileSlotSize + 1;  // a name the entry cannot hold
    n += 2 + 1 + 8 + 8 + 1 + len;
  }
  return n;
}
// Copy B's offset is part of the format: a table that outgrows a slot needs a new format.
static_assert(copy_size_of_this_table() <= kParamFileSlotSize,
              "the parameter table no longer fits one copy of the parameter file");

struct Copy {
  bool good = false;
  bool legacy = false;  // first format: entries carry the id only
  std::uint32_t seq = 0;
  std::vector<ParamFileEntry> entries;
  std::string why;  // if not good
};

bool starts_with(const std::uint8_t* p, std::size_t n, const char (&magic)[8]) {
  return n >= sizeof magic && std::memcmp(p, magic, sizeof magic) == 0;
}

std::string cut_short(std::size_t n) {
  return "is cut short (" + std::to_string(n) + " bytes: a half-written save)";
}

// Checks the reader reached the CRC intact and the CRC matches; fills c.why if not.
bool finish(core::ByteReader& r, const std::uint8_t* p, std::size_t n, Copy& c) {
  const std::size_t body = r.pos();
  const std::uint32_t crc = r.u32();
  if (!r.ok()) {
    c.why = cut_short(n);
    return false;
  }
  if (core::crc32(p, body) != crc) {
    c.why = "fails its CRC (corrupted or half-written)";
    return false;
  }
  return true;
}

Copy parse_copy(const std::uint8_t* p, std::size_t n) {
  Copy c;
  if (n == 0) {
    c.why = "is missing (file too short)";
    return c;
  }
  core::ByteReader r(p, n);
  if (starts_with(p, n, kMagic)) {
    r.skip(sizeof kMagic);
    c.seq = r.u32();
    const std::size_t count = r.u16();
    for (std::size_t i = 0; i < count && r.ok(); ++i) {
      ParamFileEntry e;
      e.id = r.u16();
      e.type = static_cast<core::ParamType>(r.u8());
      e.value = r.f64();
      e.def = r.f64();
      char name[256];
      r.str(name, sizeof name);
      e.name = name;
      c.entries.push_back(e);
    }
  } else if (starts_with(p, n, kMagicV1)) {
    c.legacy = true;
    r.skip(sizeof kMagicV1);
    // The defaults the old copy was saved with are known only if its table was this one.
    const bool same_table = r.u32() == core::param_table_hash();
    c.seq = r.u32();
    const std::size_t count = r.u16();
    for (std::size_t i = 0; i < count && r.ok(); ++i) {
      ParamFileEntry e;
      e.id = r.u16();
      e.value = r.f64();
      const core::ParamDef* d = core::find_param(e.id);
      e.type = d ? d->type : core::ParamType::Float;
      e.def = d && same_table ? d->def : std::numeric_limits<double>::quiet_NaN();
      c.entries.push_back(e);
    }
  } else {
    c.why = n < sizeof kMagic ? cut_short(n)
                              : "has no parameter-file marker (not written or overwritten)";
    return c;
  }
  c.good = finish(r, p, n, c);
  return c;
}

// Where a first-format file keeps copy B: right after copy A, whose size its count gives.
std::size_t legacy_copy_b_offset(const std::uint8_t* p, std::size_t got) {
  if (starts_with(p, got, kMagicV1) && got >= kV1HeaderSize) {
    const std::size_t count = static_cast<std::size_t>(p[kV1HeaderSize - 2]) |
                              (static_cast<std::size_t>(p[kV1HeaderSize - 1]) << 8);
    return kV1HeaderSize + kV1EntrySize * count + 4;
  }
  // Copy A's marker is gone: both copies were written whole, so B starts half-way.
  const std::size_t half = got / 2;
  if (got % 2 == 0 && half >= kV1HeaderSize + 4 && (half - kV1HeaderSize - 4) % kV1EntrySize == 0 &&
      starts_with(p + half, got - half, kMagicV1))
    return half;
  return got;
}

const char* saved_type_name(core::ParamType t) {
  switch (t) {
    case core::ParamType::Float:
    case core::ParamType::Int:
    case core::ParamType::Bool:
      return core::param_type_name(t);
  }
  return "an unknown type";
}

// Takes from a good copy what this build's table accepts, id by id; names each drop.
void take(const Copy& c, const std::string& path, ParamFileLoad& l) {
  const std::string at = "parameter file '" + path + "': ";
  std::vector<bool> seen(core::kParamCount, false);
  for (const ParamFileEntry& e : c.entries) {
    const core::ParamDef* d = core::find_param(e.id);
    const std::string id = "(id " + std::to_string(e.id) + ")";
    const std::string name = d ? d->name : e.name;
    const std::string who = name.empty() ? "id " + std::to_string(e.id) : "'" + name + "' " + id;
    const core::ParamAssignment a{e.id, {d ? d->type : e.type, e.value}};
    const core::ParamResult res = core::ParamStore::check(a, false);
    char why[256] = "";
    if (d == nullptr) {
      std::snprintf(why, sizeof why, "not in this build's table");
    } else if (seen[core::param_index(e.id)]) {
      std::snprintf(why, sizeof why, "saved twice; the first value is kept");
    } else if (!c.legacy && e.type != d->type) {
      std::snprintf(why, sizeof why, "saved as %s, this build has it as %s",
                    saved_type_name(e.type), core::param_type_name(d->type));
    } else if (res.status == core::ParamStatus::kOutOfRange) {
      std::snprintf(why, sizeof why, "the saved %g is outside this build's range [%g, %g]%s%s",
                    e.value, d->min, d->max, d->unit[0] != '\0' ? " " : "", d->unit);
    } else if (!res.ok()) {
      core::format_param_result(res, why, sizeof why);
    }
    if (why[0] != '\0') {
      l.notes.push_back(at + "dropped " + who + ": " + why);
      ++l.dropped;
      continue;
    }
    seen[core::param_index(e.id)] = true;
    double v = e.value;
    if (v == e.def && e.def != d->def) {
      char b[256];
      std::snprintf(b, sizeof b, "was saved at its default %g: it takes this build's default %g",
                    e.def, d->def);
      l.notes.push_back(at + who + " " + b);
      v = d->def;
    }
    l.values.push_back({e.id, {d->type, v}});
  }
  // Pairs that only make sense together (core::kParamPairRules), on what the copy leaves: the
  // firmware would refuse the whole load, so both of a broken pair are dropped (their defaults
  // agree) and named.
  const core::ParamStore defaults;
  for (core::ParamResult r = defaults.check_together(l.values.data(), l.values.size()); !r.ok();
       r = defaults.check_together(l.values.data(), l.values.size())) {
    const core::ParamPairRule* rule = core::find_pair_rule(r.id);
    if (rule == nullptr) break;  // cannot happen: kInconsistent always names a rule's member
    char why[320];
    core::format_param_result(r, why, sizeof why);
    const std::size_t before = l.values.size();
    l.values.erase(std::remove_if(l.values.begin(), l.values.end(),
                                  [rule](const core::ParamAssignment& a) {
                                    return core::find_pair_rule(a.id) == rule;
                                  }),
                   l.values.end());
    if (l.values.size() == before) break;  // cannot happen either: r.id is one of the values
    l.dropped += before - l.values.size();
    l.notes.push_back(at + "dropped '" +
                      core::find_param(static_cast<std::uint16_t>(rule->lo))->name + "' and '" +
                      core::find_param(static_cast<std::uint16_t>(rule->hi))->name +
                      "', both back to their defaults: " + why);
  }
}

}  // namespace

std::vector<ParamFileEntry> param_file_entries(const double* values) {
  std::vector<ParamFileEntry> out;
  for (std::size_t i = 0; i < core::kParamCount; ++i) {
    const core::ParamDef& d = core::kParamTable[i];
    out.push_back({d.id, d.name, d.type, values[i], d.def});
  }
  return out;
}

std::vector<std::uint8_t> encode_param_copy(std::uint32_t seq,
                                            const std::vector<ParamFileEntry>& entries) {
  std::vector<std::uint8_t> buf(kParamFileSlotSize);
  core::ByteWriter w(buf.data(), buf.size());
  w.bytes(kMagic, sizeof kMagic);
  w.u32(seq);
  w.u16(static_cast<std::uint16_t>(entries.size()));
  for (const ParamFileEntry& e : entries) {
    w.u16(e.id);
    w.u8(static_cast<std::uint8_t>(e.type));
    w.f64(e.value);
    w.f64(e.def);
    w.str(e.name.c_str());
  }
  w.u32(core::crc32(buf.data(), w.size()));
  buf.resize(w.ok() ? w.size() : 0);
  return buf;
}

std::vector<std::uint8_t> encode_param_copy(std::uint32_t seq, const double* values) {
  return encode_param_copy(seq, param_file_entries(values));
}

ParamFileLoad load_param_file(const std::string& path) {
  ParamFileLoad l;
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);  // a FIFO never blocks
  if (fd < 0) {
    if (errno != ENOENT)
      l.error = "cannot read parameter file '" + path + "': " + std::strerror(errno);
    return l;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    l.error = "parameter file '" + path + "' is " +
              (::fstat(fd, &st) == 0 ? file_kind(st.st_mode) : std::string("unreadable")) +
              ", not a regular file";
    ::close(fd);
    return l;
  }
  l.found = true;
  std::vector<std::uint8_t> bytes(2 * kParamFileSlotSize);
  std::size_t got = 0;
  while (got < bytes.size()) {
    const ssize_t n = ::read(fd, bytes.data() + got, bytes.size() - got);
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  ::close(fd);
  return parse_param_file(bytes.data(), got, path);
}

ParamFileLoad parse_param_file(const std::uint8_t* data, std::size_t got, const std::string& path) {
  ParamFileLoad l;
  l.found = true;
  if (got > 2 * kParamFileSlotSize) got = 2 * kParamFileSlotSize;  // as much as load reads
  // The copies are parsed from a buffer of two whole slots: past `got` it holds zeros, as the
  // one load_param_file reads into.
  std::vector<std::uint8_t> bytes(2 * kParamFileSlotSize, 0);
  if (got > 0) std::memcpy(bytes.data(), data, got);
  // A first-format file is shorter than one slot and has no current marker at the start.
  const bool current = got > kParamFileSlotSize || starts_with(bytes.data(), got, kMagic);
  const std::size_t at_b = current ? kParamFileSlotSize : legacy_copy_b_offset(bytes.data(), got);
  const std::size_t na = got < at_b ? got : at_b;
  const std::size_t nb = got > at_b ? got - at_b : 0;
  const Copy a = parse_copy(bytes.data(), na);
  const Copy b = parse_copy(bytes.data() + at_b, nb);
  const bool use_b = b.good && (!a.good || b.seq > a.seq);
  const Copy& pick = use_b ? b : a;
  // After the very first save the file holds copy A only; a missing B is then no damage.
  const bool b_expected = got > at_b || !a.good;
  const bool damaged = !a.good || (!b.good && b_expected);
  if (!a.good) l.notes.push_back("parameter file '" + path + "': copy A " + a.why);
  if (!b.good && b_expected) l.notes.push_back("parameter file '" + path + "': copy B " + b.why);
  if (!pick.good) {
    l.error = "parameter file '" + path + "' has no good copy; using the defaults";
    return l;
  }
  l.loaded = true;
  l.legacy = pick.legacy;
  l.seq = pick.seq;
  l.copy = use_b ? 'B' : 'A';
  if (damaged) {
    l.notes.push_back("parameter file '" + path + "': using copy " + std::string(1, l.copy) +
                      " (seq " + std::to_string(l.seq) + "), the last good one");
  }
  take(pick, path, l);
  return l;
}

void ParamFileWriter::resume(const ParamFileLoad& l) {
  if (!l.loaded) return;
  seq_ = l.seq;
  // Both first-format copies lie inside slot A: the first save after one goes to B.
  next_slot_ = l.legacy || l.copy == 'A' ? 1 : 0;
}

std::string ParamFileWriter::save(const std::string& path, const double* values) {
  const std::vector<std::uint8_t> copy = encode_param_copy(seq_ + 1, values);
  if (copy.empty()) return "the parameter table does not fit parameter file '" + path + "'";
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT, 0644);
  if (fd < 0) return "cannot write parameter file '" + path + "': " + std::strerror(errno);
  const off_t at = static_cast<off_t>(next_slot_) * static_cast<off_t>(kParamFileSlotSize);
  const ssize_t n = ::pwrite(fd, copy.data(), copy.size(), at);
  const bool ok = n == static_cast<ssize_t>(copy.size()) && ::fsync(fd) == 0;
  const int err = errno;
  ::close(fd);
  if (!ok) return "writing parameter file '" + path + "' failed: " + std::strerror(err);
  ++seq_;
  next_slot_ = 1 - next_slot_;
  return {};
}

}  // namespace harmoni::hal
