#pragma once
// The gas database (configs/gases.toml): every entry validated like materials.toml — unknown
// keys, unknown correlations, missing or non-positive fields and a missing temperature range
// are refused with the file and the field.
#include <string>

#include "gk/thermal_config.hpp"

namespace gk {

// Gas `name` from `db_file`; the whole file is checked first. `config_file` and `field` name
// where the gas was asked for (for an unknown name).
Gas read_gas(const std::string& db_file, const std::string& name, const std::string& config_file,
             const std::string& field = "gas.name");

// Refuses a temperature outside the gas's correlation range, with a hint when the number is
// plausible in degrees Celsius ("20 K: did you mean 293.15 K?").
void check_gas_temperature(const Gas& gas, double temperature_k, const std::string& file, const std::string& field);

}  // namespace gk
