// Progress and diagnostics on stderr, so that stdout stays clean for --json output.
#pragma once
#include <string>

namespace poegrasp::log {

enum class Level { Quiet = 0, Warn = 1, Info = 2, Debug = 3 };

void setLevel(Level level);
Level level();
void warn(const std::string& message);
void info(const std::string& message);
void debug(const std::string& message);
/// A one-line progress report "label: done/total" overwritten in place when stderr is a terminal.
void progress(const std::string& label, std::size_t done, std::size_t total);

}  // namespace poegrasp::log
