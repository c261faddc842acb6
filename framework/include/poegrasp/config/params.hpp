// Declared, validated parameters (docs/config.md). A component (or any core option set, e.g. a
// preset file) declares its parameters as data in a ParamSchema: name, type, default or required,
// valid range or allowed values, unit and doc. Raw YAML is checked against the schema once; the
// resulting Params only ever hands out validated values of the declared type, and remembers where
// each value came from (file:line and key path) so that later semantic errors can point at it.
// Usable without any plugin: see parseParams / loadParamsFile.
#pragma once
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "poegrasp/core/component.hpp"

namespace poegrasp {

enum class ParamType { Bool, Int, Double, String, Path, Ref, DoubleList, IntList, StringList, RefList };

/// "bool", "int", "double", "string", "path", "ref", "double list", ...
const char* toString(ParamType t);

/// A validated value. Path: the resolved path (absolute, or "" for unset). Ref / ref list: component
/// names without the '@' ("" for an unset optional ref).
using ParamValue = std::variant<bool, std::int64_t, double, std::string, std::vector<double>,
                                std::vector<std::int64_t>, std::vector<std::string>>;

/// One declared parameter. The fluent setters return *this; a reference returned by
/// ParamSchema::add* is valid until the next add.
struct ParamSpec {
  std::string name;
  ParamType type = ParamType::Double;
  bool required = false;
  ParamValue default_value;           ///< meaningful when !required
  std::optional<double> min, max;     ///< inclusive, numbers (each element of a list)
  std::vector<std::string> allowed;   ///< strings / string lists; empty: any
  std::optional<ComponentKind> ref_kind;  ///< refs: the kind the referenced component must have
  std::string unit;                   ///< "m", "rad", ... (shown in errors and docs)
  std::string doc;                    ///< one line

  ParamSpec& range(double lo, double hi) { min = lo; max = hi; return *this; }
  ParamSpec& atLeast(double lo) { min = lo; return *this; }
  ParamSpec& atMost(double hi) { max = hi; return *this; }
  ParamSpec& oneOf(std::vector<std::string> values) { allowed = std::move(values); return *this; }
  ParamSpec& kind(ComponentKind k) { ref_kind = k; return *this; }
  ParamSpec& withUnit(std::string u) { unit = std::move(u); return *this; }
  ParamSpec& withDoc(std::string d) { doc = std::move(d); return *this; }
};

/// The parameters a component accepts. add*(name) without a default declares a required parameter.
/// Defaults are checked against the range when the schema is used (a bad default is an
/// InternalError: the schema's author got it wrong, not the user).
class ParamSchema {
 public:
  ParamSpec& addBool(const std::string& name, bool def);
  ParamSpec& addInt(const std::string& name);
  ParamSpec& addInt(const std::string& name, std::int64_t def);
  ParamSpec& addDouble(const std::string& name);
  ParamSpec& addDouble(const std::string& name, double def);
  ParamSpec& addString(const std::string& name);
  ParamSpec& addString(const std::string& name, const std::string& def);
  ParamSpec& addPath(const std::string& name);
  ParamSpec& addPath(const std::string& name, const std::string& def);  ///< "" : optional, unset
  /// A reference "@name" to another component; required. `kind`: the kind it must have.
  ParamSpec& addRef(const std::string& name, std::optional<ComponentKind> kind = std::nullopt);
  /// An optional reference: unset ("") unless given.
  ParamSpec& addOptionalRef(const std::string& name, std::optional<ComponentKind> kind = std::nullopt);
  ParamSpec& addDoubleList(const std::string& name, std::vector<double> def);
  ParamSpec& addIntList(const std::string& name, std::vector<std::int64_t> def);
  ParamSpec& addStringList(const std::string& name, std::vector<std::string> def);
  /// A list of references; every element must have `kind` if given. Default: empty.
  ParamSpec& addRefList(const std::string& name, std::optional<ComponentKind> kind = std::nullopt,
                        std::vector<std::string> def = {});

