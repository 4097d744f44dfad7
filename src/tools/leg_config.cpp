#include "yamabico_leg/tools/leg_config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <regex>
#include <sstream>

#include "yamabico_leg/params/core_parameters.h"
#include "yamabico_leg/tools/text_file.h"

namespace yamabico_leg {
namespace tools {
namespace {

using params::RawValue;

// The YAML 1.1 resolvers of PyYAML, which rosparam uses to type a plain scalar (sexagesimal
// numbers left out): what leg_node gets from `rosparam load`, leg_plan gets from the file.
const std::regex kYamlNull("~|null|Null|NULL|");
const std::regex kYamlTrue("yes|Yes|YES|true|True|TRUE|on|On|ON");
const std::regex kYamlFalse("no|No|NO|false|False|FALSE|off|Off|OFF");
const std::regex kYamlInteger(
    "[-+]?0b[0-1_]+|[-+]?0[0-7_]+|[-+]?(0|[1-9][0-9_]*)|[-+]?0x[0-9a-fA-F_]+");
const std::regex kYamlFloat(
    "[-+]?([0-9][0-9_]*)\\.[0-9_]*([eE][-+][0-9]+)?|\\.[0-9_]+([eE][-+][0-9]+)?|"
    "[-+]?\\.(inf|Inf|INF)|\\.(nan|NaN|NAN)");

RawValue yamlInteger(std::string text) {
  text.erase(std::remove(text.begin(), text.end(), '_'), text.end());
  bool negative = false;
  if (!text.empty() && (text[0] == '-' || text[0] == '+')) {
    negative = text[0] == '-';
    text.erase(0, 1);
  }
  int base = 10;
  if (text.size() > 1 && text[0] == '0') {
    if (text[1] == 'x') {
      base = 16;
      text.erase(0, 2);
    } else if (text[1] == 'b') {
      base = 2;
      text.erase(0, 2);
    } else {
      base = 8;
      text.erase(0, 1);
    }
  }
  unsigned long long magnitude = 0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), magnitude, base);
  if (result.ec != std::errc() ||
      magnitude > static_cast<unsigned long long>(std::numeric_limits<long long>::max())) {
    // Beyond 64 bits: still a number, only too large for any parameter.
    return RawValue::ofDouble((negative ? -1.0 : 1.0) * std::strtod(text.c_str(), nullptr));
  }
  const long long value = static_cast<long long>(magnitude);
  return RawValue::ofInteger(negative ? -value : value);
}

RawValue yamlFloat(std::string text) {
  text.erase(std::remove(text.begin(), text.end(), '_'), text.end());
  std::string lower = text;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower.find(".nan") != std::string::npos) {
    return RawValue::ofDouble(std::numeric_limits<double>::quiet_NaN());
  }
  if (lower.find(".inf") != std::string::npos) {
    const double inf = std::numeric_limits<double>::infinity();
    return RawValue::ofDouble(lower[0] == '-' ? -inf : inf);
  }
  return RawValue::ofDouble(std::strtod(text.c_str(), nullptr));
}

RawValue rawFromPlainScalar(const std::string& text) {
  if (std::regex_match(text, kYamlNull)) return RawValue::nothing();
  if (std::regex_match(text, kYamlTrue)) return RawValue::ofBoolean(true);
  if (std::regex_match(text, kYamlFalse)) return RawValue::ofBoolean(false);
  if (std::regex_match(text, kYamlInteger)) return yamlInteger(text);
  if (std::regex_match(text, kYamlFloat)) return yamlFloat(text);
  return RawValue::ofString(text);
}

// A YAML node as rosparam would store it on the parameter server.
RawValue rawFromYaml(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return RawValue::nothing();
    case YAML::NodeType::Map:
      return RawValue::ofMap();
    case YAML::NodeType::Sequence: {
      std::vector<RawValue> items;
      for (const YAML::Node& item : node) items.push_back(rawFromYaml(item));
      return RawValue::ofList(std::move(items));
    }
    case YAML::NodeType::Scalar: {
      const std::string& tag = node.Tag();
      if (tag == "?") return rawFromPlainScalar(node.Scalar());
      if (tag == "!" || tag == "tag:yaml.org,2002:str") return RawValue::ofString(node.Scalar());
      if (tag == "tag:yaml.org,2002:int") return yamlInteger(node.Scalar());
      if (tag == "tag:yaml.org,2002:float") return yamlFloat(node.Scalar());
      return RawValue::other("a value tagged '" + tag + "'");
    }
    default:
      return RawValue::other("an undefined value");
  }
}

bool isNamespace(const std::string& name) {
  const auto& namespaces = params::parameterNamespaces();
  return std::find(namespaces.begin(), namespaces.end(), name) != namespaces.end();
}

std::string unknownKeyMessage(const std::string& name) {
  std::string message = "unknown parameter '" + name.substr(0, 64) + "'";
  const std::string suggestion = params::suggestParameter(name);
  if (!suggestion.empty()) return message + "; did you mean '" + suggestion + "'?";
  message += "; known parameters:";
  for (const params::ParameterSpec& spec : params::parameterSchema()) message += " " + spec.name;
  return message;
}

// Reads one YAML document's map into `config`, in file order.
class YamlReader {
 public:
  YamlReader(const std::string& origin, LegConfig* config, std::string* error)
      : origin_(origin), config_(config), error_(error) {}

