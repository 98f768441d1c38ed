// harmoni-fuzz-seeds DIR: writes every fuzz target's seed (fuzz_seeds.cpp) as DIR/NAME/seed, the
// libFuzzer corpora of toolchain/dev.sh test-extended.
#include <sys/stat.h>

#include <cstdio>
#include <string>

#include "tests/fuzz/fuzz_seeds.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: harmoni-fuzz-seeds DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  ::mkdir(dir.c_str(), 0755);
  for (const std::string& t : harmoni::fuzz::seeded_targets()) {
    const std::string sub = dir + "/" + t;
    ::mkdir(sub.c_str(), 0755);
    const auto bytes = harmoni::fuzz::seed_for(t, HARMONI_SOURCE_DIR);
    std::FILE* f = std::fopen((sub + "/seed").c_str(), "wb");
    if (f == nullptr || bytes.empty() ||
        std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size() || std::fclose(f) != 0) {
      std::fprintf(stderr, "harmoni-fuzz-seeds: cannot write %s/seed\n", sub.c_str());
      return 1;
    }
  }
  return 0;
}
