// The core's parameter structs built from checked parameter values (parameter_values.h).
#pragma once

#include "yamabico_leg/core/kinematic_simulator.h"
#include "yamabico_leg/core/leg_parameters.h"
#include "yamabico_leg/params/parameter_values.h"

namespace yamabico_leg {
namespace params {

// From values holding the kCore parameters.
core::LegParameters toLegParameters(const ParameterValues& values);
// From values holding the kSimulator parameters (fault_after is the ROS plugin's own).
core::SimulatorOptions toSimulatorOptions(const ParameterValues& values);

}  // namespace params
}  // namespace yamabico_leg