  bool readMap(const YAML::Node& map, const std::string& prefix) {
    for (const auto& entry : map) {
      const int line = entry.first.Mark().line + 1;
      if (!entry.first.IsScalar()) {
        return fail(line, "expected NAME: VALUE, got " +
                              params::describeRawValue(rawFromYaml(entry.first)) + " as a key");
      }
      const std::string name = params::canonicalParameterName(prefix + entry.first.Scalar());
      const auto first = lines_.find(name);
      if (first != lines_.end()) {
        return fail(line, "duplicate key '" + name.substr(0, 64) + "' (first at line " +
                              std::to_string(first->second) + ")");
      }
      lines_[name] = line;
      if (isNamespace(name)) {                // a driver plugin's namespace
        if (entry.second.IsNull()) continue;  // an empty section
        if (!entry.second.IsMap()) {
          return fail(line, name + " must be a map of the driver's parameters, got " +
                                params::describeRawValue(rawFromYaml(entry.second)));
        }
        if (!readMap(entry.second, name + "/")) return false;
        continue;
      }
      const params::ParameterSpec* spec = params::findParameter(name);
      if (spec == nullptr) return fail(line, unknownKeyMessage(name));
      std::string message;
      const auto value = params::convertParameter(*spec, rawFromYaml(entry.second), &message);
      if (!value) return fail(line, message);
      config_->values.set(spec->name, *value);
    }
    return true;
  }

  bool fail(int line, const std::string& message) {
    *error_ = origin_ + ":" + std::to_string(line) + ": " + message;
    return false;
  }

 private:
  std::string origin_;
  LegConfig* config_;
  std::string* error_;
  std::map<std::string, int> lines_;  // full name -> line, for duplicates
};

// The 1-based line of the second document: its content's mark, else (empty) the last `---` line.
int secondDocumentLine(const std::string& text, const YAML::Node& second) {
  if (!second.IsNull() && second.Mark().line >= 0) return second.Mark().line + 1;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  int found = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.compare(0, 3, "---") == 0) found = number;
  }
  return found;
}

}  // namespace

core::LegParameters LegConfig::leg() const { return params::toLegParameters(values); }
core::SimulatorOptions LegConfig::simulator() const { return params::toSimulatorOptions(values); }

bool loadConfigText(const std::string& raw_text, const std::string& origin, LegConfig* config,
                    std::string* error) {
  const std::string text = withoutByteOrderMark(raw_text);
  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(text);
  } catch (const YAML::ParserException& e) {
    *error = origin + ":" + std::to_string(e.mark.line + 1) + ":" +
             std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg;
    return false;
  } catch (const YAML::Exception& e) {
    *error = origin + ": YAML error: " + e.what();
    return false;
  }
  YamlReader reader(origin, config, error);
  if (documents.size() > 1) {
    return reader.fail(secondDocumentLine(text, documents[1]),
                       "a second YAML document: a parameter file holds one map of NAME: VALUE");
  }
  if (documents.empty() || documents[0].IsNull()) return true;  // an empty file changes nothing
  const YAML::Node& root = documents[0];
  if (!root.IsMap()) {
    return reader.fail(root.Mark().line + 1,
                       "expected a map of NAME: VALUE at the top level, got " +
                           params::describeRawValue(rawFromYaml(root)));
  }
  try {
    return reader.readMap(root, "");
  } catch (const params::ParameterError& e) {
    *error = origin + ": " + e.what();
    return false;
  } catch (const YAML::Exception& e) {
    *error = origin + ": YAML error: " + e.what();
    return false;
  }
}

bool loadConfigFile(const std::string& path, LegConfig* config, std::string* error) {
  std::string text;
  if (!readTextFile(path, &text, error)) return false;
  return loadConfigText(text, path, config, error);
}

namespace {

// A --set VALUE typed as roslaunch types <param value="...">: true/false, int, float, string.
RawValue rawFromCommandLine(const std::string& text) {
  if (text.empty()) return RawValue::nothing();
  std::string lower = text;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower == "true") return RawValue::ofBoolean(true);
  if (lower == "false") return RawValue::ofBoolean(false);
  const char* begin = text.data() + (text[0] == '+' ? 1 : 0);
  const char* end = text.data() + text.size();
  long long integer = 0;
  const auto as_integer = std::from_chars(begin, end, integer);
  if (as_integer.ec == std::errc() && as_integer.ptr == end) return RawValue::ofInteger(integer);
  char* number_end = nullptr;
  const double number = std::strtod(text.c_str(), &number_end);
  if (number_end == text.c_str() + text.size() &&
      !std::isspace(static_cast<unsigned char>(text[0]))) {
    return RawValue::ofDouble(number);
  }
  return RawValue::ofString(text);
}

}  // namespace

bool applyOverride(const std::string& assignment, LegConfig* config, std::string* error) {
  const std::size_t equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0) {
    *error = "--set " + assignment.substr(0, 64) + ": expected NAME=VALUE";
    return false;
  }
  const std::string name = params::canonicalParameterName(assignment.substr(0, equals));
  const params::ParameterSpec* spec = params::findParameter(name);
  if (spec == nullptr) {
    *error = "--set: " + unknownKeyMessage(name);
    return false;
  }
  std::string message;
  const auto value =
      params::convertParameter(*spec, rawFromCommandLine(assignment.substr(equals + 1)), &message);
  if (!value) {
    *error = "--set: " + message;
    return false;
  }
  config->values.set(spec->name, *value);
  return true;
}

std::string validateConfig(const LegConfig& config) { return config.values.checkTogether(); }

}  // namespace tools
}  // namespace yamabico_leg
