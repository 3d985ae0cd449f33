#pragma once
// Parameters declared once — key, kind, default, unit, range, doc — in the spirit of deal.II's
// ParameterHandler. The same table validates command lines and TOML files, writes --help and the
// Markdown reference in docs/, and records the full parameter set in every output file.
#include "interlock/core/units.hpp"

#include <array>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace interlock {

// The open end of a key's range (ParamSet::real's lo and hi).
inline constexpr double kInf = std::numeric_limits<double>::infinity();

enum class ParamKind { Real, Integer, Choice, Text, Vec3 };

struct ParamSpec {
  std::string key;
  ParamKind kind = ParamKind::Real;
  Dim dim = Dim::None;
  std::string cli_unit; // unit of a bare number on the command line / in TOML ("mm"); empty = SI
  double lo = -kInf;
  double hi = kInf;
  bool lo_open = false; // lo itself excluded (strictly positive sizes)
  std::vector<std::string> choices;
  std::string doc;
  std::string default_text;
};

class ParamSet {
public:
  // Declarations. `def` is text as a user would write it ("65", "4e4 MPa").
  void real(const std::string& key, const std::string& def, Dim dim, const std::string& cli_unit,
            double lo, double hi, bool lo_open, const std::string& doc);
  void integer(const std::string& key, long def, long lo, long hi, const std::string& doc);
  void choice(const std::string& key, const std::string& def, std::vector<std::string> choices,
              const std::string& doc);
  void text(const std::string& key, const std::string& def, const std::string& doc);
  // Three numbers "x y z" (or a TOML array) with an optional unit after them: "0 0 -9.81".
  void vec3(const std::string& key, const std::string& def, Dim dim, const std::string& cli_unit,
            const std::string& doc);

  // Setting values; `source` names where the value came from (a file, "command line").
  void set(const std::string& key, const std::string& value, const std::string& source);
  void set_toml_file(const std::string& path);
  void set_toml_text(const std::string& text, const std::string& source);
  bool has(const std::string& key) const { return index_.count(key) != 0; }
  bool is_set(const std::string& key) const; // set explicitly (not a default)

  double get_real(const std::string& key) const;
  long get_int(const std::string& key) const;
  const std::string& get_text(const std::string& key) const;
  std::array<double, 3> get_vec3(const std::string& key) const;

  const std::vector<ParamSpec>& specs() const { return specs_; }
  std::string value_text(const std::string& key) const; // as the user gave it, or the default

  std::string to_toml() const;  // every key with its value in SI, TOML syntax (provenance)
  std::string help() const;     // aligned table for --help
  std::string markdown() const; // for docs/

private:
  struct Value {
    double number = 0.0;
    std::array<double, 3> v3{};
    std::string text;
    std::string given;
    bool explicit_set = false;
  };
  void add(ParamSpec s);
  const ParamSpec& spec(const std::string& key) const;
  void assign(const ParamSpec& s, Value& v, const std::string& text, const std::string& source);
  std::vector<ParamSpec> specs_;
  std::vector<Value> values_;
  std::map<std::string, size_t> index_;
};

} // namespace interlock
