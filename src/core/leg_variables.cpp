// Names, kinds and values of the leg status variables (paper Table 1, section 2.1 (5)).
#include "yamabico_leg/core/leg_variables.h"

#include <cctype>
#include <cmath>
#include <locale>
#include <sstream>

namespace yamabico_leg {
namespace core {
namespace {

bool equalsIgnoreCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i]))) {
      return false;
    }
  }
  return true;
}

struct VariableSpelling {
  const char* name;
  Variable variable;
};

// Canonical names first; then the paper's digit-zero spellings of the offsets (2.1 (5) writes
// "XX0 | YY0 | DDO | SSO", and its examples "SS0").
constexpr VariableSpelling kVariableSpellings[] = {
    {"XX", Variable::kXX},   {"YY", Variable::kYY},   {"DD", Variable::kDD},
    {"SS", Variable::kSS},   {"XXO", Variable::kXXO}, {"YYO", Variable::kYYO},
    {"DDO", Variable::kDDO}, {"SSO", Variable::kSSO}, {"VR", Variable::kVR},
    {"VL", Variable::kVL},   {"XX0", Variable::kXXO}, {"YY0", Variable::kYYO},
    {"DD0", Variable::kDDO}, {"SS0", Variable::kSSO},
};

}  // namespace

const char* variableName(Variable variable) {
  switch (variable) {
    case Variable::kXX:
      return "XX";
    case Variable::kYY:
      return "YY";
    case Variable::kDD:
      return "DD";
    case Variable::kSS:
      return "SS";
    case Variable::kXXO:
      return "XXO";
    case Variable::kYYO:
      return "YYO";
    case Variable::kDDO:
      return "DDO";
    case Variable::kSSO:
      return "SSO";
    case Variable::kVR:
      return "VR";
    case Variable::kVL:
      return "VL";
  }
  return "?";
}

const char* intervalName(Interval interval) {
  switch (interval) {
    case Interval::kSSI:
      return "SSI";
    case Interval::kDDI:
      return "DDI";
  }
  return "?";
}

const char* quantityName(Quantity quantity) {
  switch (quantity) {
    case Quantity::kLength:
      return "a length";
    case Quantity::kAngle:
      return "an angle";
    case Quantity::kSpeed:
      return "a speed";
  }
  return "?";
}

std::optional<Variable> variableFromName(std::string_view name) {
  for (const auto& spelling : kVariableSpellings) {
    if (equalsIgnoreCase(name, spelling.name)) return spelling.variable;
  }
  return std::nullopt;
}

std::optional<Interval> intervalFromName(std::string_view name) {
  // The paper's own examples write "set (SSI, 10)" but also "reset (DD)" (2.1): SS and DD name the
  // intervals there, since set/reset take nothing else.
  if (equalsIgnoreCase(name, "SSI") || equalsIgnoreCase(name, "SS")) return Interval::kSSI;
  if (equalsIgnoreCase(name, "DDI") || equalsIgnoreCase(name, "DD")) return Interval::kDDI;
  return std::nullopt;
}

bool isUpdatable(Variable variable) {
  return variable == Variable::kXX || variable == Variable::kYY || variable == Variable::kDD ||
         variable == Variable::kSS;
}

Quantity quantityOf(Variable variable) {
  switch (variable) {
    case Variable::kDD:
    case Variable::kDDO:
      return Quantity::kAngle;
    case Variable::kVR:
    case Variable::kVL:
      return Quantity::kSpeed;
    default:
      return Quantity::kLength;
  }
}

Quantity quantityOf(Interval interval) {
  return interval == Interval::kDDI ? Quantity::kAngle : Quantity::kLength;
}

std::string formatNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  // Streams imbued with the classic locale: the text must not depend on the process's locale.
  std::string text;
  for (int precision = 15; precision <= 17; ++precision) {
    std::ostringstream out;
    out.imbue(std::locale::classic());
    out.precision(precision);
    out << value;
    text = out.str();
    std::istringstream in(text);
    in.imbue(std::locale::classic());
    double back = 0.0;
    in >> back;
    if (back == value) break;
  }
  return text;
}

double LegVariables::value(Variable variable) const {
  switch (variable) {
    case Variable::kXX:
      return xx;
    case Variable::kYY:
      return yy;
    case Variable::kDD:
      return dd;
    case Variable::kSS:
      return ss;
    case Variable::kXXO:
      return xxo;
    case Variable::kYYO:
      return yyo;
    case Variable::kDDO:
      return ddo;
    case Variable::kSSO:
      return sso;
    case Variable::kVR:
      return vr;
    case Variable::kVL:
      return vl;
  }
  return 0.0;
}

}  // namespace core
}  // namespace yamabico_leg
