#include "interlock/core/params.hpp"

#include "interlock/core/error.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace interlock {

void ParamSet::add(ParamSpec s) {
  if (index_.count(s.key))
    throw Error("internal: parameter '" + s.key + "' declared twice");
  index_[s.key] = specs_.size();
  specs_.push_back(std::move(s));
  values_.emplace_back();
  const ParamSpec& spec = specs_.back();
  if (spec.kind == ParamKind::Text)
    values_.back() = Value{0.0, {}, spec.default_text, spec.default_text, false};
  else
    assign(spec, values_.back(), spec.default_text, "default of " + spec.key);
  values_.back().explicit_set = false;
}

void ParamSet::real(const std::string& key, const std::string& def, Dim dim,
                    const std::string& cli_unit, double lo, double hi, bool lo_open,
                    const std::string& doc) {
  ParamSpec s;
  s.key = key;
  s.dim = dim;
  s.cli_unit = cli_unit;
  s.lo = lo;
  s.hi = hi;
  s.lo_open = lo_open;
  s.doc = doc;
  s.default_text = def;
  add(std::move(s));
}

void ParamSet::integer(const std::string& key, long def, long lo, long hi, const std::string& doc) {
  ParamSpec s;
  s.key = key;
  s.kind = ParamKind::Integer;
  s.lo = static_cast<double>(lo);
  s.hi = static_cast<double>(hi);
  s.doc = doc;
  s.default_text = std::to_string(def);
  add(std::move(s));
}

void ParamSet::choice(const std::string& key, const std::string& def,
                      std::vector<std::string> choices, const std::string& doc) {
  ParamSpec s;
  s.key = key;
  s.kind = ParamKind::Choice;
  s.choices = std::move(choices);
  s.doc = doc;
  s.default_text = def;
  add(std::move(s));
}

void ParamSet::text(const std::string& key, const std::string& def, const std::string& doc) {
  ParamSpec s;
  s.key = key;
  s.kind = ParamKind::Text;
  s.doc = doc;
  s.default_text = def;
  add(std::move(s));
}

void ParamSet::vec3(const std::string& key, const std::string& def, Dim dim,
                    const std::string& cli_unit, const std::string& doc) {
  ParamSpec s;
  s.key = key;
  s.kind = ParamKind::Vec3;
  s.dim = dim;
  s.cli_unit = cli_unit;
  s.doc = doc;
  s.default_text = def;
  add(std::move(s));
}

const ParamSpec& ParamSet::spec(const std::string& key) const {
  auto it = index_.find(key);
  if (it == index_.end())
    throw Error("internal: parameter '" + key + "' is not declared");
  return specs_[it->second];
}

void ParamSet::assign(const ParamSpec& s, Value& v, const std::string& text,
                      const std::string& source) {
  const std::string where = source + ": " + s.key + " = '" + text + "'";
  switch (s.kind) {
  case ParamKind::Real: {
    const double x = parse_quantity(text, s.dim, s.cli_unit, where);
    const double unit = s.cli_unit.empty() ? 1.0 : unit_factor(s.cli_unit, s.dim, where);
    const bool below = s.lo_open ? !(x > s.lo * unit) : x < s.lo * unit;
    if (below || x > s.hi * unit) {
      const std::string u = s.cli_unit.empty() ? si_unit(s.dim) : s.cli_unit;
      std::string range;
      if (!std::isinf(s.lo))
        range = fmt::format("{} {:g}", s.lo_open ? ">" : ">=", s.lo);
      if (!std::isinf(s.hi))
        range += fmt::format("{}<= {:g}", range.empty() ? "" : " and ", s.hi);
      fail(where, fmt::format("out of range: must be {} {}", range, u));
    }
    v.number = x;
    break;
  }
  case ParamKind::Integer: {
    const double x = parse_quantity(text, Dim::None, "", where);
    if (x != std::floor(x))
      fail(where, "not a whole number");
    if (x < s.lo || x > s.hi)
      fail(where, fmt::format("out of range: must be from {:g} to {:g}", s.lo, s.hi));
    v.number = x;
    break;
  }
  case ParamKind::Choice: {
    bool ok = false;
    for (const auto& c : s.choices)
      ok = ok || c == text;
    if (!ok) {
      std::string list;
      for (const auto& c : s.choices)
        list += (list.empty() ? "" : ", ") + c;
      fail(where, "not one of: " + list);
    }
    v.text = text;
    break;
  }
  case ParamKind::Text: v.text = text; break;
  case ParamKind::Vec3: {
    std::string t = text;
    for (char& c : t)
      if (c == ',' || c == '[' || c == ']')
        c = ' ';
    std::istringstream in(t);
    std::string a, b, c, unit;
    in >> a >> b >> c;
    std::getline(in, unit);
    if (c.empty())
      fail(where, "expected three numbers, e.g. \"0 0 1\"");
    const std::string u = unit.find_first_not_of(' ') == std::string::npos ? "" : unit;
    v.v3 = {parse_quantity(a + " " + u, s.dim, s.cli_unit, where),
            parse_quantity(b + " " + u, s.dim, s.cli_unit, where),
            parse_quantity(c + " " + u, s.dim, s.cli_unit, where)};
    break;
  }
  }
  v.given = text;
  v.explicit_set = true;
}

void ParamSet::set(const std::string& key, const std::string& value, const std::string& source) {
  auto it = index_.find(key);
  if (it == index_.end())
    fail(source, key, value, "unknown key");
  assign(specs_[it->second], values_[it->second], value, source);
}

