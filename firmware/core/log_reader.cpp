#include "firmware/core/log_reader.hpp"

#include <cstring>

#include "firmware/core/byte_codec.hpp"
#include "firmware/core/crc32.hpp"

namespace harmoni::core {

const char* log_status_text(LogStatus s) {
  switch (s) {
    case LogStatus::kOk:
      return "ok";
    case LogStatus::kEnd:
      return "end of log";
    case LogStatus::kBadHeader:
      return "not a HARMONI log (bad header)";
    case LogStatus::kTruncatedBlock:
      return "log is truncated inside a block";
    case LogStatus::kBadBlockMagic:
      return "block marker missing (corrupted data)";
    case LogStatus::kBadBlockCrc:
      return "block CRC mismatch (corrupted data)";
    case LogStatus::kBlockSeqGap:
      return "block sequence number jumps (blocks missing)";
    case LogStatus::kBadRecord:
      return "malformed record inside a block";
    case LogStatus::kNoEndRecord:
      return "truncated: no end record (the log was cut or never closed)";
    case LogStatus::kDataAfterEnd:
      return "data after the end record";
  }
  return "?";
}

std::size_t ParsedFormat::data_size() const {
  std::size_t n = 0;
  for (std::uint8_t i = 0; i < n_fields; ++i) n += field_size(fields[i].type);
  return n;
}

bool parse_format(const LogRecordView& r, ParsedFormat& out) {
  if (r.kind != RecordKind::Format) return false;
  ByteReader rd(r.body, r.body_len);
  out.msg_id = r.msg_id;
  rd.str(out.name, sizeof out.name);
  out.n_fields = rd.u8();
  if (!rd.ok() || out.n_fields > kMaxFields) return false;
  for (std::uint8_t i = 0; i < out.n_fields; ++i) {
    rd.str(out.fields[i].name, sizeof out.fields[i].name);
    rd.str(out.fields[i].unit, sizeof out.fields[i].unit);
    const std::uint8_t t = rd.u8();
    if (!rd.ok() || t > static_cast<std::uint8_t>(FieldType::F64)) return false;
    out.fields[i].type = static_cast<FieldType>(t);
  }
  return rd.ok() && rd.remaining() == 0;
}

bool parse_dropout(const LogRecordView& r, std::uint64_t& first_frame, std::uint32_t& lost) {
  if (r.kind != RecordKind::Dropout) return false;
  ByteReader rd(r.body, r.body_len);
  first_frame = rd.u64();
  lost = rd.u32();
  return rd.ok() && rd.remaining() == 0;
}

bool LogReader::fail(LogStatus s, std::size_t at) {
  status_ = s;
  error_offset_ = at;
  have_block_ = false;
  return false;
}

bool LogReader::read_header(LogHeader& h) {
  ByteReader rd(data_, len_);
  char magic[8];
  rd.bytes(magic, sizeof magic);
  h.version = rd.u16();
  h.build_id = rd.u32();
  h.param_table_hash = rd.u32();
  if (!rd.ok() || std::memcmp(magic, kLogMagic, sizeof magic) != 0 ||
      (h.version != kLogVersion && h.version != kLogVersionNoEndRecord)) {
    return fail(LogStatus::kBadHeader, 0);
  }
  needs_end_ = h.version != kLogVersionNoEndRecord;
  pos_ = kLogHeaderSize;
  block_end_ = pos_;
  return true;
}

bool LogReader::load_block() {
  if (pos_ == len_) {
    if (needs_end_) return fail(LogStatus::kNoEndRecord, pos_);
    status_ = LogStatus::kEnd;
    return false;
  }
  if (len_ - pos_ < kBlockOverhead) return fail(LogStatus::kTruncatedBlock, pos_);
  ByteReader rd(data_ + pos_, len_ - pos_);
  if (rd.u16() != kBlockMagic) return fail(LogStatus::kBadBlockMagic, pos_);
  const std::uint32_t seq = rd.u32();
  const std::size_t plen = rd.u16();
  if (plen > kMaxBlockPayload) return fail(LogStatus::kBadBlockMagic, pos_);
  if (rd.remaining() < plen + 4) return fail(LogStatus::kTruncatedBlock, pos_);
  rd.skip(plen);
  const std::uint32_t crc = rd.u32();
  if (crc32(data_ + pos_ + 2, 4 + 2 + plen) != crc) return fail(LogStatus::kBadBlockCrc, pos_);
  if (blocks_ > 0 && seq != seq_ + 1) return fail(LogStatus::kBlockSeqGap, pos_);
  seq_ = seq;
  payload_off_ = pos_ + 8;
  payload_ = data_ + payload_off_;
  payload_len_ = plen;
  rec_pos_ = 0;
  pos_ += kBlockOverhead + plen;
  ++blocks_;
  have_block_ = true;
  return true;
}

bool LogReader::next(LogRecordView& r) {
  if (status_ != LogStatus::kOk) return false;
  while (!have_block_ || rec_pos_ == payload_len_) {
    if (have_block_) block_end_ = pos_;
    have_block_ = false;
    if (!load_block()) return false;
  }
  const std::size_t at = payload_off_ + rec_pos_;
  ByteReader rd(payload_ + rec_pos_, payload_len_ - rec_pos_);
  const std::uint8_t kind = rd.u8();
  const std::uint8_t id = rd.u8();
  const std::size_t blen = rd.u16();
  const bool kind_ok =
      kind == 'F' || kind == 'P' || kind == 'D' || kind == 'X' || (kind == 'E' && needs_end_);
  if (!rd.ok() || !kind_ok || rd.remaining() < blen) return fail(LogStatus::kBadRecord, at);
  if (kind == 'E') {
    // The end: nothing may follow it, in its block or after.
    const std::size_t after = rec_pos_ + kRecordHeaderSize + blen;
    if (blen != 0 || after != payload_len_ || pos_ != len_) {
      return fail(LogStatus::kDataAfterEnd, after != payload_len_ ? payload_off_ + after : pos_);
    }
    block_end_ = pos_;
    have_block_ = false;
    status_ = LogStatus::kEnd;
    return false;
  }
  r.kind = static_cast<RecordKind>(kind);
  r.msg_id = id;
  r.body = payload_ + rec_pos_ + kRecordHeaderSize;
  r.body_len = blen;
  r.offset = at;
  r.block_seq = seq_;
  rec_pos_ += kRecordHeaderSize + blen;
  return true;
}

}  // namespace harmoni::core
