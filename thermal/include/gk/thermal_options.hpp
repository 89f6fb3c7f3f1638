#pragma once
// The thermal config's named values, one enum and one table (gk/choices.hpp) per family. The
// tables of conductance models and linear solvers also hold their factories and live beside
// them (conductance_model.cpp, linear_solver.cpp); the others are in thermal_options.cpp.
// Strings are parsed once, at config time: no name is compared while solving.
#include <vector>

#include "gk/choices.hpp"

namespace gk {

enum class ModelKind { ModifiedBob, LiggghtsContact, PartitionedBob };  // model.name
enum class Cylinders { Auto, On, Off };                                  // model.cylinders
enum class ContactRadius { HertzRescaled, Overlap, Lens };               // model.contact_radius
enum class ChiKind { Paper, Fem, Constant };                             // model.chi (Constant: a number)
enum class Properties { Constant, Temperature };                         // model.properties
enum class BoundaryKind { Plates, GrainLayers };                         // boundary.kind
enum class AdiabaticPlate { None, Bottom, Top };                         // boundary.adiabatic
enum class SolverKind { Auto, Cholmod, Amg, Pcg };                       // solver.name
enum class InitialGuess { Linear, Uniform };                             // solver.initial_guess
enum class RadiationModel { None, ViewFactor };                          // radiation.model
enum class PowerSource { None, Packing };                                // source.per_grain
enum class GasCorrelation { Power, PolynomialCelsius, Constant };        // <gas>.correlation (gases.toml)

// Defined with their factories.
const Choices<ModelKind>& model_choices();    // conductance_model.cpp
const Choices<SolverKind>& solver_choices();  // linear_solver.cpp

const Choices<Cylinders>& cylinder_choices();
const Choices<ContactRadius>& contact_radius_choices();
const Choices<ChiKind>& chi_choices();  // the named rules; a number is Constant
const Choices<Properties>& properties_choices();
const Choices<BoundaryKind>& boundary_choices();
const Choices<AdiabaticPlate>& adiabatic_choices();
const Choices<InitialGuess>& initial_guess_choices();
const Choices<RadiationModel>& radiation_choices();
const Choices<PowerSource>& power_source_choices();
const Choices<GasCorrelation>& gas_correlation_choices();

// Every family of the thermal config, in the order of `thermal --help` and the docs' table.
// model.chi also takes a number (ChoiceFamily::other).
std::vector<ChoiceFamily> thermal_choice_families();

}  // namespace gk
