#include "gk/chi_provider.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "gk/bob_formulas.hpp"
#include "gk/error.hpp"
#include "gk/unit_table.hpp"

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

class FemChi : public ChiProvider {
 public:
  explicit FemChi(const std::string& path) : table_(path, "model.chi_table", true) {}
  std::string name() const override { return "fem"; }
  double chi(double alpha, bool contact, double ratio) const override {
    const double excess = table_.excess(alpha, contact, ratio);
    if (!(excess > 0)) return INFINITY;  // BOB alone already conducts less: no cylinders
    // eq. 2-4 with H_BOB -> infinity removed: excess = 2 / (pi chi^2) in units of 1/(k_s r_c)
    return bob::chi_from_conductances(1 / excess, INFINITY, 1.0, 1.0);
  }

 private:
  UnitTable table_;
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
