// The parameters of the leg and of the kinematic simulator, read from the YAML file that leg_node
// also reads (config/default.yaml) and from NAME=VALUE overrides (leg_plan --set). ROS-free: the
// standard library, yaml-cpp and the core.
//
// Keys are flat (ROS private parameters), except the simulator's options, which live in the
// `simulator:` map (the driver plugin's own namespace, ~simulator/NAME for the node); their full
// names are `simulator.NAME` (`simulator/NAME` is accepted too). The ROS-only keys (odom_rate,
// frames, joints, driver, ...) are known and checked for their type, then ignored. Any other key is
// an error.
#pragma once

#include <string>
#include <vector>

#include "yamabico_leg/core/kinematic_simulator.h"
#include "yamabico_leg/core/leg_parameters.h"

namespace yamabico_leg {
namespace tools {

struct LegConfig {
  core::LegParameters leg;
  core::SimulatorOptions simulator;
};

// What kind of value a key takes.
enum class ConfigValueKind { kNumber, kInteger, kBoolean, kString, kTransientMode, kNumberList };

struct ConfigKey {
  std::string name;  // full name: "tread", "simulator.slip_noise"
  ConfigValueKind kind;
  bool ros_only;  // read by leg_node only; leg_plan checks its type and ignores it
};

// Every known key, in the order of config/default.yaml. A parameter that leg_node reads must be
// listed here (as ROS-only when leg_plan has no use for it), or the shared file is rejected.
const std::vector<ConfigKey>& configKeys();

// Reads a YAML file (a map of NAME: VALUE, with the simulator's options in `simulator:`) over
// `config`: keys missing from the file keep their value. False and `error` ("config/x.yaml:
// acceleration: expected a number, got 'fast' (line 5)") on an unreadable file, a YAML syntax
// error, an unknown key, a value of the wrong type or out of range. `config` may be partly updated
// then.
bool loadConfigFile(const std::string& path, LegConfig* config, std::string* error);
// The same for YAML text; `origin` names it in messages (a file name).
bool loadConfigText(const std::string& text, const std::string& origin, LegConfig* config,
                    std::string* error);

// Applies one "NAME=VALUE" assignment (VALUE is read as a YAML scalar, so `transient=independent`,
// `acceleration=1`, `simulator.seed=7`). False and `error` ("--set acceleration: expected a
// number, got 'fast'") on a malformed assignment, an unknown key or a bad value.
bool applyOverride(const std::string& assignment, LegConfig* config, std::string* error);

// The checks of the core on the whole configuration (LegParameters::validate and
// SimulatorOptions::validate). Empty when valid.
std::string validateConfig(const LegConfig& config);

}  // namespace tools
}  // namespace yamabico_leg
