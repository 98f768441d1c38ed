// Host-link frames, MAC and key files (hal/posix/host_link_protocol, host_link_key).
#include "hal/posix/host_link_protocol.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "firmware/core/crc32.hpp"
#include "hal/posix/host_link_impl.hpp"
#include "hal/posix/host_link_key.hpp"

namespace harmoni::hal {
namespace {

using link::DecodeStatus;

std::string temp_path(const char* name) {
  return std::string(::testing::TempDir()) + "harmoni_link_" + name;
}

void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary);
  f << bytes;
}

LinkKey test_key(std::uint8_t fill) {
  std::uint8_t k[kLinkKeyBytes];
  for (std::size_t i = 0; i < kLinkKeyBytes; ++i) k[i] = static_cast<std::uint8_t>(fill + i);
  LinkKey key;
  key.set(k);
  return key;
}

std::vector<std::uint8_t> frame(const link::FrameHeader& h, const std::vector<std::uint8_t>& p,
                                const LinkKey* key) {
  std::vector<std::uint8_t> out(link::kMaxFrame);
  out.resize(link::encode_frame(h, p.data(), p.size(), key, out.data(), out.size()));
  return out;
}

void fix_crc(std::vector<std::uint8_t>& f) {
  const std::uint32_t c = core::crc32(f.data(), f.size() - 4);
  for (int i = 0; i < 4; ++i) f[f.size() - 4 + i] = static_cast<std::uint8_t>(c >> (8 * i));
}

TEST(HostLinkFrame, RoundTripsHeaderAndPayload) {
  link::FrameHeader h;
  h.type = 0x02;
  h.session = 0x1122334455667788ull;
  h.seq = 42;
  const auto f = frame(h, {1, 2, 3}, nullptr);
  ASSERT_EQ(f.size(), link::kHeaderSize + 3 + 4);
  link::FrameView v;
  ASSERT_EQ(link::decode_frame(f.data(), f.size(), v), DecodeStatus::kOk);
  EXPECT_EQ(v.h.type, 0x02);
  EXPECT_EQ(v.h.session, h.session);
  EXPECT_EQ(v.h.seq, 42u);
  ASSERT_EQ(v.payload_len, 3u);
  EXPECT_EQ(v.payload[2], 3);
  EXPECT_EQ(v.mac, nullptr);
}

