#include "yamabico_leg/tools/leg_config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <system_error>

namespace yamabico_leg {
namespace tools {
namespace {

using core::LegParameters;
using core::SimulatorOptions;

constexpr const char* kSimulatorPrefix = "simulator.";

// Where a value comes from, for messages: "config/x.yaml" or "--set".
struct Where {
  std::string origin;
  bool file = false;  // append " (line N)" from the node's mark
  // Between the origin and a key: "config/x.yaml: tread: ...", "--set tread: ...".
  const char* separator = ": ";
  int line = -1;  // 0-based line of the key being read, when known
};

std::string lineSuffix(const Where& where, const YAML::Node& node) {
  if (!where.file) return "";
  const int line = where.line >= 0 ? where.line : node.Mark().line;
  if (line < 0) return "";
  return " (line " + std::to_string(line + 1) + ")";
}

std::string describeNode(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Sequence:
      return "a sequence";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Scalar:
      return (node.Tag() == "!" ? "the quoted string '" : "'") + node.Scalar() + "'";
    default:
      return "an undefined value";
  }
}

// Fails with "<origin>: <key>: expected <what>, got <node> (line N)".
bool typeError(const Where& where, const std::string& key, const std::string& what,
               const YAML::Node& node, std::string* error) {
  *error = where.origin + where.separator + key + ": expected " + what + ", got " +
           describeNode(node) + lineSuffix(where, node);
  return false;
}

bool rangeError(const Where& where, const std::string& key, const std::string& rule,
                const YAML::Node& node, std::string* error) {
  *error = where.origin + where.separator + key + ": must be " + rule + ", got " + node.Scalar() +
           lineSuffix(where, node);
  return false;
}

// A plain (unquoted) scalar: what YAML, and therefore rosparam, reads as a number or a bool.
bool plainScalar(const YAML::Node& node) { return node.IsScalar() && node.Tag() != "!"; }

bool parseNumber(const YAML::Node& node, double* value) {
  if (!plainScalar(node)) return false;
  std::string text = node.Scalar();
  if (!text.empty() && text[0] == '+') text.erase(0, 1);
  if (text.empty()) return false;
  const char* end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, *value);
  return result.ec == std::errc() && result.ptr == end && std::isfinite(*value);
}

bool parseInteger(const YAML::Node& node, long long* value) {
  if (!plainScalar(node)) return false;
  std::string text = node.Scalar();
  if (!text.empty() && text[0] == '+') text.erase(0, 1);
  if (text.empty()) return false;
  const char* end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, *value);
  return result.ec == std::errc() && result.ptr == end;
}

bool parseBoolean(const YAML::Node& node, bool* value) {
  if (!plainScalar(node)) return false;
  std::string text = node.Scalar();
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (text == "true" || text == "yes" || text == "on") {
    *value = true;
    return true;
  }
  if (text == "false" || text == "no" || text == "off") {
    *value = false;
    return true;
  }
  return false;
}

// Reads a number that must satisfy `ok` (described by `rule`, e.g. "> 0").
bool readNumber(const Where& where, const std::string& key, const YAML::Node& node,
                const std::function<bool(double)>& ok, const std::string& rule, double* out,
                std::string* error) {
  double value = 0.0;
  if (!parseNumber(node, &value)) return typeError(where, key, "a number", node, error);
  if (!ok(value)) return rangeError(where, key, rule, node, error);
  *out = value;
  return true;
}

bool readInteger(const Where& where, const std::string& key, const YAML::Node& node, long long min,
                 long long max, const std::string& rule, long long* out, std::string* error) {
  long long value = 0;
  if (!parseInteger(node, &value)) return typeError(where, key, "an integer", node, error);
  if (value < min || value > max) return rangeError(where, key, rule, node, error);
  *out = value;
  return true;
}

bool positive(double v) { return v > 0.0; }
bool nonNegative(double v) { return v >= 0.0; }

struct KeyHandler {
  ConfigKey key;
  // Checks `node` and stores it into `config` (ROS-only keys: checks only).
  std::function<bool(const Where&, const YAML::Node&, LegConfig*, std::string*)> apply;
};

