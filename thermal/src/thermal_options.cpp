#include "gk/thermal_options.hpp"

namespace gk {

const Choices<Cylinders>& cylinder_choices() {
  static const Choices<Cylinders> c{"model.cylinders",
                                    {{"auto", Cylinders::Auto, "cylinders up to model.original_bob_above_alpha (the paper)"},
                                     {"on", Cylinders::On, "cylinders in every unit"},
                                     {"off", Cylinders::Off, "the original BOB unit, no cylinders"}}};
  return c;
}

const Choices<ContactRadius>& contact_radius_choices() {
  static const Choices<ContactRadius> c{
      "model.contact_radius",
      {{"hertz-rescaled", ContactRadius::HertzRescaled, "Hertz radius of the overlap, rescaled to the real modulus"},
       {"overlap", ContactRadius::Overlap, "Hertz radius sqrt(r_ij d / 2) of the overlap as dumped"},
       {"lens", ContactRadius::Lens, "circle where the undeformed spheres (sphere and plate) intersect"}}};
  return c;
}

const Choices<ChiKind>& chi_choices() {
  static const Choices<ChiKind> c{"model.chi",
                                  {{"paper", ChiKind::Paper, "chi = 1.3121 alpha^-0.19 per unit (eq. 2-5)"},
                                   {"fem", ChiKind::Fem, "chi from model.chi_table (thermal chi-table)"}},
                                  "a number in (0, 2]"};
  return c;
}

const Choices<Properties>& properties_choices() {
  static const Choices<Properties> c{
      "model.properties",
      {{"constant", Properties::Constant, "k_s and k_g at gas.temperature"},
       {"temperature", Properties::Temperature, "each unit at its own temperatures (k_s(T) law, gas correlation)"}}};
  return c;
}

const Choices<BoundaryKind>& boundary_choices() {
  static const Choices<BoundaryKind> c{
      "boundary.kind",
      {{"plates", BoundaryKind::Plates, "the container's top and bottom plates (the paper)"},
       {"grain-layers", BoundaryKind::GrainLayers, "the lowest and highest grain layers (resistor-network codes)"}}};
  return c;
}

const Choices<AdiabaticPlate>& adiabatic_choices() {
  static const Choices<AdiabaticPlate> c{"boundary.adiabatic",
                                         {{"none", AdiabaticPlate::None, "both plates held"},
                                          {"bottom", AdiabaticPlate::Bottom, "the bottom plate takes no heat"},
                                          {"top", AdiabaticPlate::Top, "the top plate takes no heat"}}};
  return c;
}

const Choices<InitialGuess>& initial_guess_choices() {
  static const Choices<InitialGuess> c{"solver.initial_guess",
                                       {{"linear", InitialGuess::Linear, "temperatures linear in height"},
                                        {"uniform", InitialGuess::Uniform, "the plates' mean everywhere"}}};
  return c;
}

const Choices<RadiationModel>& radiation_choices() {
  static const Choices<RadiationModel> c{
      "radiation.model",
      {{"none", RadiationModel::None, "no radiation"},
       {"view-factor", RadiationModel::ViewFactor, "grey diffuse exchange by ray-traced view factors"}}};
  return c;
}

const Choices<PowerSource>& power_source_choices() {
  static const Choices<PowerSource> c{"source.per_grain",
                                      {{"none", PowerSource::None, "no per-grain source"},
                                       {"packing", PowerSource::Packing, "the snapshot's power dataset, W per grain"}}};
  return c;
}

const Choices<GasCorrelation>& gas_correlation_choices() {
  static const Choices<GasCorrelation> c{
      "correlation",
      {{"power", GasCorrelation::Power, "k_g = coeff T^exponent, T in K"},
       {"polynomial_celsius", GasCorrelation::PolynomialCelsius, "k_g = sum_i coeffs[i] t^i, t in degrees C"},
       {"constant", GasCorrelation::Constant, "k_g = conductivity"}}};
  return c;
}

std::vector<ChoiceFamily> thermal_choice_families() {
  return {model_choices().family(),          cylinder_choices().family(),      contact_radius_choices().family(),
          chi_choices().family(),            properties_choices().family(),    boundary_choices().family(),
          adiabatic_choices().family(),      solver_choices().family(),        initial_guess_choices().family(),
          radiation_choices().family(),      power_source_choices().family()};
}

}  // namespace gk