TEST(HostLinkFrame, EveryFlippedBitIsCaught) {
  link::FrameHeader h;
  h.type = 0x20;
  h.seq = 7;
  const LinkKey key = test_key(1);
  const auto good = frame(h, {9, 8, 7, 6}, &key);
  for (std::size_t bit = 16; bit < good.size() * 8; ++bit) {  // past the magic
    auto f = good;
    f[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    link::FrameView v;
    EXPECT_NE(link::decode_frame(f.data(), f.size(), v), DecodeStatus::kOk) << "bit " << bit;
  }
}

TEST(HostLinkFrame, ShortOrForeignDatagramsAreNotOurs) {
  link::FrameView v;
  const std::uint8_t junk[40] = {'G', 'E', 'T'};
  EXPECT_EQ(link::decode_frame(junk, sizeof junk, v), DecodeStatus::kNotOurs);
  EXPECT_EQ(link::decode_frame(junk, 3, v), DecodeStatus::kNotOurs);
}

TEST(HostLinkFrame, OtherProtocolVersionIsReportedAsSuch) {
  link::FrameHeader h;
  h.version = 9;
  h.type = 0x01;
  const auto f = frame(h, {}, nullptr);
  link::FrameView v;
  EXPECT_EQ(link::decode_frame(f.data(), f.size(), v), DecodeStatus::kBadVersion);
  EXPECT_EQ(v.h.version, 9);
}

TEST(HostLinkMac, VerifiesWithTheSameKeyOnly) {
  link::FrameHeader h;
  h.type = 0x20;
  h.session = 5;
  h.seq = 1;
  const LinkKey key = test_key(1);
  const LinkKey other = test_key(2);
  const auto f = frame(h, {1, 2}, &key);
  link::FrameView v;
  ASSERT_EQ(link::decode_frame(f.data(), f.size(), v), DecodeStatus::kOk);
  ASSERT_NE(v.mac, nullptr);
  EXPECT_TRUE(link::verify_frame(v, key));
  EXPECT_FALSE(link::verify_frame(v, other));
}

TEST(HostLinkMac, CoversSequenceNumberAndPayload) {
  link::FrameHeader h;
  h.type = 0x20;
  h.session = 5;
  h.seq = 1;
  const LinkKey key = test_key(1);
  // An attacker who fixes up the CRC still cannot change seq (offset 13) or the payload.
  for (std::size_t at : {std::size_t{13}, link::kHeaderSize}) {
    auto f = frame(h, {1, 2}, &key);
    f[at] ^= 0x01;
    fix_crc(f);
    link::FrameView v;
    ASSERT_EQ(link::decode_frame(f.data(), f.size(), v), DecodeStatus::kOk);
    EXPECT_FALSE(link::verify_frame(v, key)) << "byte " << at;
  }
}

TEST(HostLinkEndpoint, ParsesAddressAndPortWithLoopbackDefault) {
  std::string addr, e;
  std::uint16_t port = 0;
  ASSERT_TRUE(link::parse_endpoint("127.0.0.2:9000", addr, port, e));
  EXPECT_EQ(addr, "127.0.0.2");
  EXPECT_EQ(port, 9000);
  ASSERT_TRUE(link::parse_endpoint("47801", addr, port, e));
  EXPECT_EQ(addr, "127.0.0.1");
  EXPECT_FALSE(link::parse_endpoint("localhost:x", addr, port, e));
  EXPECT_NE(e.find("ADDR:PORT"), std::string::npos);
  EXPECT_FALSE(link::parse_endpoint("nohost:80", addr, port, e));
  EXPECT_NE(e.find("IPv4"), std::string::npos);
}

TEST(LinkKeyFile, AcceptsRawBytesAndHexWithNewline) {
  const std::string raw = temp_path("raw.key");
  write_file(raw, std::string(32, '\x5a'));
  LinkKey a;
  EXPECT_EQ(a.load(raw), "");
  EXPECT_TRUE(a.valid());
  const std::string hex = temp_path("hex.key");
  write_file(hex, std::string(64, 'a') + "\n");
  LinkKey b;
  EXPECT_EQ(b.load(hex), "");
  EXPECT_TRUE(b.valid());
}

TEST(LinkKeyFile, MissingShortAndBadHexFilesSayWhatIsWrong) {
  LinkKey k;
  std::string e = k.load(temp_path("does_not_exist.key"));
  EXPECT_NE(e.find("cannot read key file"), std::string::npos) << e;
  EXPECT_NE(e.find("No such file"), std::string::npos) << e;
  const std::string shortk = temp_path("short.key");
  write_file(shortk, "0123456789abcdef");
  e = k.load(shortk);
  EXPECT_NE(e.find("holds 16 bytes"), std::string::npos) << e;
  EXPECT_NE(e.find("32 raw bytes or 64 hex digits"), std::string::npos) << e;
  const std::string badhex = temp_path("badhex.key");
  write_file(badhex, std::string(63, 'a') + "z");
  e = k.load(badhex);
  EXPECT_NE(e.find("bad character at position 64"), std::string::npos) << e;
  EXPECT_FALSE(k.valid());
}

TEST(LinkKeyFile, KeygenWritesALoadableKeyAndRefusesToOverwrite) {
  const std::string p = temp_path("gen.key");
  std::remove(p.c_str());
  ASSERT_EQ(write_new_key(p), "");
  LinkKey k;
  EXPECT_EQ(k.load(p), "");
  EXPECT_NE(write_new_key(p).find("refusing to overwrite"), std::string::npos);
}

TEST(HostLinkPadding, OnlyZeroBytesAfterTheFieldsCountAsPadding) {
  std::uint8_t payload[8] = {1, 2, 0, 0, 0, 0, 0, 0};
  link::FrameView f;
  f.payload = payload;
  f.payload_len = sizeof payload;
  EXPECT_TRUE(link::only_padding(f, 2));
  EXPECT_TRUE(link::only_padding(f, 8));
  EXPECT_FALSE(link::only_padding(f, 1));
  EXPECT_FALSE(link::only_padding(f, 9));
  payload[7] = 1;
  EXPECT_FALSE(link::only_padding(f, 2));
}

TEST(HostLinkEvents, TheHistoryKeepsTheNewestEventsInOrderAndCountsOnPastThem) {
  link_server::EventHistory h;
  const std::size_t n = HostLinkServer::kEventHistory + 44;
  for (std::uint64_t seq = 1; seq <= n; ++seq) h.push({seq, seq * 10, 1, seq});
  ASSERT_EQ(h.count, HostLinkServer::kEventHistory);
  EXPECT_EQ(h.latest, n);
  EXPECT_EQ(h.at(0).seq, 45u);  // 1..44 overwritten
  for (std::size_t i = 1; i < h.count; ++i) EXPECT_EQ(h.at(i).seq, h.at(i - 1).seq + 1);
  EXPECT_EQ(h.at(h.count - 1).seq, n);
}

TEST(LinkKeyFile, KeyReadableByGroupOrOthersLoadsWithAWarning) {
  const std::string p = temp_path("open.key");
  write_file(p, std::string(64, 'b') + "\n");
  ASSERT_EQ(::chmod(p.c_str(), 0644), 0);
  LinkKey k;
  EXPECT_EQ(k.load(p), "");
  EXPECT_TRUE(k.valid());
  EXPECT_NE(k.warning().find("has mode 0644"), std::string::npos) << k.warning();
  EXPECT_NE(k.warning().find("chmod 600"), std::string::npos) << k.warning();
  ASSERT_EQ(::chmod(p.c_str(), 0600), 0);
  EXPECT_EQ(k.load(p), "");
  EXPECT_EQ(k.warning(), "");
}

TEST(LinkKeyFile, KeygenWritesMode0600AndLeavesNoTemporaryBehind) {
  const std::string dir = temp_path("keygen_dir");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string p = dir + "/k.key";
  ASSERT_EQ(write_new_key(p), "");
  struct stat st {};
  ASSERT_EQ(::stat(p.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  EXPECT_EQ(st.st_size, 65);
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1u);
  LinkKey k;
  EXPECT_EQ(k.load(p), "");
  EXPECT_EQ(k.warning(), "");
}

TEST(LinkKeyFile, KeygenReplacesAZeroByteOrShortKeyLeftByAFailedOne) {
  for (const std::string& left :
       {std::string(), std::string("0123456789abcdef"), std::string(40, 'a')}) {
    const std::string p = temp_path("left.key");
    write_file(p, left);
    bool replaced = false;
    ASSERT_EQ(write_new_key(p, &replaced), "") << left.size() << " bytes";
    EXPECT_TRUE(replaced);
    LinkKey k;
    EXPECT_EQ(k.load(p), "");
    EXPECT_TRUE(k.valid());
  }
}

TEST(LinkKeyFile, KeygenKeepsAValidKeyAFileThatIsNoKeyAndASymlink) {
  const std::string valid = temp_path("valid.key");
  write_file(valid, std::string(32, '\x11'));  // raw bytes: valid although short of 64
  bool replaced = true;
  EXPECT_NE(write_new_key(valid, &replaced).find("refusing to overwrite an existing key"),
            std::string::npos);
  EXPECT_FALSE(replaced);
  EXPECT_EQ(std::filesystem::file_size(valid), 32u);
  const std::string doc = temp_path("notes.txt");
  write_file(doc, std::string(500, 'x'));
  EXPECT_NE(write_new_key(doc).find("not a key is there"), std::string::npos);
  EXPECT_EQ(std::filesystem::file_size(doc), 500u);
  const std::string link = temp_path("link.key");
  std::remove(link.c_str());
  ASSERT_EQ(::symlink(doc.c_str(), link.c_str()), 0);
  EXPECT_NE(write_new_key(link).find("not a regular file"), std::string::npos);
  EXPECT_EQ(std::filesystem::file_size(doc), 500u);
}

}  // namespace
}  // namespace harmoni::hal