  const std::vector<ParamSpec>& specs() const { return specs_; }
  const ParamSpec* find(const std::string& name) const;  ///< nullptr if not declared
  std::vector<std::string> names() const;

 private:
  ParamSpec& add(const std::string& name, ParamType type, bool required, ParamValue def);
  std::vector<ParamSpec> specs_;
};

/// Where a value came from. line is 1-based; 0 when unknown.
struct ParamOrigin {
  std::string file;
  int line = 0;
};

/// Validated parameters of one component. Getters take a declared name of the matching type; asking
/// for an undeclared name or the wrong type is a bug in the caller (InternalError). Copyable, cheap
/// to read, immutable: safe to share between threads.
class Params {
 public:
  Params() = default;

  bool getBool(const std::string& key) const;
  std::int64_t getInt(const std::string& key) const;
  double getDouble(const std::string& key) const;
  const std::string& getString(const std::string& key) const;
  const std::string& getPath(const std::string& key) const;  ///< resolved; "" if unset
  const std::string& getRef(const std::string& key) const;   ///< component name; "" if unset
  const std::vector<double>& getDoubleList(const std::string& key) const;
  const std::vector<std::int64_t>& getIntList(const std::string& key) const;
  const std::vector<std::string>& getStringList(const std::string& key) const;
  const std::vector<std::string>& getRefList(const std::string& key) const;

  bool declared(const std::string& key) const;
  /// True if the value was written in the file or an override, false if it is the default.
  bool isExplicit(const std::string& key) const;
  const ParamValue& value(const std::string& key) const;

  /// "file:line: components.<name>.params.<key>" (the line of the value, or of the component when
  /// the value is a default). For semantic errors found after validation.
  std::string where(const std::string& key) const;
  /// Throws ConfigError at where(key) with `why` (and the component's class, if any).
  [[noreturn]] void fail(const std::string& key, const std::string& why) const;

  const ParamSchema& schema() const { return schema_; }
  const std::string& componentName() const { return component_; }  ///< "" outside a graph
  const std::string& className() const { return class_; }          ///< "" outside a graph
  const ParamOrigin& origin() const { return origin_; }            ///< of the component / document
  const std::string& keyPrefix() const { return key_prefix_; }     ///< "components.<name>.params"

  /// The parameters as a YAML block mapping (every declared parameter, defaults filled in; refs as
  /// "@name"), indented by `indent` spaces. Loads back to equal Params.
  std::string toYaml(int indent = 0) const;

  bool operator==(const Params& other) const;  ///< same values (origins ignored)

 private:
  friend class ParamsBuilder;
  struct Entry {
    ParamValue value;
    ParamOrigin origin;
    bool is_explicit = false;
  };
  const Entry& entry(const std::string& key, ParamType expected) const;
  ParamSchema schema_;
  std::map<std::string, Entry> entries_;
  std::string component_, class_, key_prefix_;
  ParamOrigin origin_;
};

/// Validates a YAML mapping of parameters (a whole document) against `schema`, without any plugin.
/// `source` names the text in errors; relative paths resolve against `base_dir` ("" : current
/// directory). `overrides` are "key=value" strings applied on top (value in YAML flow syntax).
/// `key_prefix` is prepended to key paths in errors ("preset" -> "preset.sigma_p"). ConfigError.
Params parseParams(const ParamSchema& schema, const std::string& yaml_text, const std::string& source,
                   const std::vector<std::string>& overrides = {}, const std::string& base_dir = "",
                   const std::string& key_prefix = "");

/// Same, from a file; relative paths resolve against the file's directory.
Params loadParamsFile(const ParamSchema& schema, const std::string& path,
                      const std::vector<std::string>& overrides = {}, const std::string& key_prefix = "");

/// Every parameter at its default; ConfigError naming the first required one if there is any.
Params defaultParams(const ParamSchema& schema, const std::string& source = "<defaults>");

/// The known name closest to `name` if it is close enough to be a likely typo, else "".
std::string closestName(const std::string& name, const std::vector<std::string>& known);

}  // namespace poegrasp
