// How well leg_node's control loop keeps its period: for every tick, how late it started after
// its scheduled instant and how long it took. Fixed-size histograms (1 us bins up to 0.1 s, one
// overflow bin) so that recording costs a few instructions and no allocation on the control
// thread; percentiles are read from them at the end (the shutdown summary, bench/node_bench).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace yamabico_leg {

class DurationHistogram {
 public:
  static constexpr double kBinWidth = 1e-6;     // s
  static constexpr std::size_t kBins = 100000;  // 0 .. 0.1 s; the last bin collects the rest

  void add(double seconds) {
    if (!(seconds >= 0.0)) seconds = 0.0;  // a tick that starts early (rounding), or NaN
    const double bin = std::floor(seconds / kBinWidth);
    ++counts_[bin >= static_cast<double>(kBins - 1) ? kBins - 1 : static_cast<std::size_t>(bin)];
    ++count_;
    max_ = std::max(max_, seconds);
  }

  // Empties it without giving its memory back (no allocation on the control thread).
  void clear() {
    std::fill(counts_.begin(), counts_.end(), 0);
    count_ = 0;
    max_ = 0.0;
  }

  uint64_t count() const { return count_; }
  double max() const { return max_; }

  // The upper edge of the bin holding the q-quantile (0 < q <= 1): a bound within one bin width
  // (1 us) above the true quantile. 0 without samples; max() when it falls in the overflow bin.
  double quantile(double q) const {
    if (count_ == 0) return 0.0;
    const double rank = std::max(1.0, std::ceil(q * static_cast<double>(count_)));
    uint64_t seen = 0;
    for (std::size_t i = 0; i < kBins; ++i) {
      seen += counts_[i];
      if (static_cast<double>(seen) >= rank) {
        return i == kBins - 1 ? max_ : std::min(max_, static_cast<double>(i + 1) * kBinWidth);
      }
    }
    return max_;
  }

  // How many samples are above `seconds` (to the bin: samples in the bin holding `seconds`
  // count as not above).
  uint64_t countAbove(double seconds) const {
    const double bin = std::floor(seconds / kBinWidth);
    if (bin >= static_cast<double>(kBins - 1)) return 0;
    uint64_t above = 0;
    for (std::size_t i = bin < 0.0 ? 0 : static_cast<std::size_t>(bin) + 1; i < kBins; ++i) {
      above += counts_[i];
    }
    return above;
  }

 private:
  std::vector<uint32_t> counts_ = std::vector<uint32_t>(kBins, 0);  // 400 kB: on the heap
  uint64_t count_ = 0;
  double max_ = 0.0;
};

// The statistics of the control loop since the node started or since the last reset().
struct LoopTiming {
  DurationHistogram lateness;  // tick start - scheduled instant (engine seconds)
  DurationHistogram duration;  // wall seconds spent in one tick
  uint64_t skipped = 0;        // ticks not run: the loop was more than 5 periods late

  void reset() { *this = LoopTiming(); }

  // One line for the log and the ~loop_statistics service (bench/node_bench.py parses it), e.g.
  // "2000 ticks, 0 skipped; tick start after schedule: median 0.061 ms, p99 ...".
  std::string summary(double period) const {
    char line[512];
    std::snprintf(
        line, sizeof(line),
        "%llu ticks, %llu skipped; tick start after schedule: median %.3f ms, p99 %.3f "
        "ms, p99.9 %.3f ms, max %.3f ms, %llu of %llu ticks started more than a period "
        "late; tick duration: median %.3f ms, p99 %.3f ms, max %.3f ms",
        static_cast<unsigned long long>(duration.count()), static_cast<unsigned long long>(skipped),
        1e3 * lateness.quantile(0.5), 1e3 * lateness.quantile(0.99), 1e3 * lateness.quantile(0.999),
        1e3 * lateness.max(), static_cast<unsigned long long>(lateness.countAbove(period)),
        static_cast<unsigned long long>(lateness.count()), 1e3 * duration.quantile(0.5),
        1e3 * duration.quantile(0.99), 1e3 * duration.max());
    return line;
  }
};

}  // namespace yamabico_leg
