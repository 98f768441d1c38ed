// libFuzzer target for the log decoder (firmware/core/log_reader.hpp): any bytes must decode
// without a crash, an out-of-bounds read or a hang, up to the first damage. Build with clang:
//   BUILD/bin/fuzz_log_reader -max_total_time=60 (built with the tests; toolchain/dev.sh
//   test-extended)
// The gtest suite (tests/host/log_mutation_test.cpp) drives the same entry point with a seeded
// mutation loop in every build, so this code also runs under ASan without clang.
#include <cstddef>
#include <cstdint>

#include "firmware/core/byte_codec.hpp"
#include "firmware/core/log_reader.hpp"

namespace {

// Everything a host tool does with a log: header, records, formats, dropouts, data fields.
std::size_t decode_everything(const std::uint8_t* data, std::size_t size) {
  using namespace harmoni::core;
  LogReader rd(data, size);
  LogHeader h;
  if (!rd.read_header(h)) return 0;
  static ParsedFormat formats[256];
  static bool known[256];
  for (bool& k : known) k = false;
  std::size_t records = 0;
  LogRecordView r;
  while (rd.next(r)) {
    ++records;
    if (r.offset >= size || r.body + r.body_len > data + size) __builtin_trap();
    if (r.kind == RecordKind::Format) {
      known[r.msg_id] = parse_format(r, formats[r.msg_id]);
    } else if (r.kind == RecordKind::Dropout) {
      std::uint64_t first = 0;
      std::uint32_t lost = 0;
      (void)parse_dropout(r, first, lost);
    } else if (r.kind == RecordKind::Data && known[r.msg_id]) {
      const ParsedFormat& pf = formats[r.msg_id];
      if (r.body_len != 8 + pf.data_size()) continue;
      ByteReader b(r.body, r.body_len);
      (void)b.u64();
      for (std::uint8_t i = 0; i < pf.n_fields; ++i) b.skip(field_size(pf.fields[i].type));
      if (!b.ok() || b.remaining() != 0) __builtin_trap();
    } else if (r.kind == RecordKind::Params) {
      ByteReader b(r.body, r.body_len);
      const std::size_t n = b.u16();
      char name[256];
      for (std::size_t i = 0; i < n && b.ok(); ++i) {
        (void)b.u16();
        b.str(name, sizeof name);
        (void)b.f64();
      }
    }
  }
  // The reader must stop at the end or at reported damage inside the data.
  if (rd.status() == LogStatus::kOk) __builtin_trap();
  if (rd.status() != LogStatus::kEnd && rd.error_offset() > size) __builtin_trap();
  if (rd.good_bytes() > size) __builtin_trap();
  return records;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)decode_everything(data, size);
  return 0;
}
