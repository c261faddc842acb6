#include "poegrasp/plugin/host.hpp"

#include <algorithm>
#include <boost/dll/library_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>

#include "poegrasp/config/params.hpp"
#include "poegrasp/core/log.hpp"
#include "poegrasp/plugin/abi.hpp"
#include "poegrasp/plugin/descriptor.hpp"

namespace poegrasp {

namespace fs = std::filesystem;

PluginInputError::~PluginInputError() = default;

std::vector<std::string> splitSearchPath(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t end = std::min(s.find(':', start), s.size());
    if (end > start) out.push_back(s.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

namespace {

struct Library {
  std::string path;  // absolute
  std::string name;  // "contact_expert" for libpoegrasp_contact_expert.so
  std::vector<std::string> ids;
  bool has_stamp = false;
  std::string scan_problem;
  // Loaded on first use, under the host's mutex.
  bool attempted = false;
  std::string load_problem;
  std::shared_ptr<boost::dll::shared_library> lib;
  std::map<std::string, const plugin::ComponentDescriptor*> descriptors;
};

std::string joinNames(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s.empty() ? "(none)" : s;
}

// Strips "prefix" off an exception message made by a framework error constructor.
std::string stripPrefix(const std::string& what, const std::string& prefix) {
  return what.compare(0, prefix.size(), prefix) == 0 ? what.substr(prefix.size()) : what;
}

}  // namespace

struct PluginHost::Impl {
  std::vector<std::string> dirs;
  std::vector<Library> libs;  // never resized after construction: indices stay valid
  std::map<std::string, std::size_t> by_id;
  mutable std::mutex mutex;

  void scanDir(const std::string& dir) {
    std::vector<fs::path> files;
    std::error_code ec;
    for (auto& e : fs::directory_iterator(dir, ec)) {
      const std::string f = e.path().filename().string();
      if (f.rfind("libpoegrasp_", 0) == 0 && f.size() > 3 && f.compare(f.size() - 3, 3, ".so") == 0 &&
          e.is_regular_file(ec))
        files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (auto& p : files) {
      Library L;
      L.path = fs::absolute(p).lexically_normal().string();
      const std::string f = p.filename().string();
      L.name = f.substr(12, f.size() - 12 - 3);
      try {
        // Reads the section table only: no code of the plugin runs.
        boost::dll::library_info info(boost::dll::fs::path(L.path), false);
        for (auto& sym : info.symbols("poegrasp")) {
          if (sym == POEGRASP_ABI_STAMP_SYMBOL) L.has_stamp = true;
          else if (sym.rfind(POEGRASP_COMPONENT_SYMBOL_PREFIX, 0) == 0)
            L.ids.push_back(sym.substr(std::strlen(POEGRASP_COMPONENT_SYMBOL_PREFIX)));
        }
        std::sort(L.ids.begin(), L.ids.end());
        L.ids.erase(std::unique(L.ids.begin(), L.ids.end()), L.ids.end());
      } catch (const std::exception& e) {
        L.scan_problem = L.path + ": not a readable plugin library (" + e.what() + ")";
      }
      const std::size_t index = libs.size();
      std::vector<std::string> kept;
      for (auto& id : L.ids) {
        auto it = by_id.find(id);
        if (it != by_id.end()) {
          log::warn("plugin component '" + id + "' of " + L.path + " is shadowed by the one in " + libs[it->second].path +
                    " (earlier on the search path)");
          continue;
        }
        by_id[id] = index;
        kept.push_back(id);
      }
      L.ids = kept;
      libs.push_back(std::move(L));
    }
  }

  // Loads library i and checks its ABI stamp before anything else in it is used. Caller holds mutex.
  Library& load(std::size_t i) {
    Library& L = libs[i];
    if (!L.attempted) {
      L.attempted = true;
      L.load_problem = tryLoad(L);
      if (!L.load_problem.empty()) {
        L.descriptors.clear();
        L.lib.reset();
      }
    }
    if (!L.scan_problem.empty()) throw PluginError(L.name, L.scan_problem);
    if (!L.load_problem.empty()) throw PluginError(L.name, L.load_problem);
    return L;
  }

  static std::string tryLoad(Library& L) {
    if (!L.scan_problem.empty()) return L.scan_problem;
    if (!L.has_stamp)
      return L.path + ": exports no ABI stamp (build it with poegrasp_add_plugin and include poegrasp/plugin/export.hpp)";
    try {
      L.lib = std::make_shared<boost::dll::shared_library>(
          boost::dll::fs::path(L.path), boost::dll::load_mode::rtld_lazy | boost::dll::load_mode::rtld_local);
    } catch (const std::exception& e) {
      return L.path + ": cannot load (" + e.what() + ")";
    }
    if (!L.lib->has(POEGRASP_ABI_STAMP_SYMBOL)) return L.path + ": exports no ABI stamp";
    // Read the stamp as bytes: magic and size first, then only the fields the plugin's struct has.
    const void* addr = L.lib->get<const void*>(POEGRASP_ABI_STAMP_SYMBOL);
    PoegraspAbiStamp stamp;
    std::memset(&stamp, 0, sizeof stamp);
    std::uint32_t head[2];
    std::memcpy(head, addr, sizeof head);
    if (head[0] != POEGRASP_ABI_MAGIC) return L.path + ": ABI stamp unreadable (bad magic number)";
    std::memcpy(&stamp, addr, std::min<std::size_t>(head[1], sizeof stamp));
    stamp.compiler[sizeof stamp.compiler - 1] = '\0';
    const PoegraspAbiStamp& host = plugin::hostAbiStamp();
    if (!plugin::compatible(host, stamp))
      return L.path + ": ABI mismatch: plugin built with " + plugin::describe(stamp) + "; host has " +
             plugin::describe(host) + " (rebuild the plugin with this poegrasp build)";
    for (auto& id : L.ids) {
      const std::string sym = POEGRASP_COMPONENT_SYMBOL_PREFIX + id;
      if (!L.lib->has(sym)) return L.path + ": component '" + id + "' listed but not exported";
      auto* d = static_cast<const plugin::ComponentDescriptor*>(L.lib->get<const void*>(sym));
      if (d->version != POEGRASP_COMPONENT_DESCRIPTOR_VERSION || !d->id || std::strcmp(d->id, id.c_str()) != 0 ||
          !d->make || !d->schema)
        return L.path + ": component '" + id + "' has a malformed descriptor";
      L.descriptors[id] = d;
    }
    return "";
  }

  std::pair<std::shared_ptr<boost::dll::shared_library>, const plugin::ComponentDescriptor*> find(const std::string& id) const {
    auto it = by_id.find(id);
    if (it == by_id.end()) {
      std::vector<std::string> ids;
      for (auto& [k, v] : by_id) ids.push_back(k);
      std::string msg = "no such plugin component";
      const std::string near = closestName(id, ids);
      if (!near.empty()) msg += "; did you mean '" + near + "'?";
      msg += " (available: " + joinNames(ids) + "; searched: " + joinNames(dirs) + ")";
      throw PluginError(id, msg);
    }
    std::lock_guard<std::mutex> lock(mutex);
    Library& L = const_cast<Impl*>(this)->load(it->second);
    return {L.lib, L.descriptors.at(id)};
  }
};

PluginHost::PluginHost(const PluginSearchPath& search) : impl_(std::make_shared<Impl>()) {
  std::vector<std::pair<std::string, std::string>> dirs;  // dir, where it came from
  for (auto& d : search.dirs) dirs.emplace_back(d, search.dirs_source);
  if (search.use_environment)
    if (const char* env = std::getenv("POEGRASP_PLUGIN_PATH"))
      for (auto& d : splitSearchPath(env)) dirs.emplace_back(d, "from $POEGRASP_PLUGIN_PATH");
  if (search.use_default) dirs.emplace_back(POEGRASP_DEFAULT_PLUGIN_DIR, "default");
  for (auto& [d, from] : dirs) {
    std::error_code ec;
    if (!fs::is_directory(d, ec)) {
      if (from == "default") {
        log::debug("default plugin directory " + d + " does not exist; skipped");
        continue;
      }
      throw InputError("plugin directory '" + d + "' (" + from + ") does not exist or is not a directory");
    }
    const std::string abs = fs::absolute(d).lexically_normal().string();
    if (std::find(impl_->dirs.begin(), impl_->dirs.end(), abs) != impl_->dirs.end()) continue;
    impl_->dirs.push_back(abs);
    impl_->scanDir(abs);
  }
}

const std::vector<std::string>& PluginHost::searchPath() const { return impl_->dirs; }

std::vector<std::string> PluginHost::libraries() const {
  std::vector<std::string> out;
  for (auto& L : impl_->libs) out.push_back(L.path);
  return out;
}

bool PluginHost::has(const std::string& id) const { return impl_->by_id.count(id) > 0; }

std::vector<std::string> PluginHost::ids() const {
  std::vector<std::string> out;
  for (auto& [k, v] : impl_->by_id) out.push_back(k);
  return out;
}

std::vector<PluginComponentInfo> PluginHost::list() const {
  std::vector<PluginComponentInfo> out;
  std::lock_guard<std::mutex> lock(impl_->mutex);
  for (std::size_t i = 0; i < impl_->libs.size(); ++i) {
    std::string problem;
    try {
      impl_->load(i);
    } catch (const PluginError& e) {
      problem = e.what();
    }
    const Library& L = impl_->libs[i];
    if (L.ids.empty()) {
      if (!problem.empty()) out.push_back({"", ComponentKind::Expert, L.path, "", problem});
      continue;
    }
    for (auto& id : L.ids) {
      PluginComponentInfo info{id, ComponentKind::Expert, L.path, "", problem};
      if (problem.empty()) {
        const auto* d = L.descriptors.at(id);
        info.kind = d->kind;
        info.description = d->description ? d->description : "";
      }
      out.push_back(std::move(info));
    }
  }
  std::stable_sort(out.begin(), out.end(), [](auto& a, auto& b) { return a.id < b.id; });
  return out;
}

PluginComponentInfo PluginHost::info(const std::string& id) const {
  auto [lib, d] = impl_->find(id);
  return {id, d->kind, impl_->libs[impl_->by_id.at(id)].path, d->description ? d->description : "", ""};
}

ParamSchema PluginHost::schema(const std::string& id) const {
  auto [lib, d] = impl_->find(id);
  try {
    return d->schema();
  } catch (const std::exception& e) {
    throw PluginError(id, std::string("declaring its parameters failed: ") + e.what());
  } catch (...) {
    throw PluginError(id, "declaring its parameters threw a non-standard exception");
  }
}

std::shared_ptr<Component> PluginHost::make(const std::string& id, const Params& params, BuildContext& ctx) const {
  auto [lib, d] = impl_->find(id);
  std::shared_ptr<Component> obj;
  // Every exception is re-created here, in the host: an exception object made by plugin code has
  // its vtable in the plugin, and the caller may unload the plugin while unwinding.
  try {
    obj = d->make(params, ctx);
  } catch (const ConfigError& e) {
    const std::string prefix = e.file() + ":" + std::to_string(e.line()) + ": " + e.keyPath() + ": ";
    throw ConfigError(e.file(), e.line(), e.keyPath(), stripPrefix(e.what(), prefix));
  } catch (const PluginInputError& e) {
    throw PluginInputError(e.plugin(), stripPrefix(e.what(), "plugin '" + e.plugin() + "': "));
  } catch (const PluginError& e) {
    throw PluginError(e.plugin(), stripPrefix(e.what(), "plugin '" + e.plugin() + "': "));
  } catch (const InputError& e) {
    throw PluginInputError(id, e.what());
  } catch (const std::exception& e) {
    throw PluginError(id, std::string("factory failed: ") + e.what());
  } catch (...) {
    throw PluginError(id, "factory threw a non-standard exception");
  }
  if (!obj) throw PluginError(id, "factory returned no object");
  if (obj->kind() != d->kind)
    throw PluginError(id, std::string("factory made ") + (obj->kind() == ComponentKind::Expert || obj->kind() == ComponentKind::Optimiser ? "an " : "a ") +
                              toString(obj->kind()) + ", but the component is declared as " + toString(d->kind));
  // The control block owns the library and the object; members are destroyed in reverse order,
  // so the object goes first and the library (its code) after it.
  struct Holder {
    std::shared_ptr<boost::dll::shared_library> lib;
    std::shared_ptr<Component> obj;
  };
  auto holder = std::make_shared<Holder>(Holder{std::move(lib), std::move(obj)});
  Component* raw = holder->obj.get();
  return std::shared_ptr<Component>(std::move(holder), raw);
}

}  // namespace poegrasp
