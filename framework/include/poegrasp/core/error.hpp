// Error types of poegrasp. Bad user input (a file, a config key, an argument) is an InputError:
// the apps exit with 2 and print its one-line message. Anything else is an internal error (exit 1).
// Algorithmic outcomes (no contact model learned, no feasible grasp) are statuses, not exceptions.
//
// Each class has its key function (the destructor) in the core library (src/core/error.cpp) and
// default visibility, so its vtable and type_info exist only there. An exception thrown by a
// plugin while it runs may be caught after the plugin's library is unloaded (the objects that
// held it are released while the stack unwinds); with an inline vtable the plugin would have
// had its own hidden copy, and reading the exception would jump into unmapped code.
#pragma once
#include <stdexcept>
#include <string>

/// Default visibility for the core library's classes whose vtables plugins must share.
#define POEGRASP_CORE_API __attribute__((visibility("default")))

namespace poegrasp {

/// Base of every exception poegrasp throws on purpose.
class POEGRASP_CORE_API Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~Error() override;
};

/// Bad input from the user: unreadable or malformed file, bad argument, bad config value.
/// The message says what is wrong and where (file, line, key), so the user can act on it.
class POEGRASP_CORE_API InputError : public Error {
 public:
  using Error::Error;
  ~InputError() override;
};

/// A config graph problem: carries the file, the line and the key path it found the problem at.
class POEGRASP_CORE_API ConfigError : public InputError {
 public:
  ~ConfigError() override;
  ConfigError(const std::string& file, int line, const std::string& key_path, const std::string& what)
      : InputError(file + ":" + std::to_string(line) + ": " + key_path + ": " + what),
        file_(file), line_(line), key_path_(key_path) {}
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& keyPath() const { return key_path_; }

 private:
  std::string file_;
  int line_;
  std::string key_path_;
};

/// A plugin could not be found, loaded, matched (ABI) or it threw: the message names the plugin.
class POEGRASP_CORE_API PluginError : public Error {
 public:
  ~PluginError() override;
  PluginError(const std::string& plugin, const std::string& what)
      : Error("plugin '" + plugin + "': " + what), plugin_(plugin) {}
  const std::string& plugin() const { return plugin_; }

 private:
  std::string plugin_;
};

/// A broken internal invariant that is not the user's fault.
class POEGRASP_CORE_API InternalError : public Error {
 public:
  using Error::Error;
  ~InternalError() override;
};

}  // namespace poegrasp
