// Persisted parameters (hal/posix/param_file): two copies, sequence numbers, CRC; loading per id.
#include "hal/posix/param_file.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "firmware/core/byte_codec.hpp"
#include "firmware/core/crc32.hpp"
#include "firmware/core/params.hpp"

namespace harmoni::hal {
namespace {

std::string temp_path(const char* name) {
  const std::string p = std::string(::testing::TempDir()) + "harmoni_pf_" + name;
  std::remove(p.c_str());
  return p;
}

std::vector<double> defaults() {
  std::vector<double> v;
  for (const auto& d : core::kParamTable) v.push_back(d.def);
  return v;
}

// A live-or-not Float parameter with room above its default, and the index it has.
std::size_t tunable_index() {
  for (std::size_t i = 0; i < core::kParamCount; ++i) {
    const auto& d = core::kParamTable[i];
    if (d.type == core::ParamType::Float && d.max > d.def) return i;
  }
  return 0;
}

double mid_value(std::size_t i) {
  const auto& d = core::kParamTable[i];
  return d.def + (d.max - d.def) / 2.0;
}

double loaded(const ParamFileLoad& l, std::size_t i) {
  for (const auto& a : l.values) {
    if (a.id == core::kParamTable[i].id) return a.value.value;
  }
  return -12345.0;
}

std::vector<std::uint8_t> read_bytes(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& p, const std::vector<std::uint8_t>& b) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

std::string num(double x) {
  char b[64];
  std::snprintf(b, sizeof b, "%g", x);
  return b;
}

bool has_note(const ParamFileLoad& l, const std::string& text) {
  for (const auto& n : l.notes) {
    if (n.find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(ParamFile, MissingFileIsNotAnError) {
  const auto l = load_param_file(temp_path("missing.bin"));
  EXPECT_FALSE(l.found);
  EXPECT_FALSE(l.loaded);
  EXPECT_EQ(l.error, "");
}

TEST(ParamFile, SavesAlternateCopiesAndLoadsTheNewest) {
  const std::string p = temp_path("alt.bin");
  const std::size_t i = tunable_index();
  auto v = defaults();
  ParamFileWriter w;
  ASSERT_EQ(w.save(p, v.data()), "");
  auto l = load_param_file(p);
  ASSERT_TRUE(l.loaded);
  EXPECT_EQ(l.copy, 'A');
  EXPECT_EQ(l.seq, 1u);
  EXPECT_TRUE(l.notes.empty()) << l.notes[0];  // one copy after the first save is normal
  v[i] = mid_value(i);
  ASSERT_EQ(w.save(p, v.data()), "");
  l = load_param_file(p);
  ASSERT_TRUE(l.loaded);
  EXPECT_EQ(l.copy, 'B');
  EXPECT_EQ(l.seq, 2u);
  EXPECT_EQ(loaded(l, i), mid_value(i));
  EXPECT_TRUE(l.notes.empty());
  // A new writer resuming from the load continues the sequence in the older slot.
  ParamFileWriter w2;
  w2.resume(l);
  v[i] = core::kParamTable[i].def;
  ASSERT_EQ(w2.save(p, v.data()), "");
  l = load_param_file(p);
  EXPECT_EQ(l.copy, 'A');
  EXPECT_EQ(l.seq, 3u);
}

TEST(ParamFile, CorruptNewestCopyFallsBackToTheLastGoodOneAndSaysSo) {
  const std::string p = temp_path("corrupt.bin");
  const std::size_t i = tunable_index();
  auto v = defaults();
  ParamFileWriter w;
  ASSERT_EQ(w.save(p, v.data()), "");  // A, seq 1: defaults
  v[i] = mid_value(i);
  ASSERT_EQ(w.save(p, v.data()), "");  // B, seq 2: changed
  auto bytes = read_bytes(p);
  bytes[kParamFileSlotSize + 30] ^= 0x40;  // inside copy B
  write_bytes(p, bytes);
  const auto l = load_param_file(p);
  ASSERT_TRUE(l.loaded);
  EXPECT_EQ(l.copy, 'A');
  EXPECT_EQ(l.seq, 1u);
  EXPECT_EQ(loaded(l, i), core::kParamTable[i].def);
  EXPECT_TRUE(has_note(l, "copy B fails its CRC")) << ::testing::PrintToString(l.notes);
  EXPECT_TRUE(has_note(l, "using copy A (seq 1), the last good one"));
}

TEST(ParamFile, HalfWrittenCopyFallsBackToTheOtherOne) {
  const std::string p = temp_path("half.bin");
  const std::size_t i = tunable_index();
  auto v = defaults();
  ParamFileWriter w;
  ASSERT_EQ(w.save(p, v.data()), "");
  v[i] = mid_value(i);
  ASSERT_EQ(w.save(p, v.data()), "");
  auto bytes = read_bytes(p);
  const std::size_t copy_size = encode_param_copy(2, v.data()).size();
  bytes.resize(kParamFileSlotSize + copy_size / 2);  // power lost while writing B
  write_bytes(p, bytes);
  const auto l = load_param_file(p);
  ASSERT_TRUE(l.loaded);
  EXPECT_EQ(l.copy, 'A');
  EXPECT_TRUE(has_note(l, "copy B is cut short")) << ::testing::PrintToString(l.notes);
}

TEST(ParamFile, BothCopiesBadMeansDefaultsWithAReason) {
  const std::string p = temp_path("bad.bin");
  write_bytes(p, std::vector<std::uint8_t>(100, 0xAB));
  const auto l = load_param_file(p);
  EXPECT_TRUE(l.found);
  EXPECT_FALSE(l.loaded);
  EXPECT_NE(l.error.find("no good copy; using the defaults"), std::string::npos);
  EXPECT_TRUE(has_note(l, "copy A"));
}

// The first parameter (in table order) that `want` picks and `used` does not hold.
template <typename Want>
std::size_t pick(Want want, std::vector<std::size_t>& used) {
  for (std::size_t i = 0; i < core::kParamCount; ++i) {
    if (std::find(used.begin(), used.end(), i) == used.end() && want(core::kParamTable[i])) {
      used.push_back(i);
      return i;
    }
  }
  ADD_FAILURE() << "the table has no parameter of the kind this test needs";
  return 0;
}

// An id this build's table does not have.
std::uint16_t unknown_id() {
  std::uint16_t id = 0;
  for (const auto& d : core::kParamTable) id = std::max(id, d.id);
  return static_cast<std::uint16_t>(id + 1);
}

std::string quoted(std::size_t i) {
  const auto& d = core::kParamTable[i];
  return "'" + std::string(d.name) + "' (id " + std::to_string(d.id) + ")";
}

TEST(ParamFile, CopyOfAnotherTableLoadsPerIdAndNamesEachDrop) {
  const std::string p = temp_path("other_table.bin");
  const std::string at = "parameter file '" + p + "': ";
  std::vector<std::size_t> used;
  const auto roomy = [](const core::ParamDef& d) {
    return d.type == core::ParamType::Float && d.max > d.def && d.min < d.def;
  };
  const std::size_t tuned = pick(roomy, used);
  const std::size_t ranged = pick(roomy, used);
  const std::size_t retyped =
      pick([](const core::ParamDef& d) { return d.type == core::ParamType::Int; }, used);
  const std::size_t set_away = pick(roomy, used);
  const std::size_t at_old_default = pick(roomy, used);
  auto v = defaults();
  v[tuned] = mid_value(tuned);
  auto es = param_file_entries(v.data());
  // The table that saved this copy differed from this build's in four ways. It had a parameter
  // this build does not know;
  es.push_back({unknown_id(), "nav.foo", core::ParamType::Float, 0.5, 0.25});
  // a wider range for one, whose saved value is outside this build's;
  es[ranged].value = core::kParamTable[ranged].max + 1.0;
  // another type for one (float there, int here);
  es[retyped].type = core::ParamType::Float;
  // other defaults for two: one had been set away from its default (the set value loads), one
  // sat at its old default (it takes this build's default).
  es[set_away].def = core::kParamTable[set_away].min;
  es[set_away].value = mid_value(set_away);
  es[at_old_default].def = core::kParamTable[at_old_default].min;
  es[at_old_default].value = core::kParamTable[at_old_default].min;
  write_bytes(p, encode_param_copy(7, es));

  const auto l = load_param_file(p);
  ASSERT_TRUE(l.loaded) << ::testing::PrintToString(l.notes) << l.error;
  EXPECT_EQ(l.copy, 'A');
  EXPECT_EQ(l.seq, 7u);
  EXPECT_EQ(l.dropped, 3u);
  EXPECT_EQ(l.values.size(), core::kParamCount - 2);
  EXPECT_EQ(loaded(l, tuned), mid_value(tuned));
  EXPECT_EQ(loaded(l, set_away), mid_value(set_away));
  EXPECT_EQ(loaded(l, at_old_default), core::kParamTable[at_old_default].def);
  EXPECT_EQ(loaded(l, ranged), -12345.0);  // not loaded: keeps this build's default
  EXPECT_EQ(loaded(l, retyped), -12345.0);
  const std::vector<std::string> want = {
      at + "dropped " + quoted(ranged) + ": the saved " + num(es[ranged].value) +
          " is outside this build's range [" + num(core::kParamTable[ranged].min) + ", " +
          num(core::kParamTable[ranged].max) + "]" +
          (*core::kParamTable[ranged].unit != '\0' ? " " : "") + core::kParamTable[ranged].unit,
      at + "dropped " + quoted(retyped) + ": saved as float, this build has it as int",
      at + quoted(at_old_default) + " was saved at its default " +
          num(core::kParamTable[at_old_default].min) + ": it takes this build's default " +
          num(core::kParamTable[at_old_default].def),
      at + "dropped 'nav.foo' (id " + std::to_string(unknown_id()) + "): not in this build's table",
  };
  std::vector<std::string> got = l.notes;
  std::vector<std::string> sorted_want = want;
  std::sort(got.begin(), got.end());
  std::sort(sorted_want.begin(), sorted_want.end());
  EXPECT_EQ(got, sorted_want);

  // The next save holds this build's table only: loading it drops nothing.
  ParamFileWriter w;
  w.resume(l);
  ASSERT_EQ(w.save(p, v.data()), "");
  const auto again = load_param_file(p);
  ASSERT_TRUE(again.loaded);
  EXPECT_EQ(again.copy, 'B');
  EXPECT_EQ(again.dropped, 0u);
  EXPECT_TRUE(again.notes.empty()) << ::testing::PrintToString(again.notes);
  EXPECT_EQ(again.values.size(), core::kParamCount);
}

TEST(ParamFile, OutOfRangeValueIsDroppedAndTheRestLoads) {
  const std::string p = temp_path("range.bin");
  std::vector<std::size_t> used;
  const std::size_t bad = tunable_index();
  used.push_back(bad);
  const std::size_t good = pick(
      [](const core::ParamDef& d) { return d.type == core::ParamType::Float && d.max > d.def; },
      used);
  auto v = defaults();
  v[bad] = core::kParamTable[bad].max + 1.0;
  v[good] = mid_value(good);
  write_bytes(p, encode_param_copy(1, v.data()));
  const auto l = load_param_file(p);
  ASSERT_TRUE(l.loaded);
  EXPECT_EQ(l.dropped, 1u);
  EXPECT_EQ(loaded(l, bad), -12345.0);
  EXPECT_EQ(loaded(l, good), mid_value(good));
  ASSERT_EQ(l.notes.size(), 1u);
  EXPECT_TRUE(has_note(l, "dropped " + quoted(bad) + ": the saved ")) << l.notes[0];
  EXPECT_TRUE(has_note(l, "is outside this build's range")) << l.notes[0];
}

TEST(ParamFile, APairLeftOutOfOrderIsDroppedBothBackToDefaultsAndNamed) {
  const std::string p = temp_path("pair.bin");
  auto v = defaults();
  const std::size_t min_i =
      core::param_index(static_cast<std::uint16_t>(core::ParamId::kModesGraspMin));
  const std::size_t max_i =
      core::param_index(static_cast<std::uint16_t>(core::ParamId::kModesGraspMax));
  const std::size_t good = tunable_index();
  v[min_i] = 0.9;  // each in range, together out of order
  v[max_i] = 0.5;
  v[good] = mid_value(good);
  write_bytes(p, encode_param_copy(1, v.data()));
  const auto l = load_param_file(p);
  ASSERT_TRUE(l.loaded);
  EXPECT_EQ(l.dropped, 2u);
  EXPECT_EQ(loaded(l, min_i), -12345.0);
  EXPECT_EQ(loaded(l, max_i), -12345.0);
  EXPECT_EQ(loaded(l, good), mid_value(good));
  EXPECT_TRUE(has_note(l,
                       "dropped 'modes.grasp_min_distance' and 'modes.grasp_max_distance', "
                       "both back to their defaults: modes.grasp_min_distance = 0.9 is too "
                       "large"));
  // What is left passes the firmware's own check of a persisted load.
  const core::ParamStore store;
  EXPECT_TRUE(store.check_together(l.values.data(), l.values.size()).ok());
}

TEST(ParamFile, BytesParseLikeTheFileAndSurviveAnyLength) {
  const std::vector<std::uint8_t> copy = encode_param_copy(3, defaults().data());
  const std::string p = temp_path("bytes.bin");
  write_bytes(p, copy);
  const auto from_file = load_param_file(p);
  const auto from_bytes = parse_param_file(copy.data(), copy.size(), p);
  EXPECT_EQ(from_bytes.loaded, from_file.loaded);
  EXPECT_EQ(from_bytes.seq, 3u);
  EXPECT_EQ(from_bytes.values.size(), from_file.values.size());
  EXPECT_FALSE(parse_param_file(copy.data(), 0, p).loaded);
  std::vector<std::uint8_t> huge(3 * kParamFileSlotSize, 0xAB);  // longer than two slots
  EXPECT_FALSE(parse_param_file(huge.data(), huge.size(), p).loaded);
}

TEST(ParamFile, DamagedCopyOfAnotherTableFallsBackToTheOtherCopy) {
  const std::string p = temp_path("other_damaged.bin");
  const std::size_t i = tunable_index();
  auto v = defaults();
  v[i] = mid_value(i);
  auto older = param_file_entries(v.data());
  older.push_back({unknown_id(), "nav.foo", core::ParamType::Float, 0.5, 0.25});
  auto newer = param_file_entries(defaults().data());
  auto bytes = encode_param_copy(1, older);
  bytes.resize(kParamFileSlotSize);
  auto b = encode_param_copy(2, newer);
  b[20] ^= 0x01;  // inside copy B's first entry
  bytes.insert(bytes.end(), b.begin(), b.end());
  write_bytes(p, bytes);
  const auto l = load_param_file(p);
  ASSERT_TRUE(l.loaded);
  EXPECT_EQ(l.copy, 'A');
  EXPECT_EQ(loaded(l, i), mid_value(i));
  EXPECT_TRUE(has_note(l, "copy B fails its CRC")) << ::testing::PrintToString(l.notes);
  EXPECT_TRUE(has_note(l, "using copy A (seq 1), the last good one"));
  EXPECT_TRUE(has_note(
      l, "dropped 'nav.foo' (id " + std::to_string(unknown_id()) + "): not in this build's table"));
}

// A copy in the first format: "HRMNPAR\0" u32 schema u32 seq u16 count (u16 id, f64 value)* crc.
std::vector<std::uint8_t> first_format_copy(
    std::uint32_t seq, const std::vector<std::pair<std::uint16_t, double>>& es) {
  std::vector<std::uint8_t> buf(8 + 4 + 4 + 2 + 10 * es.size() + 4);
  core::ByteWriter w(buf.data(), buf.size());
  w.bytes("HRMNPAR\0", 8);
  w.u32(core::param_table_hash() ^ 1u);  // another table's
  w.u32(seq);
  w.u16(static_cast<std::uint16_t>(es.size()));
  for (const auto& e : es) {
    w.u16(e.first);
    w.f64(e.second);
  }
  w.u32(core::crc32(buf.data(), w.size()));
  EXPECT_TRUE(w.ok());
  return buf;
}

TEST(ParamFile, FirstFormatFileLoadsPerIdAndTheNextSaveGoesPastIt) {
  const std::string p = temp_path("first_format.bin");
  const std::size_t i = tunable_index();
  std::vector<std::pair<std::uint16_t, double>> es;
  for (const auto& d : core::kParamTable) es.emplace_back(d.id, d.def);
  es.emplace_back(unknown_id(),
                  1.0);  // an id this build does not know; the old format kept no names
  auto bytes = first_format_copy(4, es);
  es[i].second = mid_value(i);
  const auto b = first_format_copy(5, es);  // copy B, the newer one
  bytes.insert(bytes.end(), b.begin(), b.end());
  write_bytes(p, bytes);
  const auto l = load_param_file(p);
  ASSERT_TRUE(l.loaded) << ::testing::PrintToString(l.notes) << l.error;
  EXPECT_TRUE(l.legacy);
  EXPECT_EQ(l.copy, 'B');
  EXPECT_EQ(l.seq, 5u);
  EXPECT_EQ(loaded(l, i), mid_value(i));
  EXPECT_EQ(l.dropped, 1u);
  ASSERT_EQ(l.notes.size(), 1u);
  EXPECT_EQ(l.notes[0], "parameter file '" + p + "': dropped id " + std::to_string(unknown_id()) +
                            ": not in this build's table");

  // The first save in the current format goes past both old copies, which stay intact.
  ParamFileWriter w;
  w.resume(l);
  auto v = defaults();
  v[i] = mid_value(i);
  ASSERT_EQ(w.save(p, v.data()), "");
  const auto after = read_bytes(p);
  ASSERT_GE(after.size(), kParamFileSlotSize);
  EXPECT_TRUE(std::equal(bytes.begin(), bytes.end(), after.begin()));
  const auto again = load_param_file(p);
  ASSERT_TRUE(again.loaded);
  EXPECT_FALSE(again.legacy);
  EXPECT_EQ(again.copy, 'B');
  EXPECT_EQ(again.seq, 6u);
  EXPECT_EQ(loaded(again, i), mid_value(i));
  EXPECT_TRUE(again.notes.empty()) << ::testing::PrintToString(again.notes);
}

}  // namespace
}  // namespace harmoni::hal
