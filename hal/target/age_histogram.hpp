#pragma once
// A fixed-size histogram of ages or latencies (ns), for the executive's thread: add() never
// allocates, locks or calls the system. 10 us bins up to 20 ms, one overflow bin, the exact max.
#include <array>
#include <cstdint>

namespace harmoni::hal {

class AgeHistogram {
 public:
  static constexpr std::int64_t kBinNs = 10'000;
  static constexpr std::size_t kBins = 2000;  // 0 .. 20 ms

  void add(std::int64_t ns) {
    if (ns < 0) ns = 0;
    const auto b = static_cast<std::size_t>(ns / kBinNs);
    ++bins_[b < kBins ? b : kBins];
    ++count_;
    if (ns > max_ns_) max_ns_ = ns;
  }
  std::uint64_t count() const { return count_; }
  std::int64_t max_ns() const { return max_ns_; }
  // The upper edge of the bin holding quantile q in [0, 1]; the max for the overflow bin.
  std::int64_t quantile_ns(double q) const {
    if (count_ == 0) return 0;
    const auto want = static_cast<std::uint64_t>(q * static_cast<double>(count_ - 1)) + 1;
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < kBins; ++b) {
      seen += bins_[b];
      if (seen >= want) return static_cast<std::int64_t>(b + 1) * kBinNs;
    }
    return max_ns_;
  }

 private:
  std::array<std::uint64_t, kBins + 1> bins_{};
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
};

}  // namespace harmoni::hal
