#include "gk/statistics.hpp"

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

}  // namespace gk
