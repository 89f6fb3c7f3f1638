#include "gk/unit_table.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "gk/chi_provider.hpp"
#include "gk/error.hpp"
#include "gk/h5.hpp"

namespace gk {

namespace {

UnitTable::Grid read_scenario(hid_t file, const std::string& group, const std::string& key,
                              const std::string& path, bool needs_bob) {
  const auto alpha = h5::read_doubles(file, group + "/alpha");
  const auto ratio = h5::read_doubles(file, group + "/" + key);
  const auto h_fem = h5::read_doubles(file, group + "/H_FEM");
  const auto h_bob = h5::read_doubles(file, group + "/H_BOB");
  std::map<std::pair<double, double>, std::pair<double, double>> cell;  // (excess, ln H_FEM)
  std::vector<double> as, rs;
  for (size_t k = 0; k < alpha.size(); ++k) {
    if (!(h_fem[k] > 0) || (needs_bob && !(h_bob[k] > 0)) || !(alpha[k] > 0) || !(ratio[k] > 0))
      throw InputError(path, group, "non-positive conductance or coordinate in row " + std::to_string(k),
                       needs_bob ? "regenerate it with thermal chi-table over alpha >= 2 (BOB's gap conductance is 0 at alpha = 1)"
                                 : "regenerate it with thermal chi-table");
    cell[{alpha[k], ratio[k]}] = {h_bob[k] > 0 ? 1 / h_fem[k] - 1 / h_bob[k] : -INFINITY, std::log(h_fem[k])};
    as.push_back(alpha[k]);
    rs.push_back(ratio[k]);
  }
  for (auto* v : {&as, &rs}) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
  if (as.size() < 2 || rs.empty())
    throw InputError(path, group, "needs at least two alphas", "run thermal chi-table over the paper's grid");
  UnitTable::Grid g;
  for (double a : as) g.ln_alpha.push_back(std::log(a));
  for (double r : rs) g.ln_ratio.push_back(std::log(r));
  for (double a : as)
    for (double r : rs) {
      auto it = cell.find({a, r});
      if (it == cell.end())
        throw InputError(path, group, "not a full grid (alpha and " + key + " missing a combination)",
                         "run thermal chi-table with complete --alphas and geometry lists");
      g.excess.push_back(it->second.first);
      g.ln_h_fem.push_back(it->second.second);
    }
  return g;
}

}  // namespace

UnitTable::UnitTable(const std::string& path, const std::string& field, bool needs_bob) : path_(path) {
  if (path.empty())
    throw InputError(field, "", "needs the table of FEM units",
                     "make one with `thermal chi-table --out FILE.h5` and set " + field + "=FILE.h5");
  if (!std::filesystem::exists(path))
    throw InputError(path, field, "unit table does not exist", "thermal chi-table --out " + path);
  h5::Handle f = h5::open_input(path, "granular-keff/chi-table", "chi table", "thermal chi-table --out " + path);
  contact_ = read_scenario(f.id(), "contact", "contact_radius", path, needs_bob);
  gap_ = read_scenario(f.id(), "gap", "gap", path, needs_bob);
}

double UnitTable::excess(double alpha, bool contact, double ratio) const {
  const Grid& g = contact ? contact_ : gap_;
  return bilinear_clamped(g.ln_alpha, g.ln_ratio, g.excess, std::log(alpha), std::log(std::max(ratio, 1e-300)));
}

double UnitTable::conductance(double alpha, bool contact, double ratio) const {
  const Grid& g = contact ? contact_ : gap_;
  return std::exp(bilinear_clamped(g.ln_alpha, g.ln_ratio, g.ln_h_fem, std::log(alpha),
                                   std::log(std::max(ratio, 1e-300))));
}

double UnitTable::clamp_ratio(bool contact, double ratio) const {
  const Grid& g = contact ? contact_ : gap_;
  return std::clamp(ratio, std::exp(g.ln_ratio.front()), std::exp(g.ln_ratio.back()));
}

double UnitTable::max_alpha() const { return std::exp(std::min(contact_.ln_alpha.back(), gap_.ln_alpha.back())); }

}  // namespace gk
