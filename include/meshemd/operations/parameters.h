#pragma once
/// \file parameters.h
/// The front door's parameters: each operation (operations/*.h) declares its parameters once
/// (name, kind, help, default, choices, range), and the command-line tool, the Python module and
/// the viewer translate their own arguments into Arguments by those names. So a parameter has
/// one name, one default and one range everywhere, and the library checks every value.
///
/// Names are snake_case ("noise_factor"); the CLI spells them --kebab-case ("--noise-factor").
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "meshemd/errors.h"

namespace meshemd {

enum class ValueKind {
  Flag,     ///< on or off (a CLI flag without a value; Python bool)
  Integer,  ///< a whole number
  Real,     ///< a finite number
  Choice,   ///< one of `choices`
  Text,     ///< any text (a list such as "1,2.5,1", or a keyword the operation reads)
  Reals,    ///< a list of finite numbers
  Indices,  ///< a list of vertex indices
};

struct Parameter {
  std::string name;
  ValueKind kind = ValueKind::Real;
  std::string help;
  /// The default as shown: a value, "from the preset (cad 0.6, flat 0.3, scan 0.3)", or "".
  std::string default_text;
  std::vector<std::string> choices;  ///< Choice: the accepted names
  /// Integer and Real: the accepted range, inclusive unless `*_open`.
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false, max_open = false;
  bool repeatable = false;  ///< may be given more than once (each kept, in order)
  /// A choice that also accepts a number (e.g. noise: auto, none, or sigma).
  bool also_real = false;
  /// A choice that also accepts vertex indices (e.g. features: auto, none, or the vertices).
  bool also_indices = false;
};

/// A value as a front end has it: its own typed value, or text to parse (the CLI's).
using Value = std::variant<bool, std::int64_t, double, std::string, std::vector<double>, std::vector<int>>;

struct Argument {
  std::string name;
  Value value;
};
/// The arguments given, in the order given (repeatable parameters may occur more than once).
using Arguments = std::vector<Argument>;

/// The declared parameter named `name`. \throw InvalidArgument (with "did you mean") otherwise.
const Parameter& find_parameter(const std::vector<Parameter>& parameters, const std::string& name);
/// The declared name closest to `name` (edit distance at most 2, or a prefix), or "".
std::string closest_name(const std::vector<Parameter>& parameters, const std::string& name);

/// Checks and converts one value (text is parsed: the whole of it, finite); \throw InvalidArgument.
bool flag_value(const Parameter& p, const Value& v);
std::int64_t integer_value(const Parameter& p, const Value& v);
double real_value(const Parameter& p, const Value& v);
std::string choice_value(const Parameter& p, const Value& v);
std::string text_value(const Parameter& p, const Value& v);
std::vector<double> reals_value(const Parameter& p, const Value& v);  ///< text: "1,2.5,1"
std::vector<int> indices_value(const Parameter& p, const Value& v);

/// A number as the declarations show it (the shortest text that reads back, "0.6", "1e-05").
std::string number_text(double x);
/// A declaration of any kind but Choice (Integer and Real: the accepted range).
Parameter number_parameter(std::string name, ValueKind kind, std::string help, std::string default_text,
                           double min = -std::numeric_limits<double>::infinity(),
                           double max = std::numeric_limits<double>::infinity(), bool min_open = false,
                           bool max_open = false);
/// A declaration of a Choice among `choices`.
Parameter choice_parameter(std::string name, std::string help, std::vector<std::string> choices,
                           std::string default_text);

/// The range of a number as words ("a number > 0 and at most 1000").
std::string range_text(const Parameter& p);

/// Every argument named by a declared parameter, each given once unless repeatable.
/// \throw InvalidArgument otherwise.
void check_arguments(const std::vector<Parameter>& parameters, const Arguments& args);

/// The last value given for `name`, or null.
const Value* find_argument(const Arguments& args, const std::string& name);

}  // namespace meshemd
