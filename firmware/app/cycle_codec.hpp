#pragma once
// Byte-exact serialisation of CycleInput and CycleOutput (little-endian, field by field, no
// padding): recorded traces, replay and the determinism hash all use it, so a trace recorded on
// x86-64 replays on aarch64 and both hash the same bytes.
#include <cstddef>
#include <cstdint>

#include "firmware/app/cycle_io.hpp"
#include "firmware/core/byte_codec.hpp"

namespace harmoni::app {

// 3: traces carry the init section; 4: a marker detection carries reproj_err_px and age_frames,
// telemetry markers_rejected. The trace reader refuses any other version.
inline constexpr std::uint16_t kCycleCodecVersion = 4;
// Upper bounds of one encoded record, for callers' buffers.
inline constexpr std::size_t kMaxEncodedInput = 4096;
inline constexpr std::size_t kMaxEncodedOutput = 2048;

void encode_input(const CycleInput& in, core::ByteWriter& w);
// Returns false if the bytes are not a valid input record (short, or a count above capacity).
bool decode_input(core::ByteReader& r, CycleInput& in);
void encode_output(const CycleOutput& out, core::ByteWriter& w);

// FNV-1a 64 over the encoded output: chained frame after frame it is the determinism hash.
std::uint64_t hash_output(const CycleOutput& out, std::uint64_t h);
inline constexpr std::uint64_t kHashSeed = 0xcbf29ce484222325ull;

}  // namespace harmoni::app
