// PCD through PCL (pcl::PCDReader / PCDWriter on pcl::PCLPointCloud2). The only file of poegrasp
// that includes PCL: its headers are slow to compile and its types stay out of our interfaces.
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cloud_table.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/core/io.hpp"

namespace poegrasp::detail {

namespace {

double readField(const std::uint8_t* p, std::uint8_t type) {
  auto get = [p](auto v) {
    std::memcpy(&v, p, sizeof(v));
    return static_cast<double>(v);
  };
  switch (type) {
    case pcl::PCLPointField::INT8: return get(std::int8_t{});
    case pcl::PCLPointField::UINT8: return get(std::uint8_t{});
    case pcl::PCLPointField::INT16: return get(std::int16_t{});
    case pcl::PCLPointField::UINT16: return get(std::uint16_t{});
    case pcl::PCLPointField::INT32: return get(std::int32_t{});
    case pcl::PCLPointField::UINT32: return get(std::uint32_t{});
    case pcl::PCLPointField::FLOAT32: return get(float{});
    case pcl::PCLPointField::FLOAT64: return get(double{});
    default: return std::numeric_limits<double>::quiet_NaN();
  }
}

std::size_t fieldBytes(std::uint8_t type) {
  switch (type) {
    case pcl::PCLPointField::INT8:
    case pcl::PCLPointField::UINT8: return 1;
    case pcl::PCLPointField::INT16:
    case pcl::PCLPointField::UINT16: return 2;
    case pcl::PCLPointField::INT32:
    case pcl::PCLPointField::UINT32:
    case pcl::PCLPointField::FLOAT32: return 4;
    case pcl::PCLPointField::FLOAT64: return 8;
    default: return 0;  // readField reads nothing for other types
  }
}

/// PCL's header parser does not stop at DATA: it goes on reading lines, skipping empty ones,
/// comments and VERSION, and takes one that starts with a header keyword as part of the header.
/// Data (binary or ascii) that starts like "FIELDS ..." redefines the fields after the checks
/// below and PCL reads out of bounds (SIGSEGV, or a string of 100 TB: found by fuzzing). Such a
/// file is refused; `in` is left where the data starts.
void checkPcdDataStart(std::ifstream& in, const std::string& path, int line_no) {
  static const char* const kKeywords[] = {"FIELDS", "COLUMNS", "SIZE", "TYPE", "COUNT",
                                          "WIDTH", "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
  const std::streamoff data_start = in.tellg();
  std::string line;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    std::istringstream ls(line);
    std::string token;
    ls >> token;  // PCL compares the first token's prefix with each keyword
    if (token.rfind('#', 0) == 0 || token.rfind("VERSION", 0) == 0) continue;
    for (const char* kw : kKeywords)
      if (token.rfind(kw, 0) == 0)
        throw InputError(path + ":" + std::to_string(line_no) + ": the data after DATA starts with the header keyword " +
                         kw + ": not a readable PCD file");
    break;
  }
  in.clear();
  in.seekg(data_start);
}

/// PCL's reader crashes on some malformed headers: check the header (and the binary payload size)
/// ourselves first, so that a bad file is an InputError naming the problem.
void checkPcdHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open for reading");
  std::string line;
  std::vector<std::string> fields;
  std::vector<int> sizes, counts;
  std::vector<std::string> types;
  long long width = -1, height = 1, points = -1;
  std::string data;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    // PCL's header ends at a line holding only a carriage return (a blank line with a Windows line
    // end): it would read a different header from the one checked here, and without FIELDS it
    // crashes (SIGSEGV, found by fuzzing).
    if (line == "\r")
      throw InputError(path + ":" + std::to_string(line_no) +
                       ": blank line with a carriage return in the header: not a readable PCD file (remove the line)");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string kw;
    ls >> kw;
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    // Every token must be an int: `ls >> x` stops quietly at one that overflows, and a COUNT of
    // 1e50 then passed as "no COUNT line" while PCL made it a 4 GB point (found by fuzzing).
    auto ints = [&](std::vector<int>& v) {
      std::string tok;
      while (ls >> tok) {
        int x = 0;
        const auto [end, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), x);
        if (ec != std::errc() || end != tok.data() + tok.size())
          throw InputError(where + kw + ": '" + tok.substr(0, 24) + "' is not an integer: not a readable PCD file");
        v.push_back(x);
      }
    };
    if (kw == "VERSION" || kw == "VIEWPOINT") continue;
    if (kw == "FIELDS") {
      std::string f;
      while (ls >> f) fields.push_back(f);
    } else if (kw == "SIZE") {
      ints(sizes);
    } else if (kw == "TYPE") {
      std::string t;
      while (ls >> t) types.push_back(t);
    } else if (kw == "COUNT") {
      ints(counts);
    } else if (kw == "WIDTH") {
      ls >> width;
    } else if (kw == "HEIGHT") {
      ls >> height;
    } else if (kw == "POINTS") {
      ls >> points;
    } else if (kw == "DATA") {
      ls >> data;
      break;
    } else {
      throw InputError(where + "not a PCD header line ('" + line.substr(0, 40) + "'): not a readable PCD file");
    }
  }
  if (data.empty()) throw InputError(path + ": not a readable PCD file (no DATA line)");
  checkPcdDataStart(in, path, line_no);
  if (data != "ascii" && data != "binary" && data != "binary_compressed")
    throw InputError(path + ": not a readable PCD file (DATA '" + data + "')");
  if (fields.empty() || sizes.size() != fields.size() || types.size() != fields.size() || (!counts.empty() && counts.size() != fields.size()))
    throw InputError(path + ": not a readable PCD file (FIELDS, SIZE, TYPE and COUNT disagree)");
  // Bounds before any product: a corrupt header must not overflow (fuzzing found WIDTH 2^63-1).
  constexpr long long kMaxPoints = 1000000000LL;
  if (width < 0 || height < 1 || width > kMaxPoints || height > kMaxPoints || width * height > kMaxPoints ||
      points > kMaxPoints)
    throw InputError(path + ": not a readable PCD file (bad WIDTH/HEIGHT/POINTS, or more than 1e9 points)");
  for (int c : counts)
    if (c < 1 || c > 1000000) throw InputError(path + ": not a readable PCD file (COUNT " + std::to_string(c) + ")");
  // Only the TYPE and SIZE pairs PCL knows (pcl::getFieldType): with any other PCL makes a field
  // of unknown type and size, and its offsets no longer match the data (found by fuzzing).
  for (std::size_t k = 0; k < types.size(); ++k) {
    const char t = types[k].size() == 1 ? static_cast<char>(std::toupper(static_cast<unsigned char>(types[k][0]))) : '?';
    const int z = sizes[k];
    const bool known = (t == 'F' && (z == 4 || z == 8)) || ((t == 'I' || t == 'U') && (z == 1 || z == 2 || z == 4 || z == 8)) ||
                       (t == 'B' && z == 1);
    if (!known)
      throw InputError(path + ": not a readable PCD file (field '" + fields[k] + "': TYPE '" + types[k].substr(0, 8) +
                       "' with SIZE " + std::to_string(z) + ")");
    // PCL 1.13 accepts 64-bit integer fields but hands them back with a type its own converters
    // do not read, so their values would be lost silently: refused instead, with the field named.
    if ((t == 'I' || t == 'U') && z == 8)
      throw InputError(path + ": field '" + fields[k] + "' is a 64-bit integer (TYPE " + types[k].substr(0, 1) +
                       ", SIZE 8), which is not supported: store coordinates as F 4 or F 8");
  }
  if (points < 0) points = width * height;
  if (points != width * height) throw InputError(path + ": not a readable PCD file (POINTS != WIDTH * HEIGHT)");
  if (points == 0) throw InputError(path + ": point cloud is empty (0 points)");
  std::size_t step = 0;
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    if (sizes[k] != 1 && sizes[k] != 2 && sizes[k] != 4 && sizes[k] != 8)
      throw InputError(path + ": not a readable PCD file (SIZE " + std::to_string(sizes[k]) + ")");
    step += static_cast<std::size_t>(sizes[k]) * (counts.empty() ? 1 : std::max(1, counts[k]));
  }
  const std::streamoff header_end = in.tellg();
  in.seekg(0, std::ios::end);
  const std::streamoff total = in.tellg();
  const std::size_t left = header_end < 0 ? 0 : static_cast<std::size_t>(total - header_end);
  if (data == "binary" && left < static_cast<std::size_t>(points) * step)
    throw InputError(path + ": PCD data truncated: " + std::to_string(points) + " points need " +
                     std::to_string(points * step) + " bytes, the file has " + std::to_string(left));
  if (data == "binary_compressed") {
    if (left < 8) throw InputError(path + ": PCD data truncated (no compressed block)");
    in.seekg(header_end);
    std::uint32_t sizes2[2];
    in.read(reinterpret_cast<char*>(sizes2), 8);
    if (sizes2[0] > left - 8) throw InputError(path + ": PCD data truncated (compressed block cut short)");
    if (sizes2[1] != static_cast<std::size_t>(points) * step) throw InputError(path + ": PCD compressed block has the wrong size");
  }
}

}  // namespace

