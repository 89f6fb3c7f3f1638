// LIGGGHTS `fix heat/gran/conduction`: solid contacts only, no gas. Pair conductance
// 4 k_i k_j / (k_i + k_j) sqrt(A), A = pi a^2 the overlap lens area; the plates conduct like
// the grain (wall conductivity = k_s), A = pi (r^2 - dist^2).
#include <cmath>

#include "gk/bob_formulas.hpp"
#include "gk/conductance_model.hpp"

namespace gk {

namespace {

class LiggghtsContactModel : public ConductanceModel {
 public:
  explicit LiggghtsContactModel(double k_s) : k_s_(k_s) {}
  std::string name() const override { return model_choices().name(ModelKind::LiggghtsContact); }
  double gap_reach(double) const override { return 0; }  // gaps do not conduct: contacts only

  std::vector<double> conductances(const std::vector<ContactUnit>& units, double, ModelStats& stats,
                                   const UnitProperties* props) const override {
    std::vector<double> g(units.size(), 0.0);
    for (size_t u = 0; u < units.size(); ++u) {
      const ContactUnit& c = units[u];
      if (!c.is_contact()) continue;
      const double k_s = props ? props->k_s[u] : k_s_;
      const double k_harm = 4 * k_s * k_s / (k_s + k_s);
      const double a = unit_contact_radius(c, true, 1.0);  // the lens
      g[u] = k_harm * std::sqrt(M_PI) * a;
    }
    stats.note = "solid contacts only (no gas), as LIGGGHTS heat/gran/conduction";
    return g;
  }

 private:
  double k_s_;
};

}  // namespace

std::unique_ptr<ConductanceModel> make_liggghts_contact_model(const ThermalConfig& cfg) {
  return std::make_unique<LiggghtsContactModel>(cfg.material.k_s);
}

}  // namespace gk
