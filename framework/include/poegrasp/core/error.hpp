// Error types of poegrasp. Bad user input (a file, a config key, an argument) is an InputError:
// the apps exit with 2 and print its one-line message. Anything else is an internal error (exit 1).
// Algorithmic outcomes (no contact model learned, no feasible grasp) are statuses, not exceptions.
#pragma once
#include <stdexcept>
#include <string>

namespace poegrasp {

/// Base of every exception poegrasp throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad input from the user: unreadable or malformed file, bad argument, bad config value.
/// The message says what is wrong and where (file, line, key), so the user can act on it.
class InputError : public Error {
 public:
  using Error::Error;
};

/// A config graph problem: carries the file, the line and the key path it found the problem at.
class ConfigError : public InputError {
 public:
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
class PluginError : public Error {
 public:
  PluginError(const std::string& plugin, const std::string& what)
      : Error("plugin '" + plugin + "': " + what), plugin_(plugin) {}
  const std::string& plugin() const { return plugin_; }

 private:
  std::string plugin_;
};

/// A broken internal invariant that is not the user's fault.
class InternalError : public Error {
 public:
  using Error::Error;
};

}  // namespace poegrasp