CloudTable readPcdTable(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": no such file");
  if (std::filesystem::file_size(path, ec) == 0) throw InputError(path + ": empty file (0 bytes)");
  checkPcdHeader(path);
  pcl::PCLPointCloud2 c;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  pcl::PCDReader reader;
  int rc = -1;
  try {
    rc = reader.read(path, c, origin, orientation, version);
  } catch (const std::exception& e) {
    throw InputError(path + ": not a readable PCD file (" + e.what() + ")");
  }
  if (rc < 0) throw InputError(path + ": not a readable PCD file (bad header, or data truncated)");
  const std::size_t n = static_cast<std::size_t>(c.width) * c.height;
  if (c.data.size() < n * c.point_step) throw InputError(path + ": PCD data truncated");
  CloudTable t;
  t.width = c.width;
  t.height = c.height;
  t.viewpoint = origin.head<3>().cast<double>();
  t.has_viewpoint = t.viewpoint.norm() > 0;
  for (const auto& f : c.fields) {
    if (f.name == "_" || f.count < 1) continue;  // padding
    // readField reads one value at the field's offset: it must lie inside the point, whatever the
    // header made PCL compute (a field past point_step read out of bounds: found by fuzzing).
    if (f.offset + fieldBytes(f.datatype) > c.point_step)
      throw InputError(path + ": not a readable PCD file (field '" + f.name + "' lies outside the point)");
    std::vector<double> col(n);
    for (std::size_t i = 0; i < n; ++i) col[i] = readField(c.data.data() + i * c.point_step + f.offset, f.datatype);
    const bool integer = f.datatype != pcl::PCLPointField::FLOAT32 && f.datatype != pcl::PCLPointField::FLOAT64;
    t.add(f.name, integer, std::move(col));
  }
  return t;
}

