#pragma once
// The FEM contact units of `thermal chi-table` (one HDF5 file): the excess resistance
// 1/H_FEM - 1/H_BOB of each unit, in units of 1/(k_s r_c), interpolated bilinearly in
// (ln alpha, ln r_cont/r_c) for contacts or (ln alpha, ln h/r_c) for gaps and clamped to the
// table's range. Read by model.chi = "fem" (chi of eq. 2-4) and by partitioned-bob (the unit's
// own conductance).
#include <string>
#include <vector>

namespace gk {

class UnitTable {
 public:
  // `field` names the config key that gave the path (for the error messages). With
  // `needs_bob` every row must have H_BOB > 0 (excess() is used; BOB's gap is 0 at alpha = 1).
  UnitTable(const std::string& path, const std::string& field, bool needs_bob);
  // 1/H_FEM - 1/H_BOB in units of 1/(k_s r_c); ratio = r_cont/r_c (contact) or h/r_c (gap).
  double excess(double alpha, bool contact, double ratio) const;
  // H_FEM / (k_s r_c), interpolated in ln H_FEM (smooth down to alpha = 1, where BOB is not).
  double conductance(double alpha, bool contact, double ratio) const;
  double max_alpha() const;
  // ratio moved into the table's range of that scenario (where conductance() is not clamped).
  double clamp_ratio(bool contact, double ratio) const;
  const std::string& path() const { return path_; }

  struct Grid {  // one scenario, excess row-major over (ln_alpha, ln_ratio)
    std::vector<double> ln_alpha, ln_ratio, excess, ln_h_fem;
  };
  const Grid& grid(bool contact) const { return contact ? contact_ : gap_; }

 private:
  std::string path_;
  Grid contact_, gap_;
};

}  // namespace gk
