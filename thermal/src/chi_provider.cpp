#include "gk/chi_provider.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "gk/bob_formulas.hpp"
#include "gk/error.hpp"
#include "gk/h5.hpp"

namespace gk {

double bilinear_clamped(const std::vector<double>& x, const std::vector<double>& y,
                        const std::vector<double>& v, double xq, double yq) {
  auto locate = [](const std::vector<double>& g, double q, size_t& i, double& t) {
    if (g.size() == 1 || q <= g.front()) { i = 0; t = 0; return; }
    if (q >= g.back()) { i = g.size() - 2; t = 1; return; }
    i = static_cast<size_t>(std::upper_bound(g.begin(), g.end(), q) - g.begin()) - 1;
    t = (q - g[i]) / (g[i + 1] - g[i]);
  };
  size_t i, j;
  double s, t;
  locate(x, xq, i, s);
  locate(y, yq, j, t);
  const size_t ny = y.size();
  const size_t i1 = std::min(i + 1, x.size() - 1), j1 = std::min(j + 1, ny - 1);
  return (1 - s) * ((1 - t) * v[i * ny + j] + t * v[i * ny + j1]) +
         s * ((1 - t) * v[i1 * ny + j] + t * v[i1 * ny + j1]);
}

namespace {

class PaperChi : public ChiProvider {
 public:
  std::string name() const override { return "paper"; }
  double chi(double alpha, bool, double) const override { return bob::chi(alpha); }
};

class ConstantChi : public ChiProvider {
 public:
  explicit ConstantChi(double chi) : chi_(chi) {}
  std::string name() const override { return "constant"; }
  double chi(double, bool, double) const override { return chi_; }

 private:
  double chi_;
};

// One scenario of the table on a (ln alpha, ln ratio) grid of excess resistance
// 1/H_FEM - 1/H_BOB (units of 1 / (k_s r_c)).
struct ExcessGrid {
  std::vector<double> ln_alpha, ln_ratio, excess;
};

ExcessGrid read_scenario(hid_t file, const std::string& group, const std::string& key, const std::string& path) {
  const auto alpha = h5::read_doubles(file, group + "/alpha");
  const auto ratio = h5::read_doubles(file, group + "/" + key);
  const auto h_fem = h5::read_doubles(file, group + "/H_FEM");
  const auto h_bob = h5::read_doubles(file, group + "/H_BOB");
  std::map<std::pair<double, double>, double> cell;
  std::vector<double> as, rs;
  for (size_t k = 0; k < alpha.size(); ++k) {
    if (!(h_fem[k] > 0) || !(h_bob[k] > 0) || !(alpha[k] > 0) || !(ratio[k] > 0))
      throw InputError(path, group, "non-positive conductance or coordinate in row " + std::to_string(k),
                       "regenerate it with thermal chi-table");
    cell[{alpha[k], ratio[k]}] = 1 / h_fem[k] - 1 / h_bob[k];
    as.push_back(alpha[k]);
    rs.push_back(ratio[k]);
  }
  for (auto* v : {&as, &rs}) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
  if (as.size() < 2 || rs.empty())
    throw InputError(path, group, "needs at least two alphas", "run thermal chi-table over the paper's grid");
  ExcessGrid g;
  for (double a : as) g.ln_alpha.push_back(std::log(a));
  for (double r : rs) g.ln_ratio.push_back(std::log(r));
  for (double a : as)
    for (double r : rs) {
      auto it = cell.find({a, r});
      if (it == cell.end())
        throw InputError(path, group, "not a full grid (alpha and " + key + " missing a combination)",
                         "run thermal chi-table with complete --alphas and geometry lists");
      g.excess.push_back(it->second);
    }
  return g;
}

class FemChi : public ChiProvider {
 public:
  explicit FemChi(const std::string& path) {
    if (path.empty())
      throw InputError("model.chi_table", "", "model.chi = fem needs the table file",
                       "make one with `thermal chi-table --out FILE.h5` and set model.chi_table=FILE.h5");
    if (!std::filesystem::exists(path))
      throw InputError(path, "model.chi_table", "chi table does not exist", "thermal chi-table --out " + path);
    h5::Handle f = h5::open_input(path, "granular-keff/chi-table", "chi table", "thermal chi-table --out " + path);
    contact_ = read_scenario(f.id(), "contact", "contact_radius", path);
    gap_ = read_scenario(f.id(), "gap", "gap", path);
  }
  std::string name() const override { return "fem"; }
  double chi(double alpha, bool contact, double ratio) const override {
    const ExcessGrid& g = contact ? contact_ : gap_;
    const double excess = bilinear_clamped(g.ln_alpha, g.ln_ratio, g.excess, std::log(alpha),
                                           std::log(std::max(ratio, 1e-300)));
    if (!(excess > 0)) return INFINITY;  // BOB alone already conducts less: no cylinders
    // eq. 2-4 with H_BOB -> infinity removed: excess = 2 / (pi chi^2) in units of 1/(k_s r_c)
    return bob::chi_from_conductances(1 / excess, INFINITY, 1.0, 1.0);
  }

 private:
  ExcessGrid contact_, gap_;
};

}  // namespace

std::unique_ptr<ChiProvider> make_chi_provider(const ThermalConfig& cfg) {
  switch (cfg.chi.kind) {
    case ChiRule::Kind::Paper: return std::make_unique<PaperChi>();
    case ChiRule::Kind::Constant: return std::make_unique<ConstantChi>(cfg.chi.constant);
    case ChiRule::Kind::Fem: return std::make_unique<FemChi>(cfg.chi_table);
  }
  throw InputError(cfg.source, "model.chi", "unknown rule", "paper, fem or a number");
}

}  // namespace gk
