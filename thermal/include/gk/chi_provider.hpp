#pragma once
// chi of eq. 2-3 per unit, chosen by model.chi:
//   "paper"  eq. 2-5, chi = 1.3121 alpha^-0.19;
//   number   that constant for every unit;
//   "fem"    our FEM table (thermal chi-table, model.chi_table): the excess resistance
//            1/H_FEM - 1/H_BOB of the table's units, interpolated bilinearly in (ln alpha,
//            ln r_cont/r_ij) for contacts or (ln alpha, ln h/r_ij) for gaps, clamped to the
//            table's range, then turned into chi by eq. 2-4. Where the FEM unit conducts more
//            than BOB alone (excess <= 0) no cylinder fits: chi is infinite (no cylinders).
#include <memory>
#include <string>
#include <vector>

#include "gk/thermal_config.hpp"

namespace gk {

class ChiProvider {
 public:
  virtual ~ChiProvider() = default;
  virtual std::string name() const = 0;
  // ratio: r_cont / r_ij for a contact, h / r_ij for a gap.
  virtual double chi(double alpha, bool contact, double ratio) const = 0;
};

std::unique_ptr<ChiProvider> make_chi_provider(const ThermalConfig& cfg);

// Bilinear interpolation on a rectangular grid (x rows, y columns, values row-major), clamped
// at the edges; x and y ascending.
double bilinear_clamped(const std::vector<double>& x, const std::vector<double>& y,
                        const std::vector<double>& values, double xq, double yq);

}  // namespace gk
