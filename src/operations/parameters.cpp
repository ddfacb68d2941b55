#include "meshemd/operations/parameters.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace meshemd {

namespace {

int edit_distance(const std::string& a, const std::string& b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// The whole of `text` as a finite number, or NaN.
double parse_real(const std::string& text) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text[0]))) return std::nan("");
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) return std::nan("");
  return v;
}

std::string shown(const Value& v) {
  if (const auto* s = std::get_if<std::string>(&v)) return "'" + *s + "'";
  if (const auto* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&v)) {
    std::ostringstream o;
    o << *d;
    return o.str();
  }
  return "a list";
}

void check_range(const Parameter& p, double x, const Value& v) {
  const bool low = p.min_open ? x > p.min : x >= p.min;
  const bool high = p.max_open ? x < p.max : x <= p.max;
  if (!(low && high)) throw InvalidArgument(p.name, "must be " + range_text(p) + ", not " + shown(v));
}

}  // namespace

std::string number_text(double x) {
  std::ostringstream o;
  o << x;
  return o.str();
}

Parameter number_parameter(std::string name, ValueKind kind, std::string help, std::string default_text, double min,
                           double max, bool min_open, bool max_open) {
  Parameter p;
  p.name = std::move(name);
  p.kind = kind;
  p.help = std::move(help);
  p.default_text = std::move(default_text);
  p.min = min;
  p.max = max;
  p.min_open = min_open;
  p.max_open = max_open;
  return p;
}

Parameter choice_parameter(std::string name, std::string help, std::vector<std::string> choices,
                           std::string default_text) {
  Parameter p = number_parameter(std::move(name), ValueKind::Choice, std::move(help), std::move(default_text));
  p.choices = std::move(choices);
  return p;
}

std::string range_text(const Parameter& p) {
  const std::string what = p.kind == ValueKind::Integer ? "a whole number" : "a number";
  const bool lo = std::isfinite(p.min), hi = std::isfinite(p.max);
  if (lo && hi && !p.min_open && !p.max_open) return what + " from " + number_text(p.min) + " to " + number_text(p.max);
  std::string s = what;
  if (lo) s += std::string(p.min_open ? " > " : " >= ") + number_text(p.min);
  if (lo && hi) s += " and";
  if (hi) s += std::string(p.max_open ? " < " : " at most ") + number_text(p.max);
  return s;
}

std::string closest_name(const std::vector<Parameter>& parameters, const std::string& name) {
  std::string best;
  int best_d = 3;
  for (const Parameter& p : parameters) {
    const int d = edit_distance(p.name, name);
    const bool prefix = name.size() >= 3 && p.name.rfind(name, 0) == 0;
    if (d < best_d || (prefix && best.empty())) {
      best = p.name;
      best_d = prefix ? std::min(d, best_d) : d;
    }
  }
  return best;
}

const Parameter& find_parameter(const std::vector<Parameter>& parameters, const std::string& name) {
  for (const Parameter& p : parameters)
    if (p.name == name) return p;
  const std::string near = closest_name(parameters, name);
  throw InvalidArgument(name, near.empty() ? "no such parameter" : "no such parameter (did you mean " + near + "?)");
}

bool flag_value(const Parameter& p, const Value& v) {
  if (const auto* b = std::get_if<bool>(&v)) return *b;
  if (const auto* s = std::get_if<std::string>(&v)) {
    if (*s == "on") return true;
    if (*s == "off") return false;
  }
  throw InvalidArgument(p.name, "must be on or off (true or false), not " + shown(v));
}

std::int64_t integer_value(const Parameter& p, const Value& v) {
  double x = std::nan("");
  if (const auto* i = std::get_if<std::int64_t>(&v)) x = static_cast<double>(*i);
  if (const auto* s = std::get_if<std::string>(&v)) x = parse_real(*s);
  if (!std::isfinite(x) || x != std::floor(x) || std::abs(x) > 9e15)
    throw InvalidArgument(p.name, "must be " + range_text(p) + ", not " + shown(v));
  check_range(p, x, v);
  return static_cast<std::int64_t>(x);
}

double real_value(const Parameter& p, const Value& v) {
  double x = std::nan("");
  if (const auto* d = std::get_if<double>(&v)) x = *d;
  if (const auto* i = std::get_if<std::int64_t>(&v)) x = static_cast<double>(*i);
  if (const auto* s = std::get_if<std::string>(&v)) x = parse_real(*s);
  if (!std::isfinite(x)) throw InvalidArgument(p.name, "must be " + range_text(p) + ", not " + shown(v));
  check_range(p, x, v);
  return x;
}

std::string choice_value(const Parameter& p, const Value& v) {
  const auto* s = std::get_if<std::string>(&v);
  if (s && std::find(p.choices.begin(), p.choices.end(), *s) != p.choices.end()) return *s;
  std::string list;
  for (const std::string& c : p.choices) list += (list.empty() ? "" : ", ") + c;
  throw InvalidArgument(p.name,
                        "must be one of " + list + (p.also_real ? " or " + range_text(p) : "") + ", not " + shown(v));
}

std::string text_value(const Parameter& p, const Value& v) {
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  throw InvalidArgument(p.name, "must be text, not " + shown(v));
}

std::vector<double> reals_value(const Parameter& p, const Value& v) {
  std::vector<double> out;
  if (const auto* list = std::get_if<std::vector<double>>(&v)) {
    out = *list;
  } else if (const auto* s = std::get_if<std::string>(&v)) {
    std::string item;
    std::stringstream in(*s);
    bool any = false;
    while (std::getline(in, item, ',')) {
      any = true;
      const double x = parse_real(item);
      if (!std::isfinite(x)) throw InvalidArgument(p.name, "'" + *s + "' is not a list of numbers such as 1,2.5,1");
      out.push_back(x);
    }
    if (!any || s->back() == ',')
      throw InvalidArgument(p.name, "'" + *s + "' is not a list of numbers such as 1,2.5,1");
  } else {
    throw InvalidArgument(p.name, "must be a list of numbers, not " + shown(v));
  }
  if (out.empty()) throw InvalidArgument(p.name, "is empty");
  for (double x : out)
    if (!std::isfinite(x)) throw InvalidArgument(p.name, "contains NaN or Inf");
  return out;
}

std::vector<int> indices_value(const Parameter& p, const Value& v) {
  if (const auto* list = std::get_if<std::vector<int>>(&v)) return *list;
  throw InvalidArgument(p.name, "must be a list of vertex indices, not " + shown(v));
}

void check_arguments(const std::vector<Parameter>& parameters, const Arguments& args) {
  for (size_t i = 0; i < args.size(); ++i) {
    const Parameter& p = find_parameter(parameters, args[i].name);
    if (p.repeatable) continue;
    for (size_t j = 0; j < i; ++j)
      if (args[j].name == args[i].name) throw InvalidArgument(p.name, "is given more than once");
  }
}

const Value* find_argument(const Arguments& args, const std::string& name) {
  const Value* v = nullptr;
  for (const Argument& a : args)
    if (a.name == name) v = &a.value;
  return v;
}

}  // namespace meshemd
