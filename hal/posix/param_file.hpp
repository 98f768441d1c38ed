#pragma once
// Persisted parameters on the target (DESIGN §5). The file holds two copies of the store, written
// alternately; each copy carries a sequence number and its own CRC. A save overwrites the older
// copy only, so a crash or power loss half-way through a write leaves the newer copy intact, and
// loading falls back to the last good copy and says so.
//
// Every entry describes its parameter (id, name, type, the default when it was saved), so a copy
// written by a build with another parameter table still loads, per id: an id this build does not
// know, a type that changed and a value now out of range are each dropped with a sentence naming
// the parameter; the rest loads. A value that was saved at its default then follows this build's
// default (nobody had set it). A parameter the copy does not hold keeps its default.
//
//   copy  := "HRMNPRM2" u32 seq u16 count entry*count u32 crc32  (crc32 over all before it)
//   entry := u16 id u8 type f64 value f64 default u8 len char name[len]
//   file  := copy A at offset 0, copy B at offset kParamFileSlotSize (fixed: the table may grow)
//
// The first format is still read, so that its values survive the upgrade: "HRMNPAR\0" u32
// schema_crc u32 seq u16 count (u16 id, f64 value)*count u32 crc32, its two copies back to back.
// Its entries carry no name or type: they are checked against this build's definition of the id.
// The first save after loading it goes to copy B, which lies past both old copies.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "firmware/core/params.hpp"

namespace harmoni::hal {

inline constexpr std::size_t kParamFileSlotSize = 16384;

struct ParamFileLoad {
  bool found = false;                         // the file exists
  bool loaded = false;                        // a good copy was read into `values`
  bool legacy = false;                        // that copy is in the first format
  std::uint32_t seq = 0;                      // sequence number of the copy in use
  char copy = '-';                            // 'A' or 'B'
  std::vector<core::ParamAssignment> values;  // the copy's values this build takes, by id
  std::size_t dropped = 0;                    // saved values refused, each named in `notes`
  std::vector<std::string> notes;             // what was wrong, for the operator: one line each
  std::string error;  // non-empty when nothing usable was found although the file exists
};

// Reads both copies, picks the good one with the higher sequence number and takes from it what
// this build's table accepts.
ParamFileLoad load_param_file(const std::string& path);
// The same for the file's bytes (`path` names it in the notes); no file access.
ParamFileLoad parse_param_file(const std::uint8_t* data, std::size_t size, const std::string& path);

class ParamFileWriter {
 public:
  // Continue after a load: the next save goes to the other copy with seq + 1.
  void resume(const ParamFileLoad& l);
  // Writes values[i] (kParamTable order) as the next copy, then fsyncs. Returns "" or error.
  std::string save(const std::string& path, const double* values);
  std::uint32_t seq() const { return seq_; }

 private:
  std::uint32_t seq_ = 0;
  int next_slot_ = 0;
};

// One entry of a copy, as saved.
struct ParamFileEntry {
  std::uint16_t id = 0;
  std::string name;
  core::ParamType type = core::ParamType::Float;
  double value = 0.0;
  double def = 0.0;  // the default of the build that saved it
};

// This build's table holding values[i] (kParamTable order).
std::vector<ParamFileEntry> param_file_entries(const double* values);
// An encoded copy; tests write copies of other tables with it.
std::vector<std::uint8_t> encode_param_copy(std::uint32_t seq,
                                            const std::vector<ParamFileEntry>& entries);
std::vector<std::uint8_t> encode_param_copy(std::uint32_t seq, const double* values);

}  // namespace harmoni::hal
