// File helpers shared by every reader and writer: whole-file reads with clear errors, and
// atomic writes (temporary file + rename), so an interrupted run leaves the old file or the new
// one, never half of one.
#pragma once
#include <functional>
#include <iosfwd>
#include <string>

namespace poegrasp {

/// Reads a whole file; InputError naming the path if it is missing or unreadable.
std::string readFile(const std::string& path);

/// Writes `content` to `path` atomically. InputError naming the path if it cannot be written.
void writeFileAtomic(const std::string& path, const std::string& content);

/// Same, with a writer callback that streams into the temporary file.
void writeFileAtomic(const std::string& path, const std::function<void(std::ostream&)>& writer);

/// Same, for writers that need a file name (a library that opens the file itself): `writer`
/// writes the whole file at the temporary path it is given, which then replaces `path`.
void writeFileAtomicAt(const std::string& path, const std::function<void(const std::string& temporary)>& writer);

/// Lower-case extension without the dot ("pcd", "stl"); empty if none.
std::string fileExtension(const std::string& path);

}  // namespace poegrasp
