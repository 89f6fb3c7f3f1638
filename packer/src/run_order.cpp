#include "gk/run_order.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "gk/statistics.hpp"
#include "gk/structure.hpp"

namespace gk {

SnapshotOrder snapshot_order(const Snapshot& s) {
  const auto t0 = std::chrono::steady_clock::now();
  const StructureResult r = analyse_structure(s, {}, "snapshot " + s.label);
  SnapshotOrder o;
  o.mean_s6 = r.globals.mean_s6;
  o.sem_s6 = standard_error(as_doubles(r.grains.s6), r.grains.interior);
  o.mean_phi_v = r.globals.mean_phi_v;
  o.ordered_fraction = r.globals.ordered_fraction;
  o.interior = r.globals.counts.interior;
  std::vector<double> ge8(r.grains.s6.size());
  for (size_t i = 0; i < ge8.size(); ++i) ge8[i] = r.grains.s6[i] >= 8;
  o.fraction_s6_ge_8 = masked_mean(ge8, r.grains.interior).mean;
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return o;
}

double standard_error(const std::vector<double>& v, const std::vector<uint8_t>& mask) {
  const MeanCount m = masked_mean(v, mask);
  if (m.count < 2) return std::numeric_limits<double>::quiet_NaN();
  double ss = 0;
  for (size_t i = 0; i < v.size(); ++i)
    if ((mask.empty() || mask[i]) && std::isfinite(v[i])) ss += (v[i] - m.mean) * (v[i] - m.mean);
  return std::sqrt(ss / double(m.count - 1) / double(m.count));
}

double relative_change(double before, double now) {
  if (!std::isfinite(before) || !std::isfinite(now) || !(before > 0)) return std::numeric_limits<double>::quiet_NaN();
  return std::abs(now - before) / before;
}

bool s6_steady(double before, double now, double tolerance) {
  const double c = relative_change(before, now);
  return std::isfinite(c) && c < tolerance;
}

SteadyBy s6_quasi_equilibrium(const std::vector<double>& series, double tolerance) {
  const size_t n = series.size();
  if (n < 2 || !s6_steady(series[n - 2], series[n - 1], tolerance)) return SteadyBy::NotYet;
  if (series[n - 1] >= kOrderedMeanS6) return SteadyBy::Ordered;
  if (n >= 3 && s6_steady(series[n - 3], series[n - 2], tolerance)) return SteadyBy::TwoDoublings;
  return SteadyBy::NotYet;
}

}  // namespace gk
