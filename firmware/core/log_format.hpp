#pragma once
// The log record layer (DESIGN §5). A log is self-describing:
//
//   file   := header block*
//   header := "HRMNLOG\0" u16 version u32 build_id u32 param_table_hash
//   block  := u16 magic 0x4B42 ("BK") u32 seq u16 payload_len payload u32 crc32(seq..payload)
//   record := u8 kind u8 msg_id u16 body_len body
//
// kinds: 'F' format (msg name, then per field: name, unit, type), 'P' parameter snapshot
// (u16 n, then id, name, value per parameter; the snapshot may span several 'P' records), 'D' data
// (u64 frame, then the fields in format order), 'X' dropout (u64 first_frame, u32 frames whose
// records were lost), 'E' end (empty body; version 2: the writer's last record, written when it
// closes the log, so a log cut at a block boundary does not read as complete). A data record
// never appears before its format. Version 1 logs (before the end record) are still read; they
// end at the end of the file.
#include <cstddef>
#include <cstdint>

#include "firmware/core/byte_codec.hpp"

namespace harmoni::core {

class ParamStore;

enum class FieldType : std::uint8_t { U8 = 0, U32 = 1, U64 = 2, I32 = 3, F32 = 4, F64 = 5 };

struct FieldDesc {
  const char* name;
  const char* unit;
  FieldType type;
};

struct LogFormat {
  std::uint8_t msg_id;
  const char* name;
  const FieldDesc* fields;
  std::uint8_t n_fields;
};

inline constexpr char kLogMagic[8] = {'H', 'R', 'M', 'N', 'L', 'O', 'G', '\0'};
inline constexpr std::uint16_t kLogVersion = 2;
inline constexpr std::uint16_t kLogVersionNoEndRecord = 1;
inline constexpr std::uint16_t kBlockMagic = 0x4B42;
inline constexpr std::size_t kLogHeaderSize = 8 + 2 + 4 + 4;
inline constexpr std::size_t kBlockOverhead = 2 + 4 + 2 + 4;
inline constexpr std::size_t kMaxBlockPayload = 4096;
inline constexpr std::size_t kRecordHeaderSize = 4;

enum class RecordKind : std::uint8_t {
  Format = 'F',
  Params = 'P',
  Data = 'D',
  Dropout = 'X',
  End = 'E'
};

std::size_t field_size(FieldType t);

// Appends records to a caller-owned buffer (the cycle output's log area). Each begin_data()
// ... end() pair writes one data record; a record that does not fit is dropped whole and
// counted, never written in part.
class LogRecordWriter {
 public:
  LogRecordWriter(std::uint8_t* buf, std::size_t cap) : buf_(buf), cap_(cap) {}

  bool write_format(const LogFormat& f);
  // One 'P' record with every parameter's id, name and current value.
  bool write_param_snapshot(const ParamStore& params);
  // One 'P' record with `count` parameters from table index `first` (a long table is written
  // as several records, each small enough for a block; readers append them).
  bool write_param_snapshot(const ParamStore& params, std::size_t first, std::size_t count);
  bool write_dropout(std::uint64_t first_frame, std::uint32_t lost);
  // The end record: the last record of a complete log.
  bool write_end();

  // A data record: fields are written in format order with the typed helpers.
  void begin_data(const LogFormat& f, std::uint64_t frame);
  void u8(std::uint8_t v) { field(FieldType::U8).u8(v); }
  void u32(std::uint32_t v) { field(FieldType::U32).u32(v); }
  void u64(std::uint64_t v) { field(FieldType::U64).u64(v); }
  void i32(std::int32_t v) { field(FieldType::I32).i32(v); }
  void f32(float v) { field(FieldType::F32).f32(v); }
  void f64(double v) { field(FieldType::F64).f64(v); }
  // Returns false (and rolls back) if the record overflowed or its fields did not match.
  bool end();

  std::size_t size() const { return len_; }
  std::uint32_t dropped() const { return dropped_; }

 private:
  ByteWriter& field(FieldType t);

  std::uint8_t* buf_;
  std::size_t cap_;
  std::size_t len_ = 0;
  std::uint32_t dropped_ = 0;
  // State of the open data record.
  ByteWriter rec_{nullptr, 0};
  const LogFormat* open_ = nullptr;
  std::uint8_t next_field_ = 0;
  bool field_mismatch_ = false;
};

// Packs records into CRC-checked blocks. `out` must hold kBlockOverhead + payload_len bytes.
std::size_t encode_block(std::uint32_t seq, const std::uint8_t* payload, std::size_t payload_len,
                         std::uint8_t* out, std::size_t cap);
std::size_t encode_log_header(std::uint32_t build_id, std::uint8_t* out, std::size_t cap);

}  // namespace harmoni::core
