// The parameters of leg_plan, read from the YAML file that leg_node also reads
// (config/default.yaml) and from NAME=VALUE overrides (leg_plan --set), checked by the one
// parameter schema (yamabico_leg/params/parameter_schema.h), so that leg_plan accepts and rejects
// exactly what leg_node does, with the same message. ROS-free: the standard library, yaml-cpp
// and the core.
//
// The YAML is typed as rosparam types it (YAML 1.1): `1.0e-3` is a number but `1e-3` and "0.5"
// are strings, yes/no/on/off are booleans. Keys are flat, except the drivers' options, which live
// in their namespace maps (`simulator:`, `joint_topic_driver:`); their full names are
// `simulator/NAME` (`simulator.NAME` is accepted too). Every parameter of the schema is known and
// checked (the node's and JointTopicDriver's too, which leg_plan then ignores); any other key, a
// duplicated key or a second YAML document is an error.
#pragma once

#include <string>

#include "yamabico_leg/core/kinematic_simulator.h"
#include "yamabico_leg/core/leg_parameters.h"
#include "yamabico_leg/params/parameter_values.h"

namespace yamabico_leg {
namespace tools {

struct LegConfig {
  params::ParameterValues values{params::kAllOwners};  // every parameter, defaults first

  core::LegParameters leg() const;
  core::SimulatorOptions simulator() const;
};

// Reads a YAML file over `config`: keys missing from the file keep their value. False and
// `error` as "FILE:LINE: MESSAGE" ("config/x.yaml:5: acceleration must be in [0.001, 100]
// m/s^2, got 1000") on an unreadable file or a directory, a YAML syntax error, an unknown or
// duplicated key, a second document, a bad value. `config` may be partly updated then.
bool loadConfigFile(const std::string& path, LegConfig* config, std::string* error);
// The same for YAML text; `origin` names it in messages (a file name).
bool loadConfigText(const std::string& text, const std::string& origin, LegConfig* config,
                    std::string* error);

// Applies one "NAME=VALUE" assignment. VALUE is typed as roslaunch types a <param value=...>:
// true/false, an integer, a number (1e308 too), else a string. False and `error` ("--set:
// acceleration must be a number in [0.001, 100] m/s^2, got the string 'fast'") on a malformed
// assignment, an unknown key or a bad value.
bool applyOverride(const std::string& assignment, LegConfig* config, std::string* error);

// The rules between parameters (params::ParameterValues::checkTogether). Empty when valid.
std::string validateConfig(const LegConfig& config);

}  // namespace tools
}  // namespace yamabico_leg