KeyHandler numberKey(const std::string& name, double LegParameters::*field) {
  return {{name, ConfigValueKind::kNumber, false},
          [name, field](const Where& w, const YAML::Node& n, LegConfig* c, std::string* e) {
            return readNumber(w, name, n, positive, "> 0", &(c->leg.*field), e);
          }};
}

KeyHandler simulatorNumberKey(const std::string& leaf, double SimulatorOptions::*field,
                              const std::function<bool(double)>& ok, const std::string& rule) {
  const std::string name = kSimulatorPrefix + leaf;
  return {
      {name, ConfigValueKind::kNumber, false},
      [name, field, ok, rule](const Where& w, const YAML::Node& n, LegConfig* c, std::string* e) {
        return readNumber(w, name, n, ok, rule, &(c->simulator.*field), e);
      }};
}

KeyHandler rosKey(const std::string& name, ConfigValueKind kind) {
  return {
      {name, kind, true},
      [name, kind](const Where& w, const YAML::Node& n, LegConfig*, std::string* e) {
        switch (kind) {
          case ConfigValueKind::kNumber: {
            double value = 0.0;
            return parseNumber(n, &value) || typeError(w, name, "a number", n, e);
          }
          case ConfigValueKind::kInteger: {
            long long value = 0;
            return parseInteger(n, &value) || typeError(w, name, "an integer", n, e);
          }
          case ConfigValueKind::kNumberList: {
            bool ok = n.IsSequence();
            for (std::size_t i = 0; ok && i < n.size(); ++i) {
              double value = 0.0;
              ok = parseNumber(n[i], &value);
            }
            return ok || typeError(w, name, "a list of numbers", n, e);
          }
          case ConfigValueKind::kBoolean: {
            bool value = false;
            return parseBoolean(n, &value) || typeError(w, name, "a boolean (true or false)", n, e);
          }
          default:
            return (n.IsScalar() && !n.Scalar().empty()) || typeError(w, name, "a string", n, e);
        }
      }};
}

