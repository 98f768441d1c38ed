#include "tests/fuzz/fuzz_seeds.hpp"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>

#include "firmware/core/byte_codec.hpp"
#include "firmware/core/params.hpp"
#include "hal/loop/trace_file.hpp"
#include "hal/posix/host_link_key.hpp"
#include "hal/posix/host_link_protocol.hpp"
#include "hal/posix/param_file.hpp"
#include "hal/replay/synthetic_input.hpp"
#include "hal/ydlidar/ydlidar_protocol.hpp"
#include "host/cli/param_toml.hpp"

namespace harmoni::fuzz {
namespace {

std::vector<std::uint8_t> read(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

std::vector<std::uint8_t> host_link_seed() {
  // A signed status answer: header, two self-describing entries, MAC, CRC.
  std::uint8_t k[hal::kLinkKeyBytes];
  for (std::size_t i = 0; i < hal::kLinkKeyBytes; ++i) k[i] = static_cast<std::uint8_t>(0x40 + i);
  hal::LinkKey key;
  key.set(k);
  std::uint8_t payload[256];
  core::ByteWriter w(payload, sizeof payload);
  hal::link::StatusEntry a;
  a.name = "frames";
  a.u = 12345;
  hal::link::StatusEntry b;
  b.name = "mode";
  b.kind = hal::link::StatusKind::kText;
  b.text = "NAV";
  hal::link::encode_status_entry(w, a);
  hal::link::encode_status_entry(w, b);
  hal::link::FrameHeader h;
  h.type = static_cast<std::uint8_t>(hal::link::MsgType::kStatus) | hal::link::kResponseBit;
  h.session = 0x1122334455667788ull;
  h.seq = 7;
  std::vector<std::uint8_t> out(hal::link::kMaxFrame);
  out.resize(hal::link::encode_frame(h, payload, w.size(), &key, out.data(), out.size()));
  return out;
}

std::vector<std::uint8_t> trace_seed() {
  // A small map, a goal and three synthetic frames.
  auto map = std::make_shared<nav::OccupancyGrid>();
  map->geometry.width = 6;
  map->geometry.height = 4;
  for (int i = 0; i < map->geometry.cells(); ++i) {
    map->cells[static_cast<std::size_t>(i)] = i % 5 == 0 ? nav::kOccOccupied : nav::kOccFree;
  }
  hal::TraceWriter tw;
  tw.set_init(hal::TraceInit{map, true, nav::Pose2{1.0, 0.5, 0.0}});
  hal::SyntheticInput gen(1);
  auto in = std::make_unique<app::CycleInput>();
  for (int f = 0; f < 3; ++f) {
    gen.next(*in);
    tw.append(*in);
  }
  return hal::serialize_trace(tw);
}

std::vector<std::uint8_t> param_file_seed() {
  // Both copies, as after two saves: A (seq 1) in the first slot, B (seq 2) in the second.
  std::vector<double> v;
  for (const auto& d : core::kParamTable) v.push_back(d.def);
  std::vector<std::uint8_t> out = hal::encode_param_copy(1, v.data());
  out.resize(hal::kParamFileSlotSize, 0);
  v[core::param_index(static_cast<std::uint16_t>(core::ParamId::kModesGraspMax))] = 0.6;
  const std::vector<std::uint8_t> b = hal::encode_param_copy(2, v.data());
  out.insert(out.end(), b.begin(), b.end());
  return out;
}

std::vector<std::uint8_t> param_toml_seed() {
  char* buf = nullptr;
  std::size_t len = 0;
  std::FILE* f = open_memstream(&buf, &len);
  cli::write_param_toml(f, "fuzz seed", [](const core::ParamDef& d) { return d.def; });
  std::fclose(f);
  std::vector<std::uint8_t> out(buf, buf + len);
  std::free(buf);
  return out;
}

std::vector<std::uint8_t> map_seed(const std::string& src) {
  // The shipped room's YAML, a NUL, then a small P5 image with all three kinds of cell.
  std::vector<std::uint8_t> out = read(src + "/hal/sim/scenarios/paper_room.yaml");
  out.push_back(0);
  const std::string pgm = "P5\n# fuzz seed\n5 3\n255\n";
  out.insert(out.end(), pgm.begin(), pgm.end());
  const std::uint8_t pixels[15] = {0, 254, 205, 254, 0, 254, 254, 205, 0, 254, 0, 0, 254, 254, 205};
  out.insert(out.end(), pixels, pixels + sizeof pixels);
  return out;
}

std::vector<std::uint8_t> ydlidar_seed() {
  // The scan descriptor, then two revolutions of 240 samples (a zero packet and 40-sample
  // packets, some no-returns), a bad check code, noise and a truncated packet between them.
  std::vector<std::uint8_t> out;
  std::uint8_t b[hal::ydlidar::kMaxPacketBytes];
  out.insert(out.end(), b, b + hal::ydlidar::encode_descriptor(hal::ydlidar::kTypeScan, 1, 5, b));
  std::uint16_t s[hal::ydlidar::kMaxSamples];
  for (int rev = 0; rev < 3; ++rev) {
    s[0] = 4000;
    out.insert(out.end(), b, b + hal::ydlidar::encode_packet(true, 0.0, 0.0, s, 1, b));
    for (int k = 1; k < 240; k += 40) {
      const int n = k + 40 <= 240 ? 40 : 240 - k;
      for (int i = 0; i < n; ++i) s[i] = static_cast<std::uint16_t>(i % 7 == 0 ? 0 : 2000 + 37 * i);
      const std::size_t len =
          hal::ydlidar::encode_packet(false, 1.5 * k, 1.5 * (k + n - 1), s,
                                      static_cast<std::size_t>(n), b, rev == 1 && k == 41);
      out.insert(out.end(), b, b + (rev == 2 && k == 81 ? len / 2 : len));
      if (k == 121) out.insert(out.end(), {0x00, 0xAA, 0x13, 0xA5, 0x5A});
    }
  }
  return out;
}

}  // namespace

std::vector<std::string> seeded_targets() {
  return {"fuzz_host_link", "fuzz_trace_reader", "fuzz_param_file", "fuzz_param_toml",
          "fuzz_scenario",  "fuzz_map_loader",   "fuzz_robot_file", "fuzz_ydlidar_parser"};
}

std::vector<std::uint8_t> seed_for(const std::string& target, const std::string& source_dir) {
  if (target == "fuzz_host_link") return host_link_seed();
  if (target == "fuzz_trace_reader") return trace_seed();
  if (target == "fuzz_param_file") return param_file_seed();
  if (target == "fuzz_param_toml") return param_toml_seed();
  if (target == "fuzz_scenario") return read(source_dir + "/hal/sim/scenarios/paper.toml");
  if (target == "fuzz_map_loader") return map_seed(source_dir);
  if (target == "fuzz_robot_file") return read(source_dir + "/hal/robot/hunter-panda.toml");
  if (target == "fuzz_ydlidar_parser") return ydlidar_seed();
  return {};
}

void protected_range(const std::string& target, std::size_t& offset, std::size_t& length) {
  offset = 0;
  length = 0;
  (void)target;  // every byte may be mutated: declared sizes are checked before allocating
}

}  // namespace harmoni::fuzz
