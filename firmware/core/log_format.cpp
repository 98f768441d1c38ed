#include "firmware/core/log_format.hpp"

#include <cstring>

#include "firmware/core/crc32.hpp"
#include "firmware/core/params.hpp"

namespace harmoni::core {

std::size_t field_size(FieldType t) {
  switch (t) {
    case FieldType::U8:
      return 1;
    case FieldType::U32:
    case FieldType::I32:
    case FieldType::F32:
      return 4;
    case FieldType::U64:
    case FieldType::F64:
      return 8;
  }
  return 0;
}

namespace {

// Writes a record header with a placeholder length; returns a writer positioned at the body.
bool finish_record(ByteWriter& w, std::size_t& len, std::uint32_t& dropped) {
  if (!w.ok() || w.size() - kRecordHeaderSize > 0xFFFFu) {
    ++dropped;
    return false;
  }
  w.patch_u16(2, static_cast<std::uint16_t>(w.size() - kRecordHeaderSize));
  len += w.size();
  return true;
}

}  // namespace

bool LogRecordWriter::write_format(const LogFormat& f) {
  ByteWriter w(buf_ + len_, cap_ - len_);
  w.u8(static_cast<std::uint8_t>(RecordKind::Format));
  w.u8(f.msg_id);
  w.u16(0);
  w.str(f.name);
  w.u8(f.n_fields);
  for (std::uint8_t i = 0; i < f.n_fields; ++i) {
    w.str(f.fields[i].name);
    w.str(f.fields[i].unit);
    w.u8(static_cast<std::uint8_t>(f.fields[i].type));
  }
  return finish_record(w, len_, dropped_);
}

bool LogRecordWriter::write_param_snapshot(const ParamStore& params) {
  return write_param_snapshot(params, 0, kParamCount);
}

bool LogRecordWriter::write_param_snapshot(const ParamStore& params, std::size_t first,
                                           std::size_t count) {
  if (first > kParamCount) first = kParamCount;
  if (count > kParamCount - first) count = kParamCount - first;
  ByteWriter w(buf_ + len_, cap_ - len_);
  w.u8(static_cast<std::uint8_t>(RecordKind::Params));
  w.u8(0);
  w.u16(0);
  w.u16(static_cast<std::uint16_t>(count));
  for (std::size_t i = first; i < first + count; ++i) {
    w.u16(kParamTable[i].id);
    w.str(kParamTable[i].name);
    w.f64(params.value_at(i));
  }
  return finish_record(w, len_, dropped_);
}

bool LogRecordWriter::write_end() {
  ByteWriter w(buf_ + len_, cap_ - len_);
  w.u8(static_cast<std::uint8_t>(RecordKind::End));
  w.u8(0);
  w.u16(0);
  return finish_record(w, len_, dropped_);
}

bool LogRecordWriter::write_dropout(std::uint64_t first_frame, std::uint32_t lost) {
  ByteWriter w(buf_ + len_, cap_ - len_);
  w.u8(static_cast<std::uint8_t>(RecordKind::Dropout));
  w.u8(0);
  w.u16(0);
  w.u64(first_frame);
  w.u32(lost);
  return finish_record(w, len_, dropped_);
}

void LogRecordWriter::begin_data(const LogFormat& f, std::uint64_t frame) {
  rec_ = ByteWriter(buf_ + len_, cap_ - len_);
  open_ = &f;
  next_field_ = 0;
  field_mismatch_ = false;
  rec_.u8(static_cast<std::uint8_t>(RecordKind::Data));
  rec_.u8(f.msg_id);
  rec_.u16(0);
  rec_.u64(frame);
}

ByteWriter& LogRecordWriter::field(FieldType t) {
  if (open_ == nullptr || next_field_ >= open_->n_fields || open_->fields[next_field_].type != t) {
    field_mismatch_ = true;
  }
  ++next_field_;
  return rec_;
}

bool LogRecordWriter::end() {
  const bool complete = open_ != nullptr && next_field_ == open_->n_fields && !field_mismatch_;
  open_ = nullptr;
  if (!complete) {
    ++dropped_;
    return false;
  }
  return finish_record(rec_, len_, dropped_);
}

std::size_t encode_block(std::uint32_t seq, const std::uint8_t* payload, std::size_t payload_len,
                         std::uint8_t* out, std::size_t cap) {
  if (payload_len > kMaxBlockPayload) return 0;
  ByteWriter w(out, cap);
  w.u16(kBlockMagic);
  w.u32(seq);
  w.u16(static_cast<std::uint16_t>(payload_len));
  w.bytes(payload, payload_len);
  if (!w.ok()) return 0;
  const std::uint32_t crc = crc32(out + 2, w.size() - 2);
  w.u32(crc);
  return w.ok() ? w.size() : 0;
}

std::size_t encode_log_header(std::uint32_t build_id, std::uint8_t* out, std::size_t cap) {
  ByteWriter w(out, cap);
  w.bytes(kLogMagic, sizeof kLogMagic);
  w.u16(kLogVersion);
  w.u32(build_id);
  w.u32(param_table_hash());
  return w.ok() ? w.size() : 0;
}

}  // namespace harmoni::core
