// Internal: validation of raw YAML values against a ParamSchema (shared by parseParams and the
// component graph). Not installed; yaml-cpp stays out of the public headers.
#pragma once
#include <yaml-cpp/yaml.h>

#include <string>
#include <utility>
#include <vector>

#include "poegrasp/config/params.hpp"

namespace poegrasp {

struct RawValue {
  YAML::Node node;
  ParamOrigin origin;
};
using RawParams = std::vector<std::pair<std::string, RawValue>>;  // in file order

/// "a.b" + "c" -> "a.b.c"; "" + "c" -> "c".
std::string joinKey(const std::string& prefix, const std::string& key);

/// Parses an override's value text as YAML flow ("0.1", "[1, 2]", "@hand" or "\"@hand\"").
YAML::Node parseOverrideValue(const std::string& text, const ParamOrigin& origin, const std::string& key_path);

/// Loads YAML text; a syntax error becomes a ConfigError with the line (and a hint for an unquoted
/// reference).
YAML::Node loadYaml(const std::string& text, const std::string& source);

/// Iterates a mapping, rejecting duplicate and non-scalar keys (yaml-cpp keeps duplicates silently).
/// `line` is the key's line: the line a user looks at for "key: value" (yaml-cpp marks a block or
/// null value at the next token).
struct MapEntry {
  std::string key;
  YAML::Node node;
  int line;
};
std::vector<MapEntry> mappingEntries(const YAML::Node& map, const std::string& source, const std::string& key_path);

int lineOf(const YAML::Node& n);  ///< 1-based, 0 if unknown

/// "unknown X 'k'; did you mean 'y'?" or "...; known: a, b, c".
std::string unknownKeyMessage(const std::string& what, const std::string& key, const std::vector<std::string>& known,
                              const std::string& context = "");

/// "an expert", "a hand"; "an int", "a double" (for messages).
std::string withArticle(ComponentKind k);
std::string withArticle(ParamType t);

class ParamsBuilder {
 public:
  /// Validates every raw value (unknown keys, types, ranges), fills in defaults, rejects missing
  /// required params. Relative paths resolve against base_dir.
  static Params build(const ParamSchema& schema, const RawParams& raw, const std::string& component,
                      const std::string& class_name, const std::string& key_prefix, const ParamOrigin& origin,
                      const std::string& base_dir);
};

}  // namespace poegrasp
