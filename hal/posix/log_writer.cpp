#include "hal/posix/log_writer.hpp"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <string>
#include <vector>

#include "firmware/core/crc32.hpp"
#include "firmware/core/log_format.hpp"
#include "firmware/core/params.hpp"
#include "hal/common/atomic_file.hpp"

namespace harmoni::hal {

std::uint32_t build_id() {
  static const char kVersion[] = "harmoni 0.1.0";
  const std::uint32_t h = core::param_table_hash();
  return core::crc32(&h, sizeof h, core::crc32(kVersion, std::strlen(kVersion)));
}

LogFileWriter::~LogFileWriter() { (void)close(); }

std::string LogFileWriter::open(const std::string& path, const app::Controller& controller,
                                std::uint32_t build_id) {
  // In place, not through a temporary: `harmoni log download` reads the log while it grows.
  if (std::string e = open_output_in_place(path, file_); !e.empty()) return "log: " + e;
  path_ = path;
  std::uint8_t hdr[core::kLogHeaderSize];
  const std::size_t n = core::encode_log_header(build_id, hdr, sizeof hdr);
  if (std::fwrite(hdr, 1, n, file_) != n) return "cannot write log header to '" + path + "'";
  bytes_written_ += n;
  // The description spans blocks record by record (no record is split across two).
  std::vector<std::uint8_t> desc(app::Controller::kLogDescriptionBytes);
  core::LogRecordWriter w(desc.data(), desc.size());
  if (!controller.describe_log(w)) {
    return "the log description (formats and parameter snapshot) needs more than " +
           std::to_string(desc.size()) + " bytes";
  }
  for (std::size_t at = 0; at + core::kRecordHeaderSize <= w.size();) {
    const std::size_t len =
        core::kRecordHeaderSize + (desc[at + 2] | static_cast<std::size_t>(desc[at + 3]) << 8);
    if (len > core::kMaxBlockPayload) {
      return "a log description record of " + std::to_string(len) +
             " bytes does not fit in a block of " + std::to_string(core::kMaxBlockPayload);
    }
    if (!append_records(desc.data() + at, len)) return "cannot write to log '" + path + "'";
    at += len;
  }
  if (!flush_block()) return "cannot write to log '" + path + "'";
  return {};
}

void LogFileWriter::push(const app::CycleOutput& out) {
  if (file_ == nullptr) return;
  if (pending_lost_ > 0) {
    Chunk c;
    c.frame = out.frame;
    core::LogRecordWriter w(c.bytes, sizeof c.bytes);
    w.write_dropout(first_lost_frame_, pending_lost_);
    c.len = static_cast<std::uint16_t>(w.size());
    if (!ring_->try_push(c)) {
      if (!out.log.empty()) {
        ++pending_lost_;
        ++dropped_frames_total_;
      }
      return;
    }
    pending_lost_ = 0;
  }
  if (out.log.empty()) return;
  Chunk c;
  c.frame = out.frame;
  c.len = static_cast<std::uint16_t>(out.log.size());
  std::memcpy(c.bytes, out.log.data(), out.log.size());
  if (!ring_->try_push(c)) {
    if (pending_lost_ == 0) first_lost_frame_ = out.frame;
    ++pending_lost_;
    ++dropped_frames_total_;
  }
}

bool LogFileWriter::append_records(const std::uint8_t* p, std::size_t n) {
  if (block_len_ + n > sizeof block_ && !flush_block()) return false;
  std::memcpy(block_ + block_len_, p, n);
  block_len_ += n;
  return true;
}

bool LogFileWriter::flush_block() {
  if (block_len_ == 0) return !write_error_;
  std::uint8_t out[core::kMaxBlockPayload + core::kBlockOverhead];
  const std::size_t n = core::encode_block(seq_++, block_, block_len_, out, sizeof out);
  if (n == 0 || std::fwrite(out, 1, n, file_) != n) write_error_ = true;
  bytes_written_ += n;
  block_len_ = 0;
  return !write_error_;
}

bool LogFileWriter::drain() {
  Chunk c;
  while (ring_->try_pop(c)) {
    if (!append_records(c.bytes, c.len)) return false;
  }
  return !write_error_;
}

void LogFileWriter::start_thread() {
  stop_ = false;
  thread_ = std::thread([this] {
    while (!stop_.load()) {
      drain();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
}

std::string LogFileWriter::close() {
  if (thread_.joinable()) {
    stop_ = true;
    thread_.join();
  }
  if (file_ == nullptr) return {};
  drain();
  // The end record, last: a log without it reads as cut short.
  std::uint8_t end[core::kRecordHeaderSize];
  core::LogRecordWriter w(end, sizeof end);
  if (!w.write_end() || !append_records(end, w.size())) write_error_ = true;
  flush_block();
  const bool ok = !write_error_ && std::fclose(file_) == 0;
  file_ = nullptr;
  return ok ? std::string() : "writing log '" + path_ + "' failed";
}

}  // namespace harmoni::hal
