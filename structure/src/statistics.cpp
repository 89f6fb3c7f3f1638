#include "gk/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gk {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
bool selected(const std::vector<uint8_t>& mask, size_t i) { return mask.empty() || mask[i]; }
}  // namespace

MeanCount masked_mean(const std::vector<double>& v, const std::vector<uint8_t>& mask) {
  double s = 0;
  size_t c = 0;
  for (size_t i = 0; i < v.size(); ++i)
    if (selected(mask, i) && std::isfinite(v[i])) s += v[i], ++c;
  return {c ? s / c : kNaN, c};
}

double weighted_mean(const std::vector<double>& v, const std::vector<double>& w,
                     const std::vector<uint8_t>& mask) {
  double s = 0, sw = 0;
  for (size_t i = 0; i < v.size(); ++i)
    if (selected(mask, i) && std::isfinite(v[i]) && std::isfinite(w[i])) s += w[i] * v[i], sw += w[i];
  return sw > 0 ? s / sw : kNaN;
}

double pearson(const std::vector<double>& x, const std::vector<double>& y,
               const std::vector<uint8_t>& mask) {
  double sx = 0, sy = 0;
  size_t n = 0;
  for (size_t i = 0; i < x.size(); ++i)
    if (selected(mask, i) && std::isfinite(x[i]) && std::isfinite(y[i])) sx += x[i], sy += y[i], ++n;
  if (n < 2) return kNaN;
  const double mx = sx / n, my = sy / n;
  double cxy = 0, cxx = 0, cyy = 0;  // two-pass: stable for fields with large offsets
  for (size_t i = 0; i < x.size(); ++i)
    if (selected(mask, i) && std::isfinite(x[i]) && std::isfinite(y[i])) {
      cxy += (x[i] - mx) * (y[i] - my);
      cxx += (x[i] - mx) * (x[i] - mx);
      cyy += (y[i] - my) * (y[i] - my);
    }
  // Relative round-off guard: a field constant up to rounding has no correlation.
  if (cxx <= 1e-24 * n * (mx * mx + 1e-300) || cyy <= 1e-24 * n * (my * my + 1e-300)) return kNaN;
  return cxy / std::sqrt(cxx * cyy);
}

uint64_t splitmix64(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double sorted_quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return kNaN;
  const double h = q * double(sorted.size() - 1);
  const size_t lo = size_t(std::floor(h));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - double(lo)) * (sorted[hi] - sorted[lo]);
}

PearsonInterval bootstrap_pearson(const std::vector<double>& x, const std::vector<double>& y,
                                  const std::vector<uint8_t>& mask, const BootstrapOptions& o) {
  PearsonInterval out{kNaN, kNaN, kNaN, 0, 0};
  std::vector<double> px, py;
  for (size_t i = 0; i < x.size(); ++i)
    if (selected(mask, i) && std::isfinite(x[i]) && std::isfinite(y[i])) px.push_back(x[i]), py.push_back(y[i]);
  const size_t n = px.size();
  out.pairs = n;
  out.r = pearson(px, py, {});
  if (n < 3 || !std::isfinite(out.r) || o.resamples < 1) return out;
  uint64_t state = o.seed;
  std::vector<double> rx(n), ry(n), rs;
  rs.reserve(size_t(o.resamples));
  for (int b = 0; b < o.resamples; ++b) {
    for (size_t k = 0; k < n; ++k) {
      // Lemire's multiply-shift map of 64 random bits onto [0, n): bias below n / 2^64.
      const size_t j = size_t((static_cast<unsigned __int128>(splitmix64(state)) * n) >> 64);
      rx[k] = px[j];
      ry[k] = py[j];
    }
    const double r = pearson(rx, ry, {});
    if (std::isfinite(r)) rs.push_back(r);
  }
  out.used = int(rs.size());
  if (2 * rs.size() < size_t(o.resamples)) return out;
  std::sort(rs.begin(), rs.end());
  out.lo = sorted_quantile(rs, (1 - o.level) / 2);
  out.hi = sorted_quantile(rs, (1 + o.level) / 2);
  return out;
}

}  // namespace gk
