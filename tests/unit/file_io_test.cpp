// The host side's file rules (issue 18): outputs through AtomicFile (a unique temporary opened
// with O_EXCL|O_NOFOLLOW, renamed only over a regular file; devices and FIFOs written in place;
// symlinks written through), inputs through read_regular_file (regular files only, a size
// limit, never blocking on a FIFO), same_file, the trace's declared sizes and CRC, and the log's
// end record.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "firmware/core/crc32.hpp"
#include "firmware/core/log_format.hpp"
#include "firmware/core/log_reader.hpp"
#include "hal/common/atomic_file.hpp"
#include "hal/common/read_file.hpp"
#include "hal/loop/trace_file.hpp"

namespace harmoni::hal {
namespace {

std::string temp_dir() {
  static const std::string d = [] {
    char t[] = "/tmp/harmoni_file_io_XXXXXX";
    return std::string(::mkdtemp(t));
  }();
  return d;
}

std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

void put(const std::string& p, const std::string& s) { std::ofstream(p) << s; }

std::size_t entries(const std::string& dir) {
  const std::string cmd = "ls -A " + dir + " | wc -l";
  std::FILE* f = ::popen(cmd.c_str(), "r");
  std::size_t n = 0;
  if (f != nullptr && std::fscanf(f, "%zu", &n) != 1) n = 0;
  if (f != nullptr) ::pclose(f);
  return n;
}

TEST(AtomicFile, ASymlinkPlantedAtTheOldTemporaryNameIsNeverFollowed) {
  const std::string d = temp_dir() + "/planted";
  ::mkdir(d.c_str(), 0755);
  put(d + "/victim", "precious");
  ASSERT_EQ(::symlink((d + "/victim").c_str(), (d + "/out.tmp").c_str()), 0);
  ASSERT_EQ(write_file_atomically(d + "/out", "new", 3), "");
  EXPECT_EQ(slurp(d + "/victim"), "precious");
  EXPECT_EQ(slurp(d + "/out"), "new");
  EXPECT_EQ(entries(d), 3u);  // victim, out.tmp (the planted link), out: no temporary left
}

TEST(AtomicFile, ReplacesARegularFileKeepingItsModeAndLeavesItAloneOnFailure) {
  const std::string p = temp_dir() + "/mode.txt";
  put(p, "old");
  ASSERT_EQ(::chmod(p.c_str(), 0600), 0);
  ASSERT_EQ(write_file_atomically(p, "newer", 5), "");
  EXPECT_EQ(slurp(p), "newer");
  struct stat st {};
  ASSERT_EQ(::stat(p.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  {
    AtomicFile f;
    ASSERT_EQ(f.open(p), "");
    EXPECT_FALSE(f.in_place());
    std::fputs("half", f.file());
  }  // never committed: the old content stays, the temporary goes
  EXPECT_EQ(slurp(p), "newer");
}

TEST(AtomicFile, WritesThroughASymlinkToItsTargetAndTheLinkStays) {
  const std::string d = temp_dir() + "/through";
  ::mkdir(d.c_str(), 0755);
  put(d + "/real", "old");
  ASSERT_EQ(::symlink("real", (d + "/link").c_str()), 0);
  ASSERT_EQ(write_file_atomically(d + "/link", "via link", 8), "");
  EXPECT_EQ(slurp(d + "/real"), "via link");
  struct stat st {};
  ASSERT_EQ(::lstat((d + "/link").c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode));
}

TEST(AtomicFile, RefusesADirectoryADanglingLinkAndAFifoNobodyReads) {
  const std::string d = temp_dir() + "/refuse";
  ::mkdir(d.c_str(), 0755);
  EXPECT_NE(write_file_atomically(d, "x", 1).find("is a directory"), std::string::npos);
  ASSERT_EQ(::symlink("nowhere", (d + "/dangling").c_str()), 0);
  EXPECT_NE(write_file_atomically(d + "/dangling", "x", 1).find("symbolic link to nothing"),
            std::string::npos);
  EXPECT_NE(::access((d + "/nowhere").c_str(), F_OK), 0);
  ASSERT_EQ(::mkfifo((d + "/fifo").c_str(), 0644), 0);
  EXPECT_NE(write_file_atomically(d + "/fifo", "x", 1).find("a FIFO nobody reads"),
            std::string::npos);
}

TEST(AtomicFile, AFifoWithAReaderAndDevNullAreWrittenInPlace) {
  const std::string fifo = temp_dir() + "/reader.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  std::string got;
  const int rfd = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(rfd, 0);
  AtomicFile f;
  ASSERT_EQ(f.open(fifo), "");
  EXPECT_TRUE(f.in_place());
  std::fputs("through the pipe", f.file());
  ASSERT_EQ(f.commit(), "");
  char buf[64];
  const ssize_t n = ::read(rfd, buf, sizeof buf);
  ::close(rfd);
  ASSERT_GT(n, 0);
  EXPECT_EQ(std::string(buf, static_cast<std::size_t>(n)), "through the pipe");
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  ASSERT_EQ(write_file_atomically("/dev/null", "x", 1), "");
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  EXPECT_NE(write_file_atomically("/dev/full", "x", 1).find("No space left on device"),
            std::string::npos);
}

TEST(OpenOutputInPlace, TruncatesARegularFileAndRefusesADirectory) {
  const std::string p = temp_dir() + "/inplace.log";
  put(p, "a long old content");
  std::FILE* f = nullptr;
  ASSERT_EQ(open_output_in_place(p, f), "");
  std::fputs("new", f);
  std::fclose(f);
  EXPECT_EQ(slurp(p), "new");
  EXPECT_NE(open_output_in_place(temp_dir(), f).find("is a directory"), std::string::npos);
  EXPECT_EQ(f, nullptr);
}

TEST(ReadRegularFile, RefusesADirectoryAFifoADeviceAndAFileOverTheLimitWithoutBlocking) {
  std::vector<std::uint8_t> b;
  EXPECT_NE(read_regular_file(temp_dir(), 100, b).find("is a directory, not a regular file"),
            std::string::npos);
  const std::string fifo = temp_dir() + "/in.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  EXPECT_NE(read_regular_file(fifo, 100, b).find("is a FIFO, not a regular file"),
            std::string::npos);
  EXPECT_NE(read_regular_file("/dev/zero", 100, b).find("is a character device"),
            std::string::npos);
  const std::string p = temp_dir() + "/ten.bin";
  put(p, "0123456789");
  EXPECT_NE(read_regular_file(p, 9, b).find("has 10 bytes, more than the 9"), std::string::npos);
  std::string s;
  ASSERT_EQ(read_regular_file(p, 10, s), "");
  EXPECT_EQ(s, "0123456789");
  EXPECT_NE(read_regular_file(temp_dir() + "/missing", 10, s).find("cannot open"),
            std::string::npos);
}

TEST(SameFile, ByInodeForAHardLinkAndByNormalisedPathWhenAbsent) {
  const std::string d = temp_dir() + "/same";
  ::mkdir(d.c_str(), 0755);
  put(d + "/a", "x");
  ASSERT_EQ(::link((d + "/a").c_str(), (d + "/b").c_str()), 0);
  EXPECT_TRUE(same_file(d + "/a", d + "/b"));
  EXPECT_TRUE(same_file(d + "/absent", d + "/../same/./absent"));
  EXPECT_FALSE(same_file(d + "/a", d + "/absent"));
  EXPECT_FALSE(same_file(d + "/absent", d + "/other"));
  EXPECT_FALSE(same_file("", ""));
}

std::vector<std::uint8_t> small_trace() {
  TraceWriter w;
  app::CycleInput in;
  for (int i = 0; i < 3; ++i) w.append(in);
  return serialize_trace(w);
}

TEST(TraceFile, AFrameCountBeyondWhatTheFileCanHoldIsRefusedBeforeAllocating) {
  auto b = small_trace();
  for (int i = 0; i < 4; ++i) b[10 + i] = 0xFF;
  const std::uint32_t crc = core::crc32(b.data(), 15);  // header and the one flags byte
  for (int i = 0; i < 4; ++i) b[15 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  Trace t;
  const std::string e = parse_trace(b, t);
  EXPECT_NE(e.find("claims 4294967295 frames but the file holds at most"), std::string::npos) << e;
  EXPECT_TRUE(t.frames.empty());
}

TEST(TraceFile, AChangedHeaderOrInitFailsItsCrc) {
  auto b = small_trace();
  Trace t;
  ASSERT_EQ(parse_trace(b, t), "");
  EXPECT_EQ(t.frames.size(), 3u);
  b[10] ^= 0x01;  // the frame count, 3 -> 2: its CRC no longer matches
  EXPECT_NE(parse_trace(b, t).find("CRC mismatch"), std::string::npos);
}

// A version-2 log: one data record in one block, with or without the end record.
std::vector<std::uint8_t> tiny_log(bool end, std::uint16_t version = core::kLogVersion) {
  std::vector<std::uint8_t> file(core::kLogHeaderSize);
  core::encode_log_header(1, file.data(), file.size());
  file[8] = static_cast<std::uint8_t>(version);
  std::uint8_t payload[256];
  core::LogRecordWriter w(payload, sizeof payload);
  static constexpr core::FieldDesc kF[] = {{"v", "", core::FieldType::U8}};
  static constexpr core::LogFormat kFmt{1, "m", kF, 1};
  EXPECT_TRUE(w.write_format(kFmt));
  w.begin_data(kFmt, 0);
  w.u8(1);
  EXPECT_TRUE(w.end());
  if (end) {
    EXPECT_TRUE(w.write_end());
  }
  std::uint8_t blk[300];
  const std::size_t n = core::encode_block(0, payload, w.size(), blk, sizeof blk);
  file.insert(file.end(), blk, blk + n);
  return file;
}

core::LogStatus read_to_end(const std::vector<std::uint8_t>& f) {
  core::LogReader rd(f.data(), f.size());
  core::LogHeader h;
  if (!rd.read_header(h)) return rd.status();
  core::LogRecordView r;
  while (rd.next(r)) {
  }
  return rd.status();
}

TEST(LogEndRecord, ALogWithoutItsEndRecordIsTruncatedAndOneWithItIsComplete) {
  EXPECT_EQ(read_to_end(tiny_log(true)), core::LogStatus::kEnd);
  EXPECT_EQ(read_to_end(tiny_log(false)), core::LogStatus::kNoEndRecord);
  EXPECT_STREQ(core::log_status_text(core::LogStatus::kNoEndRecord),
               "truncated: no end record (the log was cut or never closed)");
  // Version 1 logs predate the end record: they still end at the end of the file.
  EXPECT_EQ(read_to_end(tiny_log(false, core::kLogVersionNoEndRecord)), core::LogStatus::kEnd);
}

TEST(LogEndRecord, ABlockAfterTheEndRecordIsDamage) {
  auto f = tiny_log(true);
  const auto again = tiny_log(false);
  std::vector<std::uint8_t> block(again.begin() + core::kLogHeaderSize, again.end());
  block[2] = 1;  // sequence 1
  const std::uint32_t crc = core::crc32(block.data() + 2, block.size() - 2 - 4);
  for (int i = 0; i < 4; ++i)
    block[block.size() - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  f.insert(f.end(), block.begin(), block.end());
  EXPECT_EQ(read_to_end(f), core::LogStatus::kDataAfterEnd);
}

}  // namespace
}  // namespace harmoni::hal
