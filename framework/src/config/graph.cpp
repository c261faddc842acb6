#include "poegrasp/config/graph.hpp"

#include <boost/core/demangle.hpp>
#include <algorithm>
#include <filesystem>
#include <functional>
#include <sstream>

#include "params_builder.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/core/io.hpp"

namespace poegrasp {

namespace {
constexpr int kFormatVersion = 1;

bool isIdentifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

struct RawComponent {
  std::string name, cls;
  int line = 0, class_line = 0;
  RawParams params;
};
}  // namespace

struct ComponentGraph::Impl {
  struct Node {
    std::string name, cls;
    ComponentKind kind = ComponentKind::Expert;
    Params params;
  };
  PluginHost host;
  std::string source;
  std::vector<Node> nodes;
  std::map<std::string, std::size_t> index;

  explicit Impl(const PluginHost& h) : host(h) {}
  const Node& node(const std::string& name) const {
    auto it = index.find(name);
    if (it == index.end()) {
      std::vector<std::string> known;
      for (auto& n : nodes) known.push_back(n.name);
      throw InputError(source + ": " + unknownKeyMessage("component", name, known));
    }
    return nodes[it->second];
  }
};

// ---------------------------------------------------------------------------------------------
// Loading

static std::vector<RawComponent> parseStructure(const YAML::Node& doc, const std::string& src) {
  if (!doc.IsDefined() || doc.IsNull())
    throw ConfigError(src, 1, "(document)", "empty config (expected 'poegrasp_config: 1' and 'components')");
  bool have_version = false, have_components = false;
  std::vector<RawComponent> out;
  for (auto& top : mappingEntries(doc, src, "")) {
    const std::string& key = top.key;
    const YAML::Node& value = top.node;
    if (key == "poegrasp_config") {
      have_version = true;
      int v = -1;
      if (value.IsScalar() && value.Tag() == "?") {
        try {
          v = value.as<int>();
        } catch (const YAML::Exception&) {
        }
      }
      if (v != kFormatVersion)
        throw ConfigError(src, top.line, key,
                          "unsupported format version " + (value.IsScalar() ? "'" + value.Scalar() + "'" : std::string("(not a number)")) +
                              " (this build reads " + std::to_string(kFormatVersion) + ")");
    } else if (key == "components") {
      have_components = true;
      if (value.IsNull()) continue;  // "components:" with nothing: an empty graph
      for (auto& ce : mappingEntries(value, src, "components")) {
        const std::string& name = ce.key;
        const YAML::Node& comp = ce.node;
        const std::string kp = "components." + name;
        if (!isIdentifier(name))
          throw ConfigError(src, ce.line, kp, "component name must be an identifier ([A-Za-z_][A-Za-z0-9_]*)");
        RawComponent rc;
        rc.name = name;
        rc.line = ce.line;
        if (!comp.IsMap()) throw ConfigError(src, rc.line, kp, "expected a mapping with 'class' (and 'params')");
        bool have_class = false;
        for (auto& cke : mappingEntries(comp, src, kp)) {
          const std::string& ck = cke.key;
          const YAML::Node& cv = cke.node;
          if (ck == "class") {
            if (!cv.IsScalar() || cv.Scalar().empty())
              throw ConfigError(src, cke.line, kp + ".class", "expected a plugin component id");
            rc.cls = cv.Scalar();
            rc.class_line = cke.line;
            have_class = true;
          } else if (ck == "params") {
            if (cv.IsNull()) continue;
            for (auto& pe : mappingEntries(cv, src, kp + ".params"))
              rc.params.emplace_back(pe.key, RawValue{pe.node, {src, pe.line}});
          } else {
            throw ConfigError(src, cke.line, kp + "." + ck, unknownKeyMessage("component key", ck, {"class", "params"}));
          }
        }
        if (!have_class) throw ConfigError(src, rc.line, kp + ".class", "missing required key 'class' (a plugin component id)");
        out.push_back(std::move(rc));
      }
    } else {
      throw ConfigError(src, top.line, key, unknownKeyMessage("top-level key", key, {"poegrasp_config", "components"}));
    }
  }
  if (!have_version)
    throw ConfigError(src, 1, "poegrasp_config",
                      "missing required key (the format version: 'poegrasp_config: " + std::to_string(kFormatVersion) + "')");
  if (!have_components) throw ConfigError(src, 1, "components", "missing required key (the named components)");
  return out;
}

static void applyOverrides(std::vector<RawComponent>& comps, const std::vector<std::string>& overrides) {
  for (std::size_t i = 0; i < overrides.size(); ++i) {
    const std::string& o = overrides[i];
    const ParamOrigin origin{"override '" + o + "'", static_cast<int>(i + 1)};
    const auto eq = o.find('=');
    const std::string lhs = eq == std::string::npos ? o : o.substr(0, eq);
    const auto d1 = lhs.find('.');
    const auto d2 = d1 == std::string::npos ? std::string::npos : lhs.find('.', d1 + 1);
    if (eq == std::string::npos || d2 == std::string::npos || lhs.substr(d1 + 1, d2 - d1 - 1) != "params" ||
        d2 + 1 >= lhs.size())
      throw ConfigError(origin.file, origin.line, lhs.empty() ? "(override)" : lhs,
                        "expected <component>.params.<key>=<value>");
    const std::string name = lhs.substr(0, d1), key = lhs.substr(d2 + 1);
    auto it = std::find_if(comps.begin(), comps.end(), [&](const RawComponent& c) { return c.name == name; });
    if (it == comps.end()) {
      std::vector<std::string> known;
      for (auto& c : comps) known.push_back(c.name);
      throw ConfigError(origin.file, origin.line, "components." + name, unknownKeyMessage("component", name, known));
    }
    const std::string kp = "components." + name + ".params." + key;
    YAML::Node node = parseOverrideValue(o.substr(eq + 1), origin, kp);
    bool replaced = false;
    for (auto& [k, rv] : it->params)
      if (k == key) rv = RawValue{node, origin}, replaced = true;
    if (!replaced) it->params.emplace_back(key, RawValue{node, origin});
  }
}

static std::vector<std::string> refTargets(const Params& p, const ParamSpec& s) {
  if (s.type == ParamType::Ref) {
    const auto& r = p.getRef(s.name);
    return r.empty() ? std::vector<std::string>{} : std::vector<std::string>{r};
  }
  if (s.type == ParamType::RefList) return p.getRefList(s.name);
  return {};
}

static void checkReferences(const ComponentGraph::Impl& g) {
  std::vector<std::string> names;
  for (auto& n : g.nodes) names.push_back(n.name);
  for (auto& n : g.nodes) {
    for (auto& s : n.params.schema().specs()) {
      for (auto& target : refTargets(n.params, s)) {
        auto it = g.index.find(target);
        if (it == g.index.end()) {
          std::string msg = "dangling reference '@" + target + "': no component named '" + target + "'";
          const std::string near = closestName(target, names);
          msg += near.empty() ? "; components are: " + [&] {
            std::string l;
            for (std::size_t i = 0; i < names.size(); ++i) l += (i ? ", " : "") + names[i];
            return l;
          }() : "; did you mean '" + near + "'?";
          n.params.fail(s.name, msg);
        }
        const auto& t = g.nodes[it->second];
        if (s.ref_kind && t.kind != *s.ref_kind)
          n.params.fail(s.name, "'@" + target + "' is " + withArticle(t.kind) + " (class '" + t.cls + "'), expected " +
                                    withArticle(*s.ref_kind));
      }
    }
  }
  // Cycles: depth-first search in file order; the reference that closes a cycle gets the error.
  enum Color { White, Grey, Black };
  std::vector<Color> color(g.nodes.size(), White);
  std::vector<std::size_t> stack;
  std::function<void(std::size_t)> visit = [&](std::size_t i) {
    color[i] = Grey;
    stack.push_back(i);
    const auto& n = g.nodes[i];
    for (auto& s : n.params.schema().specs()) {
      for (auto& target : refTargets(n.params, s)) {
        const std::size_t j = g.index.at(target);
        if (color[j] == Grey) {
          std::string path;
          auto start = std::find(stack.begin(), stack.end(), j);
          for (auto k = start; k != stack.end(); ++k) path += g.nodes[*k].name + " -> ";
          n.params.fail(s.name, "reference cycle: " + path + target);
        }
        if (color[j] == White) visit(j);
      }
    }
    stack.pop_back();
    color[i] = Black;
  };
  for (std::size_t i = 0; i < g.nodes.size(); ++i)
    if (color[i] == White) visit(i);
}

ComponentGraph ComponentGraph::loadString(const std::string& text, const std::string& source, const PluginHost& host,
                                          const std::vector<std::string>& overrides, const std::string& base_dir) {
  auto impl = std::make_shared<Impl>(host);
  impl->source = source;
  std::vector<RawComponent> comps = parseStructure(loadYaml(text, source), source);
  applyOverrides(comps, overrides);
  std::vector<std::string> ids = host.ids();
  for (auto& rc : comps) {
    const std::string kp = "components." + rc.name;
    if (!host.has(rc.cls)) {
      std::string msg = "unknown component class '" + rc.cls + "'";
      const std::string near = closestName(rc.cls, ids);
      if (!near.empty()) msg += "; did you mean '" + near + "'?";
      std::string avail;
      for (std::size_t i = 0; i < ids.size(); ++i) avail += (i ? ", " : "") + ids[i];
      msg += " (available: " + (avail.empty() ? std::string("none; check --plugin-path") : avail) + ")";
      throw ConfigError(source, rc.class_line, kp + ".class", msg);
    }
    Impl::Node n;
    n.name = rc.name;
    n.cls = rc.cls;
    n.kind = host.info(rc.cls).kind;
    n.params = ParamsBuilder::build(host.schema(rc.cls), rc.params, rc.name, rc.cls, kp + ".params",
                                    ParamOrigin{source, rc.line}, base_dir);
    impl->index[rc.name] = impl->nodes.size();
    impl->nodes.push_back(std::move(n));
  }
  checkReferences(*impl);
  ComponentGraph g;
  g.impl_ = std::move(impl);
  return g;
}

ComponentGraph ComponentGraph::loadFile(const std::string& path, const PluginHost& host,
                                        const std::vector<std::string>& overrides) {
  const std::string text = readFile(path);
  return loadString(text, path, host, overrides, std::filesystem::path(path).parent_path().string());
}

std::vector<std::string> ComponentGraph::names() const {
  std::vector<std::string> out;
  for (auto& n : impl_->nodes) out.push_back(n.name);
  return out;
}
bool ComponentGraph::has(const std::string& name) const { return impl_->index.count(name) > 0; }
const std::string& ComponentGraph::className(const std::string& name) const { return impl_->node(name).cls; }
ComponentKind ComponentGraph::kind(const std::string& name) const { return impl_->node(name).kind; }
const Params& ComponentGraph::params(const std::string& name) const { return impl_->node(name).params; }
const PluginHost& ComponentGraph::host() const { return impl_->host; }

std::shared_ptr<Component> ComponentGraph::instantiate(const std::string& name) const {
  BuildContext ctx(*this);
  return ctx.build(name);
}

std::map<std::string, std::shared_ptr<Component>> ComponentGraph::instantiateAll() const {
  BuildContext ctx(*this);
  std::map<std::string, std::shared_ptr<Component>> out;
  for (auto& n : impl_->nodes) out[n.name] = ctx.build(n.name);
  return out;
}

void ComponentGraph::wrongType(const std::string& name, const std::type_info& wanted) const {
  const auto& n = impl_->node(name);
  throw InputError(impl_->source + ": component '" + name + "' (class '" + n.cls + "', " + withArticle(n.kind) +
                   ") is not a " + boost::core::demangle(wanted.name()));
}

std::string ComponentGraph::toYaml() const {
  std::ostringstream out;
  out << "# Resolved config (every parameter explicit), poegrasp " POEGRASP_VERSION "\n";
  out << "poegrasp_config: " << kFormatVersion << "\n";
  out << "components:";
  if (impl_->nodes.empty()) out << " {}";
  out << "\n";
  for (auto& n : impl_->nodes) {
    out << "  " << n.name << ":\n    class: " << n.cls << "\n";
    if (n.params.schema().specs().empty()) {
      out << "    params: {}\n";
    } else {
      out << "    params:\n" << n.params.toYaml(6);
    }
  }
  return out.str();
}

// ---------------------------------------------------------------------------------------------
// BuildContext

BuildContext::BuildContext(const ComponentGraph& graph) : graph_(graph) {}
BuildContext::~BuildContext() = default;

std::shared_ptr<Component> BuildContext::build(const std::string& name) {
  auto it = built_.find(name);
  if (it != built_.end()) return it->second;
  const auto& n = graph_.impl_->node(name);
  if (std::find(in_progress_.begin(), in_progress_.end(), name) != in_progress_.end())
    throw InternalError("BuildContext: cycle through component '" + name + "' (load should have rejected it)");
  in_progress_.push_back(name);
  std::shared_ptr<Component> c;
  try {
    c = graph_.impl_->host.make(n.cls, n.params, *this);
  } catch (...) {
    in_progress_.pop_back();
    throw;
  }
  in_progress_.pop_back();
  built_[name] = c;
  return c;
}

std::shared_ptr<Component> BuildContext::buildRef(const Params& params, const std::string& key, bool optional) {
  const std::string& target = params.getRef(key);
  if (target.empty()) {
    if (optional) return nullptr;
    params.fail(key, "no component given (expected a reference \"@name\")");
  }
  return build(target);
}

std::vector<std::shared_ptr<Component>> BuildContext::buildRefList(const Params& params, const std::string& key) {
  std::vector<std::shared_ptr<Component>> out;
  for (auto& t : params.getRefList(key)) out.push_back(build(t));
  return out;
}

void BuildContext::wrongType(const Params& params, const std::string& key, const std::type_info& wanted) {
  const ParamSpec* s = params.schema().find(key);
  std::string who = "a component it refers to";
  if (s && s->type == ParamType::Ref) {
    const auto& n = graph_.impl_->node(params.getRef(key));
    who = "'@" + n.name + "' (class '" + n.cls + "', " + withArticle(n.kind) + ")";
  }
  params.fail(key, who + " does not implement " + boost::core::demangle(wanted.name()));
}

}  // namespace poegrasp