const std::vector<KeyHandler>& handlers() {
  static const std::vector<KeyHandler> table = [] {
    std::vector<KeyHandler> t;
    t.push_back(numberKey("tread", &LegParameters::tread));
    t.push_back(numberKey("wheel_radius", &LegParameters::wheel_radius));
    t.push_back(numberKey("max_wheel_speed", &LegParameters::max_wheel_speed));
    t.push_back(numberKey("acceleration", &LegParameters::acceleration));
    t.push_back({{"transient", ConfigValueKind::kTransientMode, false},
                 [](const Where& w, const YAML::Node& n, LegConfig* c, std::string* e) {
                   const std::string what = "'synchronized' or 'independent'";
                   if (!n.IsScalar()) return typeError(w, "transient", what, n, e);
                   const auto mode = core::transientModeFromName(n.Scalar());
                   if (!mode) return typeError(w, "transient", what, n, e);
                   c->leg.transient = *mode;
                   return true;
                 }});
    t.push_back(numberKey("control_rate", &LegParameters::control_rate));
    t.push_back({{"fifo_capacity", ConfigValueKind::kInteger, false},
                 [](const Where& w, const YAML::Node& n, LegConfig* c, std::string* e) {
                   long long value = 0;
                   if (!readInteger(w, "fifo_capacity", n, 1, std::numeric_limits<long long>::max(),
                                    ">= 1", &value, e)) {
                     return false;
                   }
                   c->leg.fifo_capacity = static_cast<std::size_t>(value);
                   return true;
                 }});
    t.push_back(rosKey("odom_rate", ConfigValueKind::kNumber));
    t.push_back(rosKey("status_rate", ConfigValueKind::kNumber));
    t.push_back(rosKey("odom_frame", ConfigValueKind::kString));
    t.push_back(rosKey("base_frame", ConfigValueKind::kString));
    t.push_back(rosKey("publish_tf", ConfigValueKind::kBoolean));
    t.push_back(rosKey("left_wheel_joint", ConfigValueKind::kString));
    t.push_back(rosKey("right_wheel_joint", ConfigValueKind::kString));
    t.push_back(rosKey("driver", ConfigValueKind::kString));
    // Further parameters of leg_node (src/ros/leg_node.cpp), with its own defaults.
    t.push_back(rosKey("path_rate", ConfigValueKind::kNumber));
    t.push_back(rosKey("path_max_poses", ConfigValueKind::kInteger));
    t.push_back(rosKey("prediction_horizon", ConfigValueKind::kNumber));
    t.push_back(rosKey("prediction_step", ConfigValueKind::kNumber));
    t.push_back(rosKey("prediction_min_interval", ConfigValueKind::kNumber));
    // SPEC 6: the node may drive /clock itself at realtime_factor under use_sim_time.
    t.push_back(rosKey("drive_clock", ConfigValueKind::kBoolean));
    t.push_back(rosKey("realtime_factor", ConfigValueKind::kNumber));
    t.push_back(rosKey("request_timeout", ConfigValueKind::kNumber));
    t.push_back(rosKey("pose_covariance_diagonal", ConfigValueKind::kNumberList));
    t.push_back(rosKey("twist_covariance_diagonal", ConfigValueKind::kNumberList));
    // The options of the other driver plugin shipped with the package (its own namespace).
    t.push_back(rosKey("joint_topic_driver.joint_states_timeout", ConfigValueKind::kNumber));
    t.push_back(simulatorNumberKey("motor_time_constant", &SimulatorOptions::motor_time_constant,
                                   nonNegative, ">= 0"));
    t.push_back({{"simulator.encoder_ticks_per_rev", ConfigValueKind::kInteger, false},
                 [](const Where& w, const YAML::Node& n, LegConfig* c, std::string* e) {
                   long long value = 0;
                   if (!readInteger(w, "simulator.encoder_ticks_per_rev", n, 0,
                                    std::numeric_limits<int>::max(), ">= 0", &value, e)) {
                     return false;
                   }
                   c->simulator.encoder_ticks_per_rev = static_cast<int>(value);
                   return true;
                 }});
    auto above_minus_one = [](double v) { return v > -1.0; };
    t.push_back(simulatorNumberKey("left_radius_error", &SimulatorOptions::left_radius_error,
                                   above_minus_one, "> -1"));
    t.push_back(simulatorNumberKey("right_radius_error", &SimulatorOptions::right_radius_error,
                                   above_minus_one, "> -1"));
    t.push_back(
        simulatorNumberKey("slip_noise", &SimulatorOptions::slip_noise, nonNegative, ">= 0"));
    t.push_back({{"simulator.seed", ConfigValueKind::kInteger, false},
                 [](const Where& w, const YAML::Node& n, LegConfig* c, std::string* e) {
                   long long value = 0;
                   if (!readInteger(w, "simulator.seed", n, 0, std::numeric_limits<uint32_t>::max(),
                                    "in [0, 4294967295]", &value, e)) {
                     return false;
                   }
                   c->simulator.seed = static_cast<uint32_t>(value);
                   return true;
                 }});
    // Fault injection of the node's simulator plugin (rostests); leg_plan has no driver faults.
    t.push_back(rosKey("simulator.fault_after", ConfigValueKind::kNumber));
    return t;
  }();
  return table;
}

const KeyHandler* findHandler(const std::string& name) {
  for (const KeyHandler& handler : handlers()) {
    if (handler.key.name == name) return &handler;
  }
  return nullptr;
}

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string unknownKeyMessage(const Where& where, const std::string& name,
                              const YAML::Node& key_node) {
  std::string message = where.origin + ": unknown key '" + name + "'" + lineSuffix(where, key_node);
  // Suggest the nearest known name, also matching a simulator option given without its map.
  std::string best;
  std::size_t best_distance = 4;
  for (const KeyHandler& handler : handlers()) {
    const std::string& full = handler.key.name;
    std::size_t distance = editDistance(name, full);
    const std::size_t dot = full.rfind('.');
    if (dot != std::string::npos) {  // an option of a driver namespace given without its map
      distance = std::min(distance, editDistance(name, full.substr(dot + 1)));
    }
    if (distance < best_distance) {
      best_distance = distance;
      best = full;
    }
  }
  if (!best.empty()) {
    message += "; did you mean '" + best + "'?";
  } else {
    message += "; known keys:";
    for (const KeyHandler& handler : handlers()) message += " " + handler.key.name;
  }
  return message;
}

