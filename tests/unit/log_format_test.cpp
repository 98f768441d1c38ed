#include "firmware/core/log_format.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "firmware/core/log_reader.hpp"
#include "firmware/core/params.hpp"

namespace harmoni::core {
namespace {

constexpr FieldDesc kFields[] = {{"x", "m", FieldType::F64}, {"n", "", FieldType::U32}};
constexpr LogFormat kFmt{7, "sample", kFields, 2};

// A log of one header and blocks built from `records`, split into blocks of `per_block`.
std::vector<std::uint8_t> make_log(int n_data) {
  std::vector<std::uint8_t> file(kLogHeaderSize);
  encode_log_header(0x1234, file.data(), file.size());
  std::uint8_t payload[kMaxBlockPayload];
  LogRecordWriter w(payload, sizeof payload);
  EXPECT_TRUE(w.write_format(kFmt));
  ParamStore params;
  EXPECT_TRUE(w.write_param_snapshot(params));
  std::uint32_t seq = 0;
  auto flush = [&] {
    std::uint8_t blk[kMaxBlockPayload + kBlockOverhead];
    const std::size_t n = encode_block(seq++, payload, w.size(), blk, sizeof blk);
    file.insert(file.end(), blk, blk + n);
    w = LogRecordWriter(payload, sizeof payload);
  };
  flush();
  for (int i = 0; i < n_data; ++i) {
    w.begin_data(kFmt, static_cast<std::uint64_t>(i));
    w.f64(0.5 * i);
    w.u32(static_cast<std::uint32_t>(i));
    EXPECT_TRUE(w.end());
    if (i % 50 == 49) flush();
  }
  w.write_dropout(1000, 3);
  EXPECT_TRUE(w.write_end());  // a complete log (version 2) ends with its end record
  flush();
  return file;
}

TEST(LogRecords, RoundTripFormatsDataAndDropouts) {
  const auto file = make_log(120);
  LogReader rd(file.data(), file.size());
  LogHeader h;
  ASSERT_TRUE(rd.read_header(h));
  EXPECT_EQ(h.build_id, 0x1234u);
  EXPECT_EQ(h.param_table_hash, param_table_hash());
  LogRecordView r;
  int data = 0, formats = 0, dropouts = 0, params = 0;
  while (rd.next(r)) {
    if (r.kind == RecordKind::Format) {
      ParsedFormat pf;
      ASSERT_TRUE(parse_format(r, pf));
      EXPECT_STREQ(pf.name, "sample");
      EXPECT_STREQ(pf.fields[0].name, "x");
      EXPECT_STREQ(pf.fields[0].unit, "m");
      EXPECT_EQ(pf.data_size(), 12u);
      ++formats;
    } else if (r.kind == RecordKind::Data) {
      ASSERT_EQ(r.body_len, 8u + 12u);
      double x;
      std::memcpy(&x, r.body + 8, 8);
      EXPECT_EQ(x, 0.5 * data);
      ++data;
    } else if (r.kind == RecordKind::Dropout) {
      std::uint64_t first;
      std::uint32_t lost;
      ASSERT_TRUE(parse_dropout(r, first, lost));
      EXPECT_EQ(first, 1000u);
      EXPECT_EQ(lost, 3u);
      ++dropouts;
    } else if (r.kind == RecordKind::Params) {
      ++params;
    }
  }
  EXPECT_EQ(rd.status(), LogStatus::kEnd);
  EXPECT_EQ(formats, 1);
  EXPECT_EQ(params, 1);
  EXPECT_EQ(data, 120);
  EXPECT_EQ(dropouts, 1);
}

TEST(LogRecords, WriterRefusesRecordsThatDoNotMatchTheirFormat) {
  std::uint8_t buf[256];
  LogRecordWriter w(buf, sizeof buf);
  w.begin_data(kFmt, 1);
  w.u32(3);  // wrong type for field 0
  w.u32(4);
  EXPECT_FALSE(w.end());
  w.begin_data(kFmt, 1);
  w.f64(1.0);  // missing field 1
  EXPECT_FALSE(w.end());
  EXPECT_EQ(w.size(), 0u);
  EXPECT_EQ(w.dropped(), 2u);
}

TEST(LogRecords, RecordThatDoesNotFitIsDroppedWhole) {
  std::uint8_t buf[30];
  LogRecordWriter w(buf, sizeof buf);
  w.begin_data(kFmt, 1);
  w.f64(1.0);
  w.u32(2);
  EXPECT_TRUE(w.end());  // 4 + 8 + 12 = 24 bytes
  w.begin_data(kFmt, 2);
  w.f64(1.0);
  w.u32(2);
  EXPECT_FALSE(w.end());
  EXPECT_EQ(w.size(), 24u);
}

TEST(LogReader, TruncatedLogDecodesUpToTheDamageAndSaysWhere) {
  const auto file = make_log(120);
  const std::size_t cut = file.size() - 100;
  LogReader rd(file.data(), cut);
  LogHeader h;
  ASSERT_TRUE(rd.read_header(h));
  LogRecordView r;
  int data = 0;
  while (rd.next(r)) data += r.kind == RecordKind::Data;
  EXPECT_EQ(rd.status(), LogStatus::kTruncatedBlock);
  EXPECT_EQ(data, 100);  // two full blocks of 50 before the damaged last one
  EXPECT_GT(rd.error_offset(), kLogHeaderSize);
  EXPECT_LT(rd.error_offset(), cut);
}

TEST(LogReader, FlippedByteIsCaughtByTheBlockCrc) {
  auto file = make_log(120);
  file[file.size() / 2] ^= 0x40;
  LogReader rd(file.data(), file.size());
  LogHeader h;
  ASSERT_TRUE(rd.read_header(h));
  LogRecordView r;
  while (rd.next(r)) {
  }
  EXPECT_EQ(rd.status(), LogStatus::kBadBlockCrc);
}

TEST(LogReader, RejectsSomethingThatIsNotALog) {
  const std::uint8_t junk[32] = {1, 2, 3};
  LogReader rd(junk, sizeof junk);
  LogHeader h;
  EXPECT_FALSE(rd.read_header(h));
  EXPECT_EQ(rd.status(), LogStatus::kBadHeader);
}

}  // namespace
}  // namespace harmoni::core