void writePcdTable(const std::string& path, const CloudTable& t, PcdEncoding encoding) {
  pcl::PCLPointCloud2 c;
  const std::size_t n = t.rows();
  c.width = static_cast<std::uint32_t>(n);
  c.height = 1;
  c.is_dense = true;
  c.is_bigendian = false;
  std::uint32_t off = 0;
  for (std::size_t k = 0; k < t.names.size(); ++k) {
    pcl::PCLPointField f;
    f.name = t.names[k];
    f.offset = off;
    f.datatype = t.is_int[k] ? pcl::PCLPointField::INT32 : pcl::PCLPointField::FLOAT32;
    f.count = 1;
    c.fields.push_back(f);
    off += 4;
  }
  c.point_step = off;
  c.row_step = off * c.width;
  c.data.resize(static_cast<std::size_t>(c.row_step));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < t.names.size(); ++k) {
      std::uint8_t* p = c.data.data() + i * off + 4 * k;
      if (t.is_int[k]) {
        const std::int32_t v = static_cast<std::int32_t>(t.columns[k][i]);
        std::memcpy(p, &v, 4);
      } else {
        const float v = static_cast<float>(t.columns[k][i]);
        std::memcpy(p, &v, 4);
      }
    }
  Eigen::Vector4f origin = Eigen::Vector4f::Zero();
  if (t.has_viewpoint) origin.head<3>() = t.viewpoint.cast<float>();
  const Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
  writeFileAtomicAt(path, [&](const std::string& tmp) {
    pcl::PCDWriter w;
    int rc = -1;
    try {
      switch (encoding) {
        case PcdEncoding::Ascii: rc = w.writeASCII(tmp, c, origin, orientation, 8); break;
        case PcdEncoding::Binary: rc = w.writeBinary(tmp, c, origin, orientation); break;
        case PcdEncoding::BinaryCompressed: rc = w.writeBinaryCompressed(tmp, c, origin, orientation); break;
      }
    } catch (const std::exception& e) {
      throw InputError(path + ": cannot write PCD (" + e.what() + ")");
    }
    if (rc < 0) throw InputError(path + ": cannot write PCD file");
  });
}

}  // namespace poegrasp::detail
