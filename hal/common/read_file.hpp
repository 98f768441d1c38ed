#pragma once
// Reading an input file named on a command line: only a regular file, and only up to a stated
// size, so a directory, a FIFO, a device (/dev/zero) or a huge file gets a clear sentence instead
// of an exception, a hang or an exhausted memory. Host side only (POSIX).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace harmoni::hal {

// The largest input file the host tools read whole (logs, traces): 1 GiB.
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{1} << 30;
// The largest text file (parameter files, scenarios, robot descriptions): 16 MiB.
inline constexpr std::size_t kMaxTextFileBytes = std::size_t{16} << 20;

// The whole of the regular file `path` into `out`. Returns "" or a sentence naming the file and
// what is wrong with it (missing, a directory, a FIFO or device, larger than `max_bytes`).
// Never blocks on a FIFO: it is opened non-blocking and refused.
// `noun` names the file in the sentence ("scenario": "cannot open scenario 'x.toml': ...").
std::string read_regular_file(const std::string& path, std::size_t max_bytes,
                              std::vector<std::uint8_t>& out, const std::string& noun = {});
std::string read_regular_file(const std::string& path, std::size_t max_bytes, std::string& out,
                              const std::string& noun = {});

// What kind of file an st_mode is, as a noun phrase ("a directory", "a FIFO", ...).
std::string file_kind(unsigned mode);

}  // namespace harmoni::hal
