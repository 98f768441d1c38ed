#pragma once
// Writes the firmware's log records to a file (format in firmware/core/log_format.hpp). The
// real-time side only copies the frame's records into a lock-free ring (push); a writer thread,
// or the caller in offline runs, drains the ring into CRC-checked blocks. When the ring is full
// the frame's records are dropped, counted, and a dropout record marks the gap.
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "firmware/app/controller.hpp"
#include "firmware/core/spsc_ring.hpp"

namespace harmoni::hal {

// The build id in log headers: a CRC over the version string and the parameter-table hash.
std::uint32_t build_id();

class LogFileWriter {
 public:
  struct Chunk {
    std::uint64_t frame = 0;
    std::uint16_t len = 0;
    std::uint8_t bytes[app::kMaxLogBytes]{};
  };
  static constexpr std::size_t kRingChunks = 256;

  ~LogFileWriter();

  // Opens the file and writes the header, the formats and the parameter snapshot.
  // Returns an empty string on success.
  std::string open(const std::string& path, const app::Controller& controller,
                   std::uint32_t build_id);
  // Real-time safe: copies the frame's records into the ring, never blocks.
  void push(const app::CycleOutput& out);
  // Starts a thread that drains the ring every millisecond; without it, call drain().
  void start_thread();
  // Writes everything queued so far into blocks. Returns false on a write error.
  bool drain();
  // Stops the thread, drains, flushes the last block and closes. Returns an error or "".
  std::string close();

  std::uint64_t dropped_frames() const { return dropped_frames_total_; }
  std::uint64_t bytes_written() const { return bytes_written_; }

 private:
  bool append_records(const std::uint8_t* p, std::size_t n);
  bool flush_block();

  std::FILE* file_ = nullptr;
  std::string path_;
  std::unique_ptr<core::SpscRing<Chunk, kRingChunks>> ring_ =
      std::make_unique<core::SpscRing<Chunk, kRingChunks>>();
  // Producer-side dropout bookkeeping.
  std::uint32_t pending_lost_ = 0;
  std::uint64_t first_lost_frame_ = 0;
  std::uint64_t dropped_frames_total_ = 0;
  // Consumer side.
  std::uint8_t block_[core::kMaxBlockPayload]{};
  std::size_t block_len_ = 0;
  std::uint32_t seq_ = 0;
  std::uint64_t bytes_written_ = 0;
  bool write_error_ = false;
  std::thread thread_;
  std::atomic<bool> stop_{false};
};

}  // namespace harmoni::hal
