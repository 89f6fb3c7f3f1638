// LIGGGHTS `fix heat/gran/conduction`: solid contacts only, no gas, the pair conductance of
// gk/pair.hpp on the overlap lens; the plates conduct like the grain (wall conductivity = k_s).
#include "gk/conductance_model.hpp"
#include "gk/pair.hpp"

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
      g[u] = liggghts_contact_conductance(k_s, k_s, unit_contact_radius(c, true, 1.0));  // the lens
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
