#pragma once
// Seed inputs for the fuzz targets (tests/fuzz/fuzz_*.cpp), made by this build's own writers so
// they never drift from the formats: the mutation tests of the default suite start from them,
// and `harmoni-fuzz-seeds DIR` writes them as libFuzzer corpora (toolchain/dev.sh
// test-extended).
#include <cstdint>
#include <string>
#include <vector>

namespace harmoni::fuzz {

// The names of the targets that have a seed ("fuzz_host_link", ...).
std::vector<std::string> seeded_targets();
// The seed for one target; empty for an unknown name. `source_dir` is the project's source tree
// (the shipped scenario, map and robot files are read from it).
std::vector<std::uint8_t> seed_for(const std::string& target, const std::string& source_dir);
// Bytes a mutation must leave as they are for `target`: offset and length (0: none). See
// mutation_main.cpp.
void protected_range(const std::string& target, std::size_t& offset, std::size_t& length);

}  // namespace harmoni::fuzz
