// The plugin host (docs/plugins.md): finds plugin libraries (libpoegrasp_*.so) on a search path,
// lists the components they export without running their code, checks each library's ABI stamp
// before calling anything in it, and makes components whose shared_ptr keeps the library loaded.
//
// Lifetime: an object made by a plugin owns a reference to its library, so it may outlive the
// factory call, the ComponentGraph and the PluginHost. Copies of a PluginHost share one state.
// Thread safety: all const methods may be called concurrently (library loading is serialised).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "poegrasp/core/component.hpp"
#include "poegrasp/core/error.hpp"

namespace poegrasp {

class Params;
class ParamSchema;
class BuildContext;

/// An InputError raised by a plugin (bad params it found itself), re-labelled with the plugin id.
/// Still an InputError, so the apps exit with 2. (ConfigErrors from a plugin, e.g. Params::fail,
/// pass through unchanged: they already name file, line and key path.)
class POEGRASP_CORE_API PluginInputError : public InputError {
 public:
  ~PluginInputError() override;  // in host.cpp: the vtable lives in the core library (error.hpp)
  PluginInputError(const std::string& plugin, const std::string& what)
      : InputError("plugin '" + plugin + "': " + what), plugin_(plugin) {}
  const std::string& plugin() const { return plugin_; }

 private:
  std::string plugin_;
};

/// Where to look for plugins. Searched in this order; the first library exporting an id wins (a
/// later one with the same id is shadowed, with a warning).
struct PluginSearchPath {
  std::vector<std::string> dirs;  ///< given by the caller (e.g. --plugin-path); must exist
  bool use_environment = true;    ///< $POEGRASP_PLUGIN_PATH, ':'-separated; must exist
  bool use_default = true;        ///< POEGRASP_DEFAULT_PLUGIN_DIR; skipped if absent
  std::string dirs_source = "given explicitly";  ///< how errors say where `dirs` came from
};

/// "a:b::c" -> {"a", "b", "c"}.
std::vector<std::string> splitSearchPath(const std::string& colon_separated);

struct PluginComponentInfo {
  std::string id;
  ComponentKind kind = ComponentKind::Expert;  ///< meaningless if !ok()
  std::string library;                         ///< absolute path of the .so
  std::string description;                     ///< one line
  std::string problem;                         ///< why the library cannot be used; "" if fine
  bool ok() const { return problem.empty(); }
};

class PluginHost {
 public:
  /// Scans the search path. InputError naming a missing explicit / environment directory. Reads
  /// only the section tables of the libraries (no plugin code runs); broken files are reported
  /// by list(), not thrown.
  explicit PluginHost(const PluginSearchPath& search = {});

  const std::vector<std::string>& searchPath() const;  ///< directories actually searched
  std::vector<std::string> libraries() const;          ///< absolute paths, search order

  bool has(const std::string& id) const;  ///< no loading
  std::vector<std::string> ids() const;   ///< sorted, no loading

  /// Every component found, sorted by id, with its description. Loads (and ABI-checks) every
  /// library; a library that fails gets one entry per id it exports (or one entry with an empty
  /// id if it could not be read at all) with `problem` set. Never throws for a bad library.
  std::vector<PluginComponentInfo> list() const;

  /// The component `id`. PluginError if unknown (the message lists the ids that ARE available)
  /// or if its library fails to load / has a mismatched ABI stamp (the message shows both stamps).
  PluginComponentInfo info(const std::string& id) const;
  ParamSchema schema(const std::string& id) const;

  /// Calls the factory of `id`. Any exception from the plugin reaches the caller as PluginError
  /// naming the plugin (InputError -> PluginInputError; ConfigError and errors of components it
  /// built through `ctx` pass through). The result keeps the library loaded.
  std::shared_ptr<Component> make(const std::string& id, const Params& params, BuildContext& ctx) const;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace poegrasp
