#include "poegrasp/config/params.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "params_builder.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/core/io.hpp"

namespace poegrasp {

const char* toString(ParamType t) {
  switch (t) {
    case ParamType::Bool: return "bool";
    case ParamType::Int: return "int";
    case ParamType::Double: return "double";
    case ParamType::String: return "string";
    case ParamType::Path: return "path";
    case ParamType::Ref: return "ref";
    case ParamType::DoubleList: return "double list";
    case ParamType::IntList: return "int list";
    case ParamType::StringList: return "string list";
    case ParamType::RefList: return "ref list";
  }
  return "unknown";
}

// ---------------------------------------------------------------------------------------------
// ParamSchema

ParamSpec& ParamSchema::add(const std::string& name, ParamType type, bool required, ParamValue def) {
  if (name.empty()) throw InternalError("ParamSchema: empty parameter name");
  if (find(name)) throw InternalError("ParamSchema: parameter '" + name + "' declared twice");
  ParamSpec s;
  s.name = name;
  s.type = type;
  s.required = required;
  s.default_value = std::move(def);
  specs_.push_back(std::move(s));
  return specs_.back();
}
ParamSpec& ParamSchema::addBool(const std::string& n, bool d) { return add(n, ParamType::Bool, false, d); }
ParamSpec& ParamSchema::addInt(const std::string& n) { return add(n, ParamType::Int, true, std::int64_t{0}); }
ParamSpec& ParamSchema::addInt(const std::string& n, std::int64_t d) { return add(n, ParamType::Int, false, d); }
ParamSpec& ParamSchema::addDouble(const std::string& n) { return add(n, ParamType::Double, true, 0.0); }
ParamSpec& ParamSchema::addDouble(const std::string& n, double d) { return add(n, ParamType::Double, false, d); }
ParamSpec& ParamSchema::addString(const std::string& n) { return add(n, ParamType::String, true, std::string()); }
ParamSpec& ParamSchema::addString(const std::string& n, const std::string& d) {
  return add(n, ParamType::String, false, d);
}
ParamSpec& ParamSchema::addPath(const std::string& n) { return add(n, ParamType::Path, true, std::string()); }
ParamSpec& ParamSchema::addPath(const std::string& n, const std::string& d) { return add(n, ParamType::Path, false, d); }
ParamSpec& ParamSchema::addRef(const std::string& n, std::optional<ComponentKind> k) {
  auto& s = add(n, ParamType::Ref, true, std::string());
  s.ref_kind = k;
  return s;
}
ParamSpec& ParamSchema::addOptionalRef(const std::string& n, std::optional<ComponentKind> k) {
  auto& s = add(n, ParamType::Ref, false, std::string());
  s.ref_kind = k;
  return s;
}
ParamSpec& ParamSchema::addDoubleList(const std::string& n, std::vector<double> d) {
  return add(n, ParamType::DoubleList, false, std::move(d));
}
ParamSpec& ParamSchema::addIntList(const std::string& n, std::vector<std::int64_t> d) {
  return add(n, ParamType::IntList, false, std::move(d));
}
ParamSpec& ParamSchema::addStringList(const std::string& n, std::vector<std::string> d) {
  return add(n, ParamType::StringList, false, std::move(d));
}
ParamSpec& ParamSchema::addRefList(const std::string& n, std::optional<ComponentKind> k, std::vector<std::string> d) {
  auto& s = add(n, ParamType::RefList, false, std::move(d));
  s.ref_kind = k;
  return s;
}
const ParamSpec* ParamSchema::find(const std::string& name) const {
  for (auto& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}
std::vector<std::string> ParamSchema::names() const {
  std::vector<std::string> out;
  for (auto& s : specs_) out.push_back(s.name);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Helpers

std::string joinKey(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : key.empty() ? prefix : prefix + "." + key;
}

int lineOf(const YAML::Node& n) {
  if (!n.IsDefined()) return 0;
  const auto m = n.Mark();
  return m.line < 0 ? 0 : m.line + 1;
}

static std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) == std::tolower(static_cast<unsigned char>(b[j - 1]));
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (same ? 0 : 1)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string closestName(const std::string& name, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_d = std::string::npos;
  for (auto& k : known) {
    const std::size_t d = editDistance(name, k);
    if (d < best_d) best_d = d, best = k;
  }
  // A typo is a few edits, and fewer than the word is long (else every short name "matches").
  const std::size_t limit = std::max<std::size_t>(1, std::min<std::size_t>(3, name.size() / 3 + 1));
  return (best_d <= limit && best_d < name.size()) ? best : std::string();
}

static std::string joinList(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s.empty() ? "(none)" : s;
}

std::string withArticle(ComponentKind k) {
  const std::string s = toString(k);
  return (s[0] == 'e' || s[0] == 'o' ? "an " : "a ") + s;
}
std::string withArticle(ParamType t) {
  const std::string s = toString(t);
  return (s[0] == 'i' ? "an " : "a ") + s;
}

std::string unknownKeyMessage(const std::string& what, const std::string& key, const std::vector<std::string>& known,
                              const std::string& context) {
  std::string msg = "unknown " + what + " '" + key + "'" + (context.empty() ? "" : " " + context);
  const std::string near = closestName(key, known);
  if (!near.empty()) return msg + "; did you mean '" + near + "'?";
  return msg + "; known: " + joinList(known);
}

YAML::Node loadYaml(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    const int line = e.mark.line < 0 ? 0 : e.mark.line + 1;
    std::string hint;
    // '@' cannot start a plain YAML scalar: the usual cause is an unquoted reference.
    std::istringstream in(text);
    std::string l;
    for (int i = 1; std::getline(in, l); ++i)
      if (i == line && l.find(": @") != std::string::npos) hint = " (a reference must be quoted: \"@name\")";
    throw ConfigError(source, line, "(document)", "YAML syntax error: " + e.msg + hint);
  }
}

std::vector<MapEntry> mappingEntries(const YAML::Node& map, const std::string& source, const std::string& key_path) {
  std::vector<MapEntry> out;
  if (!map.IsMap()) throw ConfigError(source, lineOf(map), key_path.empty() ? "(document)" : key_path, "expected a mapping");
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!it->first.IsScalar())
      throw ConfigError(source, lineOf(it->first), key_path.empty() ? "(document)" : key_path, "a key must be a plain name (not null, a list or a mapping)");
    const std::string k = it->first.Scalar();
    for (auto& e : out)
      if (e.key == k)
        throw ConfigError(source, lineOf(it->first), joinKey(key_path, k),
                          "duplicate key (first at line " + std::to_string(e.line) + ")");
    out.push_back(MapEntry{k, it->second, lineOf(it->first)});
  }
  return out;
}

