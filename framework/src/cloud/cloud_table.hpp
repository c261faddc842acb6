// A point cloud file as named columns (internal): the meeting point of the PCD code (the one file
// that includes PCL, whose headers are slow to compile) and the PLY code.
#pragma once
#include <string>
#include <vector>

#include "poegrasp/cloud/cloud_io.hpp"

namespace poegrasp::detail {

struct CloudTable {
  std::vector<std::string> names;
  std::vector<bool> is_int;                  ///< int32 column (else float32 / float64 read)
  std::vector<std::vector<double>> columns;  ///< columns[k][i]
  std::size_t width = 0, height = 1;
  bool has_viewpoint = false;  ///< PCD VIEWPOINT header other than the origin
  Vec3 viewpoint = Vec3::Zero();
  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
  int find(const std::string& n) const {
    for (std::size_t k = 0; k < names.size(); ++k)
      if (names[k] == n) return static_cast<int>(k);
    return -1;
  }
  void add(const std::string& n, bool integer, std::vector<double> col) {
    names.push_back(n);
    is_int.push_back(integer);
    columns.push_back(std::move(col));
  }
};

CloudTable readPcdTable(const std::string& path);
void writePcdTable(const std::string& path, const CloudTable& table, PcdEncoding encoding);

}  // namespace poegrasp::detail
