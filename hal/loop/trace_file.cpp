#include "hal/loop/trace_file.hpp"

#include <algorithm>
#include <cstring>

#include "firmware/app/cycle_codec.hpp"
#include "firmware/core/byte_codec.hpp"
#include "firmware/core/crc32.hpp"
#include "hal/common/atomic_file.hpp"
#include "hal/common/read_file.hpp"

namespace harmoni::hal {
namespace {

// Format 2 ("HRMNTR2"): the header and init section carry a CRC. Format 1 ("HRMNTRC", no CRC
// over the map and goal) is refused: a damaged map would replay without a word.
constexpr char kTraceMagic[8] = {'H', 'R', 'M', 'N', 'T', 'R', '2', '\0'};
constexpr char kTraceMagicV1[8] = {'H', 'R', 'M', 'N', 'T', 'R', 'C', '\0'};
constexpr std::size_t kTraceHeader = 8 + 2 + 4;
// The smallest record: u32 length, an encoded input of at least one byte, u32 CRC.
constexpr std::size_t kMinRecordBytes = 4 + 1 + 4;

}  // namespace

void TraceWriter::append(const app::CycleInput& in) {
  std::uint8_t buf[app::kMaxEncodedInput];
  core::ByteWriter w(buf, sizeof buf);
  app::encode_input(in, w);
  std::uint8_t frame_hdr[4];
  core::ByteWriter h(frame_hdr, 4);
  h.u32(static_cast<std::uint32_t>(w.size()));
  std::uint8_t crc_b[4];
  core::ByteWriter c(crc_b, 4);
  c.u32(core::crc32(buf, w.size()));
  body_.insert(body_.end(), frame_hdr, frame_hdr + 4);
  body_.insert(body_.end(), buf, buf + w.size());
  body_.insert(body_.end(), crc_b, crc_b + 4);
  ++frames_;
}

std::vector<std::uint8_t> serialize_trace(const TraceWriter& w) {
  std::vector<std::uint8_t> out(kTraceHeader);
  core::ByteWriter h(out.data(), out.size());
  h.bytes(kTraceMagic, 8);
  h.u16(app::kCycleCodecVersion);
  h.u32(static_cast<std::uint32_t>(w.frames()));
  const TraceInit& init = w.init();
  const nav::OccupancyGrid* map = init.map.get();
  const std::size_t cells = map ? static_cast<std::size_t>(map->geometry.cells()) : 0;
  std::vector<std::uint8_t> ib(1 + 24 + 8 + 24 + cells);
  core::ByteWriter iw(ib.data(), ib.size());
  iw.u8(static_cast<std::uint8_t>((map ? 1 : 0) | (init.has_goal ? 2 : 0)));
  if (init.has_goal) {
    iw.f64(init.goal.x_m);
    iw.f64(init.goal.y_m);
    iw.f64(init.goal.yaw_rad);
  }
  if (map != nullptr) {
    iw.i32(map->geometry.width);
    iw.i32(map->geometry.height);
    iw.f64(map->geometry.resolution_m);
    iw.f64(map->geometry.origin_x_m);
    iw.f64(map->geometry.origin_y_m);
    iw.bytes(map->cells.data(), cells);
  }
  out.insert(out.end(), ib.begin(), ib.begin() + static_cast<std::ptrdiff_t>(iw.size()));
  std::uint8_t crc_b[4];
  core::ByteWriter cw(crc_b, 4);
  cw.u32(core::crc32(out.data(), out.size()));  // header and init section
  out.insert(out.end(), crc_b, crc_b + 4);
  out.insert(out.end(), w.bytes().begin(), w.bytes().end());
  return out;
}

std::string TraceWriter::save(const std::string& path) const {
  const std::vector<std::uint8_t> all = serialize_trace(*this);
  // Renamed into place: an interrupted save never leaves a half-written trace under the name.
  return write_file_atomically(path, all.data(), all.size());
}

std::string parse_trace(const std::vector<std::uint8_t>& bytes, Trace& out) {
  out.frames.clear();
  core::ByteReader r(bytes.data(), bytes.size());
  char magic[8];
  r.bytes(magic, 8);
  const std::uint16_t version = r.u16();
  const std::uint32_t count = r.u32();
  if (r.ok() && std::memcmp(magic, kTraceMagicV1, 8) == 0) {
    return "trace format 1 (no CRC over its map and goal) is no longer read: record it again "
           "with this build (harmoni sim --trace, harmoni trace synth)";
  }
  if (!r.ok() || std::memcmp(magic, kTraceMagic, 8) != 0) return "not a HARMONI input trace";
  if (version != app::kCycleCodecVersion) {
    return "trace codec version " + std::to_string(version) + ", this build reads version " +
           std::to_string(app::kCycleCodecVersion) +
           " only: record it again with this build (harmoni sim --trace, harmoni trace synth)";
  }
  out.init = TraceInit{};
  const std::uint8_t flags = r.u8();
  if (!r.ok() || flags > 3) return "trace init section is damaged";
  if ((flags & 2) != 0) {
    out.init.has_goal = true;
    out.init.goal.x_m = r.f64();
    out.init.goal.y_m = r.f64();
    out.init.goal.yaw_rad = r.f64();
  }
  if ((flags & 1) != 0) {
    auto map = std::make_shared<nav::OccupancyGrid>();
    map->geometry.width = r.i32();
    map->geometry.height = r.i32();
    map->geometry.resolution_m = r.f64();
    map->geometry.origin_x_m = r.f64();
    map->geometry.origin_y_m = r.f64();
    const nav::GridGeometry& g = map->geometry;
    if (!r.ok() || g.width <= 0 || g.height <= 0 || g.width > nav::kMaxGridWidth ||
        g.height > nav::kMaxGridHeight ||
        !r.bytes(map->cells.data(), static_cast<std::size_t>(g.cells()))) {
      return "trace map is damaged or larger than the planner's grid";
    }
    out.init.map = map;
  }
  const std::size_t init_end = r.pos();
  const std::uint32_t init_crc = r.u32();
  if (!r.ok() || init_crc != core::crc32(bytes.data(), init_end)) {
    out.init = TraceInit{};
    return "trace header or init section (map, goal) is damaged: CRC mismatch";
  }
  // The declared count against what the file can hold, before anything is allocated for it.
  if (count > r.remaining() / kMinRecordBytes) {
    return "trace header claims " + std::to_string(count) + " frames but the file holds at most " +
           std::to_string(r.remaining() / kMinRecordBytes);
  }
  // Grown as frames decode: a count is only a claim until its frames are there.
  out.frames.reserve(std::min<std::size_t>(count, 65536));
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::size_t at = r.pos();
    const std::uint32_t len = r.u32();
    if (!r.ok() || len > r.remaining() || r.remaining() - len < 4) {
      return "trace truncated at frame " + std::to_string(i) + " (byte " + std::to_string(at) + ")";
    }
    const std::uint8_t* rec = bytes.data() + r.pos();
    r.skip(len);
    const std::uint32_t crc = r.u32();
    if (crc != core::crc32(rec, len)) {
      return "trace CRC mismatch at frame " + std::to_string(i) + " (byte " + std::to_string(at) +
             ")";
    }
    core::ByteReader fr(rec, len);
    app::CycleInput in;
    if (!app::decode_input(fr, in) || fr.remaining() != 0) {
      return "trace frame " + std::to_string(i) + " does not decode (byte " + std::to_string(at) +
             ")";
    }
    out.frames.push_back(in);
  }
  if (r.remaining() != 0) return "trace has trailing bytes after its last frame";
  return {};
}

std::string load_trace(const std::string& path, Trace& out) {
  std::vector<std::uint8_t> bytes;
  if (std::string e = read_regular_file(path, kMaxTraceBytes, bytes, "trace"); !e.empty()) {
    return e;
  }
  std::string err = parse_trace(bytes, out);
  return err.empty() ? err : path + ": " + err;
}

}  // namespace harmoni::hal
