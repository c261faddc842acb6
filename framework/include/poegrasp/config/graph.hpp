// The config graph (docs/config.md): a YAML file of named components, each a plugin class with
// params; a param "@other" refers to component "other". Loading is strict: every structural and
// type problem, an unknown class, a dangling reference, a reference of the wrong kind and a cycle
// are ConfigErrors naming file, line and key path. Instantiation builds each referenced component
// first, once, shared by everyone who refers to it.
//
//   poegrasp_config: 1
//   components:
//     hand: {class: dlr_hit2}
//     contact: {class: contact_expert, params: {sigma_p: 0.005, hand: "@hand"}}
#pragma once
#include <map>
#include <memory>
#include <string>
#include <typeinfo>
#include <vector>

#include "poegrasp/config/params.hpp"
#include "poegrasp/core/component.hpp"
#include "poegrasp/plugin/host.hpp"

namespace poegrasp {

class ComponentGraph;

/// Handed to a factory: builds the components its params refer to. Objects are cached, so every
/// component of the graph is built at most once per context. Not thread-safe (one build at a time).
class BuildContext {
 public:
  explicit BuildContext(const ComponentGraph& graph);  ///< the graph must outlive the context
  ~BuildContext();
  BuildContext(const BuildContext&) = delete;
  BuildContext& operator=(const BuildContext&) = delete;

  /// The component named `name` (built on first use, with its references).
  std::shared_ptr<Component> build(const std::string& name);

  /// The component that ref param `key` of `params` points to, as a T. ConfigError at
  /// params.where(key) if the ref is unset or the component is not a T.
  template <class T>
  std::shared_ptr<const T> get(const Params& params, const std::string& key) {
    return cast<T>(buildRef(params, key, false), params, key);
  }
  /// Same, nullptr if an optional ref is unset.
  template <class T>
  std::shared_ptr<const T> getOptional(const Params& params, const std::string& key) {
    auto c = buildRef(params, key, true);
    return c ? cast<T>(std::move(c), params, key) : nullptr;
  }
  /// Every component of ref-list param `key`, in order.
  template <class T>
  std::vector<std::shared_ptr<const T>> getList(const Params& params, const std::string& key) {
    std::vector<std::shared_ptr<const T>> out;
    for (auto& c : buildRefList(params, key)) out.push_back(cast<T>(std::move(c), params, key));
    return out;
  }

 private:
  template <class T>
  std::shared_ptr<const T> cast(std::shared_ptr<Component> c, const Params& params, const std::string& key) {
    auto t = std::dynamic_pointer_cast<const T>(std::shared_ptr<const Component>(std::move(c)));
    if (!t) wrongType(params, key, typeid(T));
    return t;
  }
  std::shared_ptr<Component> buildRef(const Params& params, const std::string& key, bool optional);
  std::vector<std::shared_ptr<Component>> buildRefList(const Params& params, const std::string& key);
  [[noreturn]] void wrongType(const Params& params, const std::string& key, const std::type_info& wanted);

  const ComponentGraph& graph_;
  std::map<std::string, std::shared_ptr<Component>> built_;
  std::vector<std::string> in_progress_;
};

/// A loaded, validated config graph. Immutable; cheap to copy (shares its state and the host).
class ComponentGraph {
 public:
  /// `overrides`: "name.params.key=value" strings (value in YAML flow syntax, e.g. 0.01, [1, 2],
  /// "@hand"), applied before validation with the same checks.
  static ComponentGraph loadFile(const std::string& path, const PluginHost& host,
                                 const std::vector<std::string>& overrides = {});
  /// `source` names the text in errors; relative paths resolve against `base_dir` ("" : cwd).
  static ComponentGraph loadString(const std::string& yaml_text, const std::string& source,
                                   const PluginHost& host, const std::vector<std::string>& overrides = {},
                                   const std::string& base_dir = "");

  std::vector<std::string> names() const;  ///< in file order
  bool has(const std::string& name) const;
  const std::string& className(const std::string& name) const;  ///< InputError if no such component
  ComponentKind kind(const std::string& name) const;
  const Params& params(const std::string& name) const;
  const PluginHost& host() const;

  /// Builds `name` (and what it refers to) in a fresh context.
  std::shared_ptr<Component> instantiate(const std::string& name) const;
  template <class T>
  std::shared_ptr<const T> instantiateAs(const std::string& name) const {
    auto t = std::dynamic_pointer_cast<const T>(std::shared_ptr<const Component>(instantiate(name)));
    if (!t) wrongType(name, typeid(T));
    return t;
  }
  /// Every component, in one context (shared references).
  std::map<std::string, std::shared_ptr<Component>> instantiateAll() const;

  /// The resolved config: every component, every param explicit (defaults filled in, paths
  /// absolute). Loads again to an equal graph; a run's outputs carry it.
  std::string toYaml() const;

  struct Impl;  ///< implementation detail (public only so that helpers in graph.cpp can name it)

 private:
  [[noreturn]] void wrongType(const std::string& name, const std::type_info& wanted) const;
  std::shared_ptr<const Impl> impl_;
  friend class BuildContext;
};

}  // namespace poegrasp
