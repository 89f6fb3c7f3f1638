#pragma once
// chi(alpha) from FEM contact units (sec. 2.2, Fig. 3): the paper's grid of geometries and
// alphas, the per-alpha means, the power-law fit chi = a alpha^b (eq. 2-5's form), and the
// table file (HDF5) that `model.chi = "fem"` interpolates.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "gk/fem_unit.hpp"

namespace gk::fem {

struct ChiGrid {
  std::vector<double> alphas = {4, 10, 20, 50, 100, 200, 500, 1000, 1e4, 1e5, 1e6};
  std::vector<double> contact_radii = {0.002, 0.005, 0.01, 0.02, 0.0477};  // r_cont / r_c
  std::vector<double> gaps = {2e-6, 2e-5, 2e-4, 2e-3, 2e-2, 0.2};          // h / r_c
  double tolerance = 1e-3;
  int max_refinements = 4;
};

// Which units enter the per-alpha means: alpha <= kFitMaxAlpha (the paper fits 4 ... 1000),
// chi positive (the paper drops the negative chi of wide gaps) and chi_sensitivity at most
// `max_sensitivity`. The rules written to the table:
//  "paper":        max_sensitivity = infinity (the paper's rule as stated);
//  "conditioned":  max_sensitivity = kMaxChiSensitivity = 10, i.e. |1 - H_FEM / H_BOB| >= 5 %:
//                  the 0.1 % convergence tolerance of H_FEM then moves chi by at most 1 %.
constexpr double kFitMaxAlpha = 1000;
constexpr double kMaxChiSensitivity = 10;
bool keep_for_fit(const ConvergedUnit& u, double max_sensitivity);

struct PowerFit {
  std::string rule;
  double max_sensitivity = 0;
  std::vector<double> alpha, chi_mean, chi_contact, chi_gap;  // per alpha (NaN-free: absent = 0)
  std::vector<int32_t> kept_contact, kept_gap;
  std::vector<double> residual;  // ln chi_mean - ln (a alpha^b)
  double a = 0, b = 0, a_err = 0, b_err = 0;  // one standard error
  double at(double alpha) const;
};

// Least squares of ln chi = ln a + b ln alpha over alphas with at least one kept unit; the
// per-alpha value is the mean of the two scenario means (either alone when the other has none;
// gaps left out entirely when `with_gaps` is false).
PowerFit fit_chi(const std::vector<ConvergedUnit>& units, const std::string& rule, double max_sensitivity,
                 bool with_gaps = true);

using Progress = std::function<void(size_t done, size_t total, const ConvergedUnit& last, double elapsed_s)>;
std::vector<ConvergedUnit> compute_chi_table(const ChiGrid& grid, const Progress& progress = nullptr);

// Atomic HDF5: /contact and /gap tables (one row per unit), /fit/<rule> per rule, provenance.
void write_chi_table(const std::string& path, const ChiGrid& grid, const std::vector<ConvergedUnit>& units,
                     const std::vector<PowerFit>& fits, const std::string& command_line, double seconds);

// The fits written by chi-table: "paper", "conditioned", a scan of max_sensitivity (how the fit
// depends on which separated units are kept) and "contact-only".
std::vector<PowerFit> standard_fits(const std::vector<ConvergedUnit>& units);

// Text versions for gnuplot (tab separated, one header line): one row per unit; one row per
// (rule, alpha) of the fits. Absent values are written "nan".
std::string chi_units_tsv(const std::vector<ConvergedUnit>& units);
std::string chi_fit_tsv(const std::vector<PowerFit>& fits);

}  // namespace gk::fem