namespace {

void flatten(const toml::table& t, const std::string& prefix,
             std::vector<std::pair<std::string, std::string>>& out, const std::string& source) {
  for (const auto& [k, node] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = node.as_table()) {
      flatten(*sub, key, out, source);
    } else if (const auto* s = node.as_string()) {
      out.emplace_back(key, s->get());
    } else if (const auto* i = node.as_integer()) {
      out.emplace_back(key, std::to_string(i->get()));
    } else if (const auto* f = node.as_floating_point()) {
      out.emplace_back(key, fmt::format("{:.17g}", f->get()));
    } else if (const auto* b = node.as_boolean()) {
      out.emplace_back(key, b->get() ? "1" : "0");
    } else if (const auto* arr = node.as_array()) {
      std::string joined;
      for (const auto& el : *arr) {
        if (const auto* i = el.as_integer())
          joined += (joined.empty() ? "" : " ") + std::to_string(i->get());
        else if (const auto* f = el.as_floating_point())
          joined += (joined.empty() ? "" : " ") + fmt::format("{:.17g}", f->get());
        else
          fail(source, key, "[...]", "arrays may hold numbers only");
      }
      out.emplace_back(key, joined);
    } else {
      fail(source, key, "?", "arrays and dates are not accepted here");
    }
  }
}

} // namespace

void ParamSet::set_toml_text(const std::string& text, const std::string& source) {
  toml::table t;
  try {
    t = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    fail(source, fmt::format("TOML error at line {}, column {}: {}", b.line, b.column,
                             std::string(e.description())));
  }
  std::vector<std::pair<std::string, std::string>> kv;
  flatten(t, "", kv, source);
  for (const auto& [k, v] : kv)
    set(k, v, source);
}

void ParamSet::set_toml_file(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    fail(path, "cannot open parameter file");
  std::stringstream ss;
  ss << in.rdbuf();
  set_toml_text(ss.str(), path);
}

bool ParamSet::is_set(const std::string& key) const {
  spec(key);
  return values_[index_.at(key)].explicit_set;
}

double ParamSet::get_real(const std::string& key) const {
  const auto& s = spec(key);
  if (s.kind != ParamKind::Real && s.kind != ParamKind::Integer)
    throw Error("internal: parameter '" + key + "' is not a number");
  return values_[index_.at(key)].number;
}

long ParamSet::get_int(const std::string& key) const {
  if (spec(key).kind != ParamKind::Integer)
    throw Error("internal: parameter '" + key + "' is not an integer");
  return static_cast<long>(values_[index_.at(key)].number);
}

std::array<double, 3> ParamSet::get_vec3(const std::string& key) const {
  if (spec(key).kind != ParamKind::Vec3)
    throw Error("internal: parameter '" + key + "' is not a vector");
  return values_[index_.at(key)].v3;
}

const std::string& ParamSet::get_text(const std::string& key) const {
  const auto& s = spec(key);
  if (s.kind != ParamKind::Choice && s.kind != ParamKind::Text)
    throw Error("internal: parameter '" + key + "' is not text");
  return values_[index_.at(key)].text;
}

std::string ParamSet::value_text(const std::string& key) const {
  spec(key);
  return values_[index_.at(key)].given;
}

std::string ParamSet::to_toml() const {
  std::string out;
  for (size_t i = 0; i < specs_.size(); ++i) {
    const auto& s = specs_[i];
    const auto& v = values_[i];
    switch (s.kind) {
    case ParamKind::Real:
      out += fmt::format("\"{}\" = {:.17g} # {}\n", s.key, v.number, si_unit(s.dim));
      break;
    case ParamKind::Integer: out += fmt::format("\"{}\" = {}\n", s.key, v.number); break;
    case ParamKind::Choice:
    case ParamKind::Text: out += fmt::format("\"{}\" = \"{}\"\n", s.key, v.text); break;
    case ParamKind::Vec3:
      out += fmt::format("\"{}\" = [{:.17g}, {:.17g}, {:.17g}] # {}\n", s.key, v.v3[0], v.v3[1],
                         v.v3[2], si_unit(s.dim));
      break;
    }
  }
  return out;
}

namespace {
std::string range_text(const ParamSpec& s) {
  switch (s.kind) {
  case ParamKind::Real: {
    const std::string u = s.cli_unit.empty() ? si_unit(s.dim) : s.cli_unit;
    std::string r = std::isinf(s.lo) ? "" : fmt::format("{}{:g}", s.lo_open ? ">" : ">=", s.lo);
    if (!std::isinf(s.hi))
      r += fmt::format("{}<={:g}", r.empty() ? "" : ", ", s.hi);
    return fmt::format("[{}] {}", u, r);
  }
  case ParamKind::Integer: return fmt::format("[int] {:g}..{:g}", s.lo, s.hi);
  case ParamKind::Choice: {
    std::string r;
    for (const auto& c : s.choices)
      r += (r.empty() ? "" : "|") + c;
    return r;
  }
  case ParamKind::Text: return "[text]";
  case ParamKind::Vec3:
    return fmt::format("[{}] x y z", s.cli_unit.empty() ? si_unit(s.dim) : s.cli_unit);
  }
  return "";
}
} // namespace

std::string ParamSet::help() const {
  std::string out;
  for (const auto& s : specs_)
    out += fmt::format("  --{:<26} {:<28} (default {})\n      {}\n", s.key, range_text(s),
                       s.default_text, s.doc);
  return out;
}

std::string ParamSet::markdown() const {
  std::string out = "| key | unit / range | default | meaning |\n|---|---|---|---|\n";
  for (const auto& s : specs_) {
    std::string range; // a choice's "a|b" would split the table's cell
    for (const char c : range_text(s))
      range += c == '|' ? std::string("\\|") : std::string(1, c);
    out += fmt::format("| `{}` | {} | `{}` | {} |\n", s.key, range, s.default_text, s.doc);
  }
  return out;
}

} // namespace interlock
