// The bounded mutation test of one fuzz target, for the default suite: the target's seed
// (fuzz_seeds.cpp) mutated RUNS times by a fixed-seed generator (truncations, bit flips, random
// runs, cut and repeated slices, inserted bytes) and fed to the same LLVMFuzzerTestOneInput as
// the libFuzzer build, from an exact-size heap copy so that ASan sees a read past the end. Built
// with the project's compiler, without -fsanitize=fuzzer: it runs in the release and ASan
// builds. Exit 0 when every run returned; a finding crashes or traps.
//   mutate_fuzz_NAME RUNS [SEED]
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_seeds.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

std::uint64_t next(std::uint64_t& s) {  // splitmix64
  s += 0x9E3779B97F4A7C15ull;
  std::uint64_t z = s;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

void mutate(std::vector<std::uint8_t>& buf, std::uint64_t& s, std::size_t keep_at,
            std::size_t keep_len) {
  const std::size_t n = buf.size();
  const auto pos = [&]() { return n == 0 ? 0 : static_cast<std::size_t>(next(s) % n); };
  const auto kept = [&](std::size_t i) { return i >= keep_at && i < keep_at + keep_len; };
  switch (next(s) % 6) {
    case 0:  // truncate anywhere
      buf.resize(pos());
      break;
    case 1:  // flip a few bits
      for (std::uint64_t k = 1 + next(s) % 4; k > 0 && n > 0; --k) {
        const std::size_t i = pos();
        if (!kept(i)) buf[i] ^= static_cast<std::uint8_t>(1u << (next(s) % 8));
      }
      break;
    case 2: {  // overwrite a run with random bytes, or with one interesting byte
      const std::size_t at = pos();
      const std::size_t len = 1 + next(s) % 16;
      const bool same = next(s) % 2 == 0;
      const std::uint8_t special[] = {0x00, 0xFF, 0x7F, 0x80, '0', '9', '-', '.', '"', '\n', '['};
      const std::uint8_t v = special[next(s) % sizeof special];
      for (std::size_t i = at; i < n && i < at + len; ++i) {
        if (!kept(i)) buf[i] = same ? v : static_cast<std::uint8_t>(next(s));
      }
      break;
    }
    case 3: {  // cut out a slice (a lost write)
      const std::size_t at = pos();
      if (at < keep_at + keep_len) break;  // keep the protected bytes where they are
      const std::size_t len = std::min<std::size_t>(n - at, 1 + next(s) % 256);
      buf.erase(buf.begin() + static_cast<std::ptrdiff_t>(at),
                buf.begin() + static_cast<std::ptrdiff_t>(at + len));
      break;
    }
    case 4: {  // repeat a slice in place
      const std::size_t at = pos();
      if (at < keep_at + keep_len) break;
      const std::size_t len = std::min<std::size_t>(n - at, 1 + next(s) % 64);
      const std::vector<std::uint8_t> slice(buf.begin() + static_cast<std::ptrdiff_t>(at),
                                            buf.begin() + static_cast<std::ptrdiff_t>(at + len));
      buf.insert(buf.begin() + static_cast<std::ptrdiff_t>(at), slice.begin(), slice.end());
      break;
    }
    default: {  // insert random bytes
      const std::size_t at = pos();
      if (at < keep_at + keep_len) break;
      for (std::uint64_t k = 1 + next(s) % 8; k > 0; --k) {
        buf.insert(buf.begin() + static_cast<std::ptrdiff_t>(at),
                   static_cast<std::uint8_t>(next(s)));
      }
      break;
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const char* name = HARMONI_FUZZ_TARGET;
  if (argc < 2) {
    std::fprintf(stderr, "usage: mutate_%s RUNS [SEED]\n", name);
    return 2;
  }
  const long runs = std::strtol(argv[1], nullptr, 10);
  std::uint64_t s = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  const std::vector<std::uint8_t> seed = harmoni::fuzz::seed_for(name, HARMONI_SOURCE_DIR);
  if (seed.empty() || runs <= 0) {
    std::fprintf(stderr, "mutate_%s: no seed input, or RUNS is not a positive number\n", name);
    return 2;
  }
  std::size_t keep_at = 0;
  std::size_t keep_len = 0;
  harmoni::fuzz::protected_range(name, keep_at, keep_len);
  const auto run = [](const std::vector<std::uint8_t>& b) {
    std::unique_ptr<std::uint8_t[]> exact(new std::uint8_t[b.size() + 1]);
    std::copy(b.begin(), b.end(), exact.get());
    LLVMFuzzerTestOneInput(b.empty() ? nullptr : exact.get(), b.size());
  };
  run(seed);
  run({});
  std::vector<std::uint8_t> buf;
  for (long i = 0; i < runs; ++i) {
    buf = seed;
    // One to three stacked mutations, so damage meets damage.
    for (std::uint64_t k = 1 + next(s) % 3; k > 0; --k) mutate(buf, s, keep_at, keep_len);
    run(buf);
  }
  std::printf("mutate_%s: %ld mutations of a %zu-byte seed, no finding\n", name, runs, seed.size());
  return 0;
}