YAML::Node parseOverrideValue(const std::string& text, const ParamOrigin& origin, const std::string& key_path) {
  // '@' cannot start a plain YAML scalar; accept an unquoted reference on the command line.
  if (!text.empty() && text[0] == '@') {
    YAML::Node n(text);
    n.SetTag("!");
    return n;
  }
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin.file, origin.line, key_path, "cannot parse value '" + text + "': " + e.msg);
  }
}

static std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default: out += c;
    }
  }
  return out + "\"";
}

static std::string formatDouble(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest form that reads back exactly
  std::string s(buf, r.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

static std::string formatNumber(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// ---------------------------------------------------------------------------------------------
// Params

const Params::Entry& Params::entry(const std::string& key, ParamType expected) const {
  const ParamSpec* s = schema_.find(key);
  const std::string who = class_.empty() ? std::string("this parameter set") : "class '" + class_ + "'";
  if (!s) throw InternalError("Params: '" + key + "' is not declared by " + who);
  if (s->type != expected)
    throw InternalError("Params: '" + key + "' of " + who + " is " + withArticle(s->type) + ", read as " +
                        withArticle(expected));
  return entries_.at(key);
}

bool Params::getBool(const std::string& k) const { return std::get<bool>(entry(k, ParamType::Bool).value); }
std::int64_t Params::getInt(const std::string& k) const { return std::get<std::int64_t>(entry(k, ParamType::Int).value); }
double Params::getDouble(const std::string& k) const { return std::get<double>(entry(k, ParamType::Double).value); }
const std::string& Params::getString(const std::string& k) const {
  return std::get<std::string>(entry(k, ParamType::String).value);
}
const std::string& Params::getPath(const std::string& k) const {
  return std::get<std::string>(entry(k, ParamType::Path).value);
}
const std::string& Params::getRef(const std::string& k) const {
  return std::get<std::string>(entry(k, ParamType::Ref).value);
}
const std::vector<double>& Params::getDoubleList(const std::string& k) const {
  return std::get<std::vector<double>>(entry(k, ParamType::DoubleList).value);
}
const std::vector<std::int64_t>& Params::getIntList(const std::string& k) const {
  return std::get<std::vector<std::int64_t>>(entry(k, ParamType::IntList).value);
}
const std::vector<std::string>& Params::getStringList(const std::string& k) const {
  return std::get<std::vector<std::string>>(entry(k, ParamType::StringList).value);
}
const std::vector<std::string>& Params::getRefList(const std::string& k) const {
  return std::get<std::vector<std::string>>(entry(k, ParamType::RefList).value);
}

bool Params::declared(const std::string& key) const { return entries_.count(key) > 0; }
bool Params::isExplicit(const std::string& key) const {
  auto it = entries_.find(key);
  return it != entries_.end() && it->second.is_explicit;
}
const ParamValue& Params::value(const std::string& key) const {
  auto it = entries_.find(key);
  if (it == entries_.end()) throw InternalError("Params: '" + key + "' is not declared");
  return it->second.value;
}

std::string Params::where(const std::string& key) const {
  auto it = entries_.find(key);
  const ParamOrigin& o = it != entries_.end() ? it->second.origin : origin_;
  return o.file + ":" + std::to_string(o.line) + ": " + joinKey(key_prefix_, key);
}

void Params::fail(const std::string& key, const std::string& why) const {
  auto it = entries_.find(key);
  const ParamOrigin& o = it != entries_.end() ? it->second.origin : origin_;
  throw ConfigError(o.file, o.line, joinKey(key_prefix_, key), class_.empty() ? why : "class '" + class_ + "': " + why);
}

std::string Params::toYaml(int indent) const {
  std::ostringstream out;
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  for (auto& s : schema_.specs()) {
    const ParamValue& v = entries_.at(s.name).value;
    out << pad << s.name << ": ";
    switch (s.type) {
      case ParamType::Bool: out << (std::get<bool>(v) ? "true" : "false"); break;
      case ParamType::Int: out << std::get<std::int64_t>(v); break;
      case ParamType::Double: out << formatDouble(std::get<double>(v)); break;
      case ParamType::String:
      case ParamType::Path: out << quote(std::get<std::string>(v)); break;
      case ParamType::Ref: {
        const auto& r = std::get<std::string>(v);
        out << (r.empty() ? std::string("\"\"") : quote("@" + r));
        break;
      }
      case ParamType::DoubleList: {
        out << "[";
        const auto& l = std::get<std::vector<double>>(v);
        for (std::size_t i = 0; i < l.size(); ++i) out << (i ? ", " : "") << formatDouble(l[i]);
        out << "]";
        break;
      }
      case ParamType::IntList: {
        out << "[";
        const auto& l = std::get<std::vector<std::int64_t>>(v);
        for (std::size_t i = 0; i < l.size(); ++i) out << (i ? ", " : "") << l[i];
        out << "]";
        break;
      }
      case ParamType::StringList:
      case ParamType::RefList: {
        out << "[";
        const auto& l = std::get<std::vector<std::string>>(v);
        for (std::size_t i = 0; i < l.size(); ++i)
          out << (i ? ", " : "") << quote(s.type == ParamType::RefList ? "@" + l[i] : l[i]);
        out << "]";
        break;
      }
    }
    if (!s.unit.empty()) out << "  # " << s.unit;
    out << "\n";
  }
  return out.str();
}

bool Params::operator==(const Params& other) const {
  if (entries_.size() != other.entries_.size()) return false;
  for (auto& [k, e] : entries_) {
    auto it = other.entries_.find(k);
    if (it == other.entries_.end() || !(it->second.value == e.value)) return false;
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// Validation

namespace {

struct Checker {
  const ParamSpec& spec;
  const std::string& file;
  int line;
  std::string key_path;
  const std::string& base_dir;

  [[noreturn]] void fail(const std::string& why) const { throw ConfigError(file, line, key_path, why); }

  std::string show(const YAML::Node& n) const {
    if (n.IsScalar()) return "'" + n.Scalar() + "'";
    if (n.IsSequence()) return "a list";
    if (n.IsMap()) return "a mapping";
    return "nothing";
  }
  [[noreturn]] void wrongType(const YAML::Node& n) const {
    std::string expected = withArticle(spec.type);
    if (spec.type == ParamType::Ref) expected = "a reference \"@name\"";
    if (spec.type == ParamType::RefList) expected = "a list of references [\"@a\", \"@b\"]";
    if (spec.type == ParamType::DoubleList || spec.type == ParamType::IntList || spec.type == ParamType::StringList)
      expected += " (e.g. [1, 2])";
    fail("expected " + expected + ", got " + show(n));
  }
  static bool plain(const YAML::Node& n) { return n.IsScalar() && n.Tag() == "?"; }

  std::string unitSuffix() const { return spec.unit.empty() ? "" : " " + spec.unit; }

  void checkRange(double v) const {
    const bool lo = spec.min && v < *spec.min, hi = spec.max && v > *spec.max;
    if (!lo && !hi) return;
    std::string r;
    if (spec.min && spec.max) r = "out of range [" + formatNumber(*spec.min) + ", " + formatNumber(*spec.max) + "]";
    else if (spec.min) r = "below the minimum " + formatNumber(*spec.min);
    else r = "above the maximum " + formatNumber(*spec.max);
    fail("value " + formatNumber(v) + " is " + r + unitSuffix());
  }
  void checkAllowed(const std::string& s) const {
    if (spec.allowed.empty() || std::find(spec.allowed.begin(), spec.allowed.end(), s) != spec.allowed.end()) return;
    std::string msg = "'" + s + "' is not one of: " + joinList(spec.allowed);
    const std::string near = closestName(s, spec.allowed);
    if (!near.empty()) msg += "; did you mean '" + near + "'?";
    fail(msg);
  }

  bool toBool(const YAML::Node& n) const {
    if (plain(n)) {
      const std::string& s = n.Scalar();
      if (s == "true" || s == "True" || s == "TRUE") return true;
      if (s == "false" || s == "False" || s == "FALSE") return false;
    }
    fail("expected a bool (true or false), got " + show(n));
  }
  std::int64_t toInt(const YAML::Node& n) const {
    if (plain(n)) {
      std::string s = n.Scalar();
      if (!s.empty() && s[0] == '+') s.erase(0, 1);
      std::int64_t v = 0;
      auto r = std::from_chars(s.data(), s.data() + s.size(), v);
      if (r.ec == std::errc() && r.ptr == s.data() + s.size() && !s.empty()) {
        checkRange(static_cast<double>(v));
        return v;
      }
    }
    fail("expected an int, got " + show(n));
  }
  double toDouble(const YAML::Node& n) const {
    if (plain(n)) {
      std::string s = n.Scalar();
      if (!s.empty() && s[0] == '+') s.erase(0, 1);
      double v = 0;
      auto r = std::from_chars(s.data(), s.data() + s.size(), v);
      if (r.ec == std::errc() && r.ptr == s.data() + s.size() && !s.empty()) {
        if (!std::isfinite(v)) fail("expected a finite number, got " + show(n));
        checkRange(v);
        return v;
      }
    }
    fail("expected a double, got " + show(n));
  }
  std::string toStr(const YAML::Node& n) const {
    if (!n.IsScalar()) fail("expected " + withArticle(spec.type) + ", got " + show(n));
    checkAllowed(n.Scalar());
    return n.Scalar();
  }
  std::string toPath(const YAML::Node& n) const {
    if (!n.IsScalar()) wrongType(n);
    return resolvePath(n.Scalar(), base_dir);
  }
  std::string toRef(const YAML::Node& n) const {
    if (n.IsScalar()) {
      const std::string& s = n.Scalar();
      if (s.empty()) {
        if (!spec.required) return "";
        fail("this reference is required");
      }
      if (s.size() >= 2 && s[0] == '@') return s.substr(1);
    }
    wrongType(n);
  }

  template <class F>
  auto toList(const YAML::Node& n, F&& f) const {
    using T = std::decay_t<decltype((std::declval<const Checker&>().*f)(n))>;
    std::vector<T> out;
    if (!n.IsSequence()) wrongType(n);
    for (std::size_t i = 0; i < n.size(); ++i) {
      Checker c{spec, file, lineOf(n[i]) ? lineOf(n[i]) : line, key_path + "[" + std::to_string(i) + "]", base_dir};
      if (!n[i].IsScalar()) c.fail("expected a scalar list element, got " + c.show(n[i]));
      out.push_back((c.*f)(n[i]));
    }
    return out;
  }

  ParamValue convert(const YAML::Node& n) const {
    if (!n.IsDefined() || n.IsNull()) fail("has no value (expected " + withArticle(spec.type) + ")");
    switch (spec.type) {
      case ParamType::Bool: return toBool(n);
      case ParamType::Int: return toInt(n);
      case ParamType::Double: return toDouble(n);
      case ParamType::String: return toStr(n);
      case ParamType::Path: return toPath(n);
      case ParamType::Ref: return toRef(n);
      case ParamType::DoubleList: return toList(n, &Checker::toDouble);
      case ParamType::IntList: return toList(n, &Checker::toInt);
      case ParamType::StringList: return toList(n, &Checker::toStr);
      case ParamType::RefList: return toList(n, &Checker::toRef);
    }
    fail("unsupported type");
  }

  static std::string resolvePath(const std::string& p, const std::string& base) {
    if (p.empty()) return p;
    namespace fs = std::filesystem;
    fs::path path(p);
    if (path.is_relative()) path = fs::path(base.empty() ? "." : base) / path;
    return fs::absolute(path).lexically_normal().string();
  }
};

}  // namespace

static void checkDefault(const ParamSpec& s, const std::string& class_name) {
  // A default outside its own range is the schema author's bug, caught on first use.
  auto bad = [&](const std::string& why) {
    throw InternalError("ParamSchema" + (class_name.empty() ? std::string() : " of '" + class_name + "'") +
                        ": default of '" + s.name + "' " + why);
  };
  auto num = [&](double v) {
    if ((s.min && v < *s.min) || (s.max && v > *s.max)) bad("is out of its range");
  };
  auto str = [&](const std::string& v) {
    if (!s.allowed.empty() && std::find(s.allowed.begin(), s.allowed.end(), v) == s.allowed.end())
      bad("'" + v + "' is not an allowed value");
  };
  switch (s.type) {
    case ParamType::Int: num(static_cast<double>(std::get<std::int64_t>(s.default_value))); break;
    case ParamType::Double: num(std::get<double>(s.default_value)); break;
    case ParamType::String: str(std::get<std::string>(s.default_value)); break;
    case ParamType::DoubleList: for (double v : std::get<std::vector<double>>(s.default_value)) num(v); break;
    case ParamType::IntList:
      for (auto v : std::get<std::vector<std::int64_t>>(s.default_value)) num(static_cast<double>(v));
      break;
    case ParamType::StringList: for (auto& v : std::get<std::vector<std::string>>(s.default_value)) str(v); break;
    default: break;
  }
}

Params ParamsBuilder::build(const ParamSchema& schema, const RawParams& raw, const std::string& component,
                            const std::string& class_name, const std::string& key_prefix, const ParamOrigin& origin,
                            const std::string& base_dir) {
  Params p;
  p.schema_ = schema;
  p.component_ = component;
  p.class_ = class_name;
  p.key_prefix_ = key_prefix;
  p.origin_ = origin;
  const std::vector<std::string> known = schema.names();
  for (auto& [key, rv] : raw) {
    const ParamSpec* spec = schema.find(key);
    const std::string kp = joinKey(key_prefix, key);
    if (!spec) {
      const std::string ctx = class_name.empty() ? "" : "of class '" + class_name + "'";
      throw ConfigError(rv.origin.file, rv.origin.line, kp, unknownKeyMessage("parameter", key, known, ctx));
    }
    Checker c{*spec, rv.origin.file, rv.origin.line, kp, base_dir};
    p.entries_[key] = Params::Entry{c.convert(rv.node), rv.origin, true};
  }
  for (auto& s : schema.specs()) {
    if (p.entries_.count(s.name)) continue;
    if (s.required)
      throw ConfigError(origin.file, origin.line, joinKey(key_prefix, s.name),
                        "missing required parameter (" + withArticle(s.type) +
                            (s.doc.empty() ? std::string() : ": " + s.doc) + ")");
    checkDefault(s, class_name);
    ParamValue v = s.default_value;
    if (s.type == ParamType::Path) v = Checker::resolvePath(std::get<std::string>(v), base_dir);
    p.entries_[s.name] = Params::Entry{std::move(v), origin, false};
  }
  return p;
}

// ---------------------------------------------------------------------------------------------
// Schema-only entry points

static void applyParamOverrides(RawParams& raw, const std::vector<std::string>& overrides, const std::string& key_prefix) {
  for (std::size_t i = 0; i < overrides.size(); ++i) {
    const std::string& o = overrides[i];
    const ParamOrigin origin{"override '" + o + "'", static_cast<int>(i + 1)};
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ConfigError(origin.file, origin.line, key_prefix.empty() ? "(override)" : key_prefix,
                        "expected key=value");
    const std::string key = o.substr(0, eq);
    YAML::Node node = parseOverrideValue(o.substr(eq + 1), origin, joinKey(key_prefix, key));
    bool replaced = false;
    for (auto& [k, rv] : raw)
      if (k == key) rv = RawValue{node, origin}, replaced = true;
    if (!replaced) raw.emplace_back(key, RawValue{node, origin});
  }
}

Params parseParams(const ParamSchema& schema, const std::string& yaml_text, const std::string& source,
                   const std::vector<std::string>& overrides, const std::string& base_dir, const std::string& key_prefix) {
  const YAML::Node doc = loadYaml(yaml_text, source);
  RawParams raw;
  if (doc.IsDefined() && !doc.IsNull())
    for (auto& e : mappingEntries(doc, source, key_prefix)) raw.emplace_back(e.key, RawValue{e.node, {source, e.line}});
  applyParamOverrides(raw, overrides, key_prefix);
  return ParamsBuilder::build(schema, raw, "", "", key_prefix, ParamOrigin{source, 1}, base_dir);
}

Params loadParamsFile(const ParamSchema& schema, const std::string& path, const std::vector<std::string>& overrides,
                      const std::string& key_prefix) {
  const std::string text = readFile(path);
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return parseParams(schema, text, path, overrides, dir, key_prefix);
}

Params defaultParams(const ParamSchema& schema, const std::string& source) {
  return ParamsBuilder::build(schema, {}, "", "", "", ParamOrigin{source, 0}, "");
}

}  // namespace poegrasp
