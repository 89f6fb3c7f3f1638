#include "gk/conductance_model.hpp"

#include "gk/error.hpp"

namespace gk {

std::unique_ptr<ConductanceModel> make_conductance_model(const ThermalConfig& cfg,
                                                         const Snapshot& snapshot,
                                                         const std::string& packing_file) {
  if (cfg.model == "modified-bob") return make_modified_bob_model(cfg, snapshot, packing_file);
  if (cfg.model == "liggghts-contact") return make_liggghts_contact_model(cfg);
  throw InputError(cfg.source, "model.name", "unknown model '" + cfg.model + "'",
                   "use modified-bob or liggghts-contact");
}

}  // namespace gk
