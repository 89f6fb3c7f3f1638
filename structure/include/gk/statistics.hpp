#pragma once
// Small statistics over per-grain fields; non-finite values and unselected grains are skipped.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace gk {

struct MeanCount {
  double mean = 0;  // NaN when count == 0
  size_t count = 0;
};

// Arithmetic mean of v over grains with mask != 0 (empty mask = all).
MeanCount masked_mean(const std::vector<double>& v, const std::vector<uint8_t>& mask);
// Weighted mean sum(w v) / sum(w) over the masked grains with finite v and w.
double weighted_mean(const std::vector<double>& v, const std::vector<double>& w,
                     const std::vector<uint8_t>& mask);
// Pearson correlation coefficient cov(x, y) / (sd(x) sd(y)) over the masked finite pairs;
// NaN when fewer than 2 pairs or either variance vanishes.
double pearson(const std::vector<double>& x, const std::vector<double>& y,
               const std::vector<uint8_t>& mask);

template <class T>
std::vector<double> as_doubles(const std::vector<T>& v) {
  return std::vector<double>(v.begin(), v.end());
}

}  // namespace gk
