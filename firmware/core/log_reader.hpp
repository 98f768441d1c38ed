#pragma once
// Decodes a log (format in log_format.hpp) from memory. It checks every block's magic, sequence
// and CRC and every record's framing, and stops at the first damage, saying at which byte offset
// and why; everything before the damage is still delivered. Pure and allocation-free, so the
// same code runs in the host tools and under the fuzzer.
#include <cstddef>
#include <cstdint>

#include "firmware/core/log_format.hpp"

namespace harmoni::core {

struct LogHeader {
  std::uint16_t version = 0;
  std::uint32_t build_id = 0;
  std::uint32_t param_table_hash = 0;
};

struct LogRecordView {
  RecordKind kind = RecordKind::Data;
  std::uint8_t msg_id = 0;
  const std::uint8_t* body = nullptr;
  std::size_t body_len = 0;
  std::size_t offset = 0;  // byte offset of the record in the file
  std::uint32_t block_seq = 0;
};

inline constexpr std::size_t kMaxFields = 64;
inline constexpr std::size_t kMaxNameLen = 64;

struct ParsedField {
  char name[kMaxNameLen]{};
  char unit[kMaxNameLen]{};
  FieldType type = FieldType::U8;
};

struct ParsedFormat {
  std::uint8_t msg_id = 0;
  char name[kMaxNameLen]{};
  std::uint8_t n_fields = 0;
  ParsedField fields[kMaxFields]{};
  std::size_t data_size() const;  // bytes of fields after the frame number
};

bool parse_format(const LogRecordView& r, ParsedFormat& out);
bool parse_dropout(const LogRecordView& r, std::uint64_t& first_frame, std::uint32_t& lost);

enum class LogStatus : std::uint8_t {
  kOk = 0,
  kEnd,  // clean end of file
  kBadHeader,
  kTruncatedBlock,
  kBadBlockMagic,
  kBadBlockCrc,
  kBlockSeqGap,
  kBadRecord,
  kNoEndRecord,   // version 2: the file ends without the end record (cut, or never closed)
  kDataAfterEnd,  // bytes after the end record
};

const char* log_status_text(LogStatus s);

class LogReader {
 public:
  LogReader(const std::uint8_t* data, std::size_t len) : data_(data), len_(len) {}

  bool read_header(LogHeader& h);
  // Next record, or false at the end or at damage: then status() and error_offset() tell.
  bool next(LogRecordView& r);

  LogStatus status() const { return status_; }
  std::size_t error_offset() const { return error_offset_; }
  std::size_t blocks_read() const { return blocks_; }
  std::size_t good_bytes() const { return block_end_; }  // bytes up to the last good block

 private:
  bool load_block();
  bool fail(LogStatus s, std::size_t at);

  const std::uint8_t* data_;
  std::size_t len_;
  std::size_t pos_ = 0;  // next block starts here
  std::size_t block_end_ = 0;
  const std::uint8_t* payload_ = nullptr;
  std::size_t payload_len_ = 0;
  std::size_t payload_off_ = 0;  // file offset of the payload
  std::size_t rec_pos_ = 0;
  std::uint32_t seq_ = 0;
  std::size_t blocks_ = 0;
  bool have_block_ = false;
  bool needs_end_ = true;  // version 2 and later end with an end record
  LogStatus status_ = LogStatus::kOk;
  std::size_t error_offset_ = 0;
};

}  // namespace harmoni::core
