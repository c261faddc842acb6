#include "ply_format.hpp"

#include <algorithm>
#include <cstring>
#include <sstream>

#include "poegrasp/core/error.hpp"
#include "poegrasp/core/io.hpp"

namespace poegrasp::detail {

std::size_t PlyElement::scalarCount() const {
  std::size_t n = 0;
  for (const auto& p : properties) n += p.is_list ? 0 : 1;
  return n;
}

int PlyElement::scalarIndex(const std::string& n) const {
  int k = 0;
  for (const auto& p : properties) {
    if (p.is_list) continue;
    if (p.name == n) return k;
    ++k;
  }
  return -1;
}

const PlyElement* PlyFile::find(const std::string& n) const {
  for (const auto& e : elements)
    if (e.name == n) return &e;
  return nullptr;
}

namespace {

int typeSize(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

double readBinary(const char* p, const std::string& t) {
  auto get = [p](auto v) {
    std::memcpy(&v, p, sizeof(v));
    return static_cast<double>(v);
  };
  if (t == "char" || t == "int8") return get(std::int8_t{});
  if (t == "uchar" || t == "uint8") return get(std::uint8_t{});
  if (t == "short" || t == "int16") return get(std::int16_t{});
  if (t == "ushort" || t == "uint16") return get(std::uint16_t{});
  if (t == "int" || t == "int32") return get(std::int32_t{});
  if (t == "uint" || t == "uint32") return get(std::uint32_t{});
  if (t == "float" || t == "float32") return get(float{});
  return get(double{});
}

/// A list item (a vertex index) as an integer; NaN or out-of-range values are an InputError
/// (casting them would be undefined behaviour).
std::int64_t listItem(double v, const std::string& path, const std::string& element) {
  if (!(v >= -9.0e18 && v <= 9.0e18)) throw InputError(path + ": bad PLY list value in element '" + element + "'");
  return static_cast<std::int64_t>(v);
}

/// A declared element count that the rest of the file cannot hold is refused before anything
/// is allocated for it: every row takes at least one byte (binary) or one character (ascii).
void checkCount(const PlyElement& e, std::size_t bytes_left, const std::string& path) {
  const std::size_t per_row = std::max<std::size_t>(1, e.properties.size());
  if (e.count > bytes_left / per_row)
    throw InputError(path + ": PLY element '" + e.name + "' declares " + std::to_string(e.count) +
                     " rows, more than the file holds (truncated or corrupt)");
}

}  // namespace

PlyFile parsePly(const std::string& path) {
  const std::string data = readFile(path);
  if (data.compare(0, 3, "ply") != 0) throw InputError(path + ": not a PLY file (no 'ply' magic)");
  const std::size_t end = data.find("end_header");
  if (end == std::string::npos) throw InputError(path + ": PLY header has no end_header");
  std::size_t body = data.find('\n', end);
  if (body == std::string::npos) throw InputError(path + ": PLY file ends after its header");
  ++body;
  PlyFile ply;
  std::istringstream header(data.substr(0, end));
  std::string line;
  int line_no = 0;
  while (std::getline(header, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string kw;
    ls >> kw;
    if (kw == "format") {
      ls >> ply.format;
      if (ply.format != "ascii" && ply.format != "binary_little_endian")
        throw InputError(path + ": PLY format '" + ply.format + "' not supported (ascii, binary_little_endian)");
    } else if (kw == "element") {
      PlyElement e;
      long long count = -1;
      ls >> e.name >> count;
      if (count < 0) throw InputError(path + ":" + std::to_string(line_no) + ": bad PLY element line");
      e.count = static_cast<std::size_t>(count);
      ply.elements.push_back(e);
    } else if (kw == "property") {
      if (ply.elements.empty()) throw InputError(path + ":" + std::to_string(line_no) + ": PLY property before any element");
      PlyProperty p;
      std::string t;
      ls >> t;
      if (t == "list") {
        p.is_list = true;
        ls >> p.count_type >> p.type >> p.name;
        if (typeSize(p.count_type) == 0 || typeSize(p.type) == 0)
          throw InputError(path + ":" + std::to_string(line_no) + ": bad PLY list property type");
      } else {
        p.type = t;
        ls >> p.name;
        if (typeSize(p.type) == 0)
          throw InputError(path + ":" + std::to_string(line_no) + ": unknown PLY property type '" + t + "'");
      }
      ply.elements.back().properties.push_back(p);
    }
  }
  if (ply.format.empty()) throw InputError(path + ": PLY header has no format line");
  if (ply.format == "ascii") {
    std::istringstream in(data.substr(body));
    for (auto& e : ply.elements) {
      checkCount(e, data.size() - body, path);
      const std::size_t ns = e.scalarCount();
      e.values.resize(e.count * ns);
      bool has_list = false;
      for (const auto& p : e.properties) has_list |= p.is_list;
      if (has_list) e.lists.resize(e.count);
      for (std::size_t r = 0; r < e.count; ++r) {
        std::size_t k = 0;
        bool first_list = true;
        for (const auto& p : e.properties) {
          if (p.is_list) {
            double c;
            if (!(in >> c)) throw InputError(path + ": PLY data truncated in element '" + e.name + "' row " + std::to_string(r));
            if (!(c >= 0 && c <= 1e6)) throw InputError(path + ": bad PLY list length in element '" + e.name + "'");
            std::vector<std::int64_t> items(static_cast<std::size_t>(c));
            for (auto& it : items) {
              double v;
              if (!(in >> v)) throw InputError(path + ": PLY data truncated in element '" + e.name + "' row " + std::to_string(r));
              it = listItem(v, path, e.name);
            }
            if (first_list) e.lists[r] = std::move(items);
            first_list = false;
          } else {
            std::string tok;
            if (!(in >> tok)) throw InputError(path + ": PLY data truncated in element '" + e.name + "' row " + std::to_string(r));
            e.values[r * ns + k++] = std::strtod(tok.c_str(), nullptr);
          }
        }
      }
    }
  } else {
    std::size_t pos = body;
    auto need = [&](std::size_t n, const PlyElement& e, std::size_t r) {
      if (pos + n > data.size())
        throw InputError(path + ": PLY data truncated in element '" + e.name + "' row " + std::to_string(r) + " of " +
                         std::to_string(e.count));
    };
    for (auto& e : ply.elements) {
      checkCount(e, data.size() - std::min(pos, data.size()), path);
      const std::size_t ns = e.scalarCount();
      e.values.resize(e.count * ns);
      bool has_list = false;
      for (const auto& p : e.properties) has_list |= p.is_list;
      if (has_list) e.lists.resize(e.count);
      for (std::size_t r = 0; r < e.count; ++r) {
        std::size_t k = 0;
        bool first_list = true;
        for (const auto& p : e.properties) {
          if (p.is_list) {
            const int cs = typeSize(p.count_type), is = typeSize(p.type);
            need(cs, e, r);
            const double cd = readBinary(data.data() + pos, p.count_type);
            pos += cs;
            if (!(cd >= 0 && cd <= 1e6)) throw InputError(path + ": bad PLY list length in element '" + e.name + "'");
            const auto c = static_cast<std::size_t>(cd);
            need(c * is, e, r);
            std::vector<std::int64_t> items(c);
            for (auto& it : items) {
              it = listItem(readBinary(data.data() + pos, p.type), path, e.name);
              pos += is;
            }
            if (first_list) e.lists[r] = std::move(items);
            first_list = false;
          } else {
            const int s = typeSize(p.type);
            need(s, e, r);
            e.values[r * ns + k++] = readBinary(data.data() + pos, p.type);
            pos += s;
          }
        }
      }
    }
  }
  return ply;
}

}  // namespace poegrasp::detail
