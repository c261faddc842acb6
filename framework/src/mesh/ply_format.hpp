// A small PLY reader shared by the mesh and point-cloud readers (internal header).
// Supports ascii and binary_little_endian, scalar properties of any PLY type and list properties.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace poegrasp::detail {

struct PlyProperty {
  std::string name;
  std::string type;        ///< item type ("float", "uchar", ...)
  bool is_list = false;
  std::string count_type;  ///< for lists
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
  /// Scalar properties, row-major: values[row * scalarCount() + k] for the k-th scalar property.
  std::vector<double> values;
  /// The first list property of each row (e.g. vertex_indices of a face).
  std::vector<std::vector<std::int64_t>> lists;
  std::size_t scalarCount() const;
  /// Index among the scalar properties of the property called `name`, or -1.
  int scalarIndex(const std::string& name) const;
};

struct PlyFile {
  std::string format;  ///< "ascii" or "binary_little_endian"
  std::vector<PlyElement> elements;
  const PlyElement* find(const std::string& name) const;
};

/// Parses the whole file; InputError naming `path` and the problem (bad header, truncated data).
PlyFile parsePly(const std::string& path);

}  // namespace poegrasp::detail
