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

// Percentile bootstrap of the Pearson coefficient: `resamples` resamples of the n masked finite
// pairs drawn with replacement (splitmix64 from `seed`: the same interval on every machine and
// run), interval = the (1-level)/2 and (1+level)/2 quantiles of the resampled coefficients.
// Resamples whose coefficient is undefined (a constant resample) are dropped; when more than
// half are, or fewer than 3 pairs exist, or r itself is undefined, lo = hi = NaN.
struct BootstrapOptions {
  int resamples = 2000;
  uint64_t seed = 20261215;
  double level = 0.95;
};
struct PearsonInterval {
  double r = 0, lo = 0, hi = 0;  // NaN when not computable
  size_t pairs = 0;              // masked finite pairs
  int used = 0;                  // resamples with a defined coefficient
};
PearsonInterval bootstrap_pearson(const std::vector<double>& x, const std::vector<double>& y,
                                  const std::vector<uint8_t>& mask, const BootstrapOptions& o = {});
// Quantile q in [0, 1] of sorted values, linear between order statistics (type 7).
double sorted_quantile(const std::vector<double>& sorted, double q);
// splitmix64 step (Steele, Lea, Flood 2014): advances state, returns the next 64-bit output.
uint64_t splitmix64(uint64_t& state);

template <class T>
std::vector<double> as_doubles(const std::vector<T>& v) {
  return std::vector<double>(v.begin(), v.end());
}

}  // namespace gk