// Accepts "simulator/NAME" (the ROS parameter path) as "simulator.NAME".
std::string canonicalName(std::string name) {
  std::replace(name.begin(), name.end(), '/', '.');
  return name;
}

bool applyMap(const YAML::Node& map, const std::string& prefix, const Where& where,
              LegConfig* config, std::string* error);

bool applyNode(const std::string& name, const YAML::Node& key_node, const YAML::Node& value,
               const Where& where, LegConfig* config, std::string* error) {
  if (name == "simulator" || name == "joint_topic_driver") {  // driver plugin namespaces
    if (value.IsNull()) return true;                          // an empty section
    if (!value.IsMap()) {
      return typeError(where, name,
                       name == "simulator" ? "a map of the simulator's options"
                                           : "a map of the driver's options",
                       value, error);
    }
    return applyMap(value, name + ".", where, config, error);
  }
  const KeyHandler* handler = findHandler(name);
  if (handler == nullptr) {
    *error = unknownKeyMessage(where, name, key_node);
    return false;
  }
  return handler->apply(where, value, config, error);
}

bool applyMap(const YAML::Node& map, const std::string& prefix, const Where& where,
              LegConfig* config, std::string* error) {
  for (const auto& entry : map) {
    if (!entry.first.IsScalar()) {
      *error = where.origin + ": expected NAME: VALUE, got " + describeNode(entry.first) +
               " as a key" + lineSuffix(where, entry.first);
      return false;
    }
    const std::string name = canonicalName(prefix + entry.first.Scalar());
    Where at_key = where;
    at_key.line = entry.first.Mark().line;  // a null value's own mark is on the next line
    if (!applyNode(name, entry.first, entry.second, at_key, config, error)) return false;
  }
  return true;
}

}  // namespace

const std::vector<ConfigKey>& configKeys() {
  static const std::vector<ConfigKey> keys = [] {
    std::vector<ConfigKey> k;
    for (const KeyHandler& handler : handlers()) k.push_back(handler.key);
    return k;
  }();
  return keys;
}

bool loadConfigText(const std::string& text, const std::string& origin, LegConfig* config,
                    std::string* error) {
  const Where where{origin, true};
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    *error = origin + ":" + std::to_string(e.mark.line + 1) + ":" +
             std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg;
    return false;
  } catch (const YAML::Exception& e) {
    *error = origin + ": YAML error: " + e.what();
    return false;
  }
  if (root.IsNull()) return true;  // an empty file changes nothing
  if (!root.IsMap()) {
    *error = origin + ": expected a map of NAME: VALUE at the top level, got " + describeNode(root);
    return false;
  }
  try {
    return applyMap(root, "", where, config, error);
  } catch (const YAML::Exception& e) {
    *error = origin + ": YAML error: " + e.what();
    return false;
  }
}

bool loadConfigFile(const std::string& path, LegConfig* config, std::string* error) {
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    *error = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) {
    *error = path + ": cannot read: " + std::strerror(errno);
    return false;
  }
  return loadConfigText(text.str(), path, config, error);
}

bool applyOverride(const std::string& assignment, LegConfig* config, std::string* error) {
  const std::size_t equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0) {
    *error = "--set " + assignment + ": expected NAME=VALUE";
    return false;
  }
  const std::string name = canonicalName(assignment.substr(0, equals));
  const std::string value_text = assignment.substr(equals + 1);
  const Where where{"--set", false, " "};
  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::Exception& e) {
    *error = "--set " + name + ": cannot read the value '" + value_text + "': " + e.what();
    return false;
  }
  try {
    return applyNode(name, YAML::Node(name), value, where, config, error);
  } catch (const YAML::Exception& e) {
    *error = "--set " + name + ": " + e.what();
    return false;
  }
}

std::string validateConfig(const LegConfig& config) {
  const std::string leg = config.leg.validate();
  if (!leg.empty()) return leg;
  return config.simulator.validate();
}

}  // namespace tools
}  // namespace yamabico_leg
