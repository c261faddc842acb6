#include "plugin_host_cli.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "poegrasp/core/error.hpp"

#include "command.hpp"

namespace poegrasp::app {

PluginHost makePluginHost() {
  PluginSearchPath search;
  search.dirs = splitSearchPath(globalOptions().plugin_path);
  search.dirs_source = "given with --plugin-path";
  return PluginHost(search);
}

void checkOutputWritable(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (fs::is_directory(target, ec)) throw InputError(path + ": is a directory, expected a file name");
  if (!fs::is_directory(dir, ec)) throw InputError(path + ": output directory '" + dir.string() + "' does not exist");
  const fs::path probe = dir / ("." + target.filename().string() + ".probe." + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0) {
    const int err = errno;
    throw InputError(path + ": cannot write to '" + dir.string() + "' (" + std::strerror(err) + ")");
  }
  ::close(fd);
  fs::remove(probe, ec);
}

}  // namespace poegrasp::app
