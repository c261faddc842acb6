// RGB images, PNG encoding/decoding with zlib, and the built-in 5 x 7 bitmap font.
#include "poegrasp/viz/image.hpp"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "poegrasp/core/error.hpp"
#include "poegrasp/core/io.hpp"

namespace poegrasp::viz {

namespace {
std::uint8_t clampByte(double v) { return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L)); }
}  // namespace

Color Color::scaled(double s) const { return {clampByte(r * s), clampByte(g * s), clampByte(b * s)}; }
Color Color::mixed(const Color& o, double t) const {
  return {clampByte(r + (o.r - r) * t), clampByte(g + (o.g - g) * t), clampByte(b + (o.b - b) * t)};
}

Color palette::category(int i) {
  // Tableau-10: distinguishable, and none of them is the hand's or the background's colour.
  static constexpr std::array<Color, 10> c{{{31, 119, 180}, {255, 127, 14}, {44, 160, 44}, {214, 39, 40},
                                            {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {127, 127, 127},
                                            {188, 189, 34}, {23, 190, 207}}};
  return c[static_cast<std::size_t>(((i % 10) + 10) % 10)];
}

Image::Image(int width, int height, Color fill) : width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
    throw InputError("image size " + std::to_string(width) + " x " + std::to_string(height) +
                     " is out of range (1 to 16384 pixels each way)");
  rgb_.resize(static_cast<std::size_t>(width) * height * 3);
  for (std::size_t i = 0; i < rgb_.size(); i += 3) {
    rgb_[i] = fill.r;
    rgb_[i + 1] = fill.g;
    rgb_[i + 2] = fill.b;
  }
}

Color Image::at(int x, int y) const {
  if (!inside(x, y)) throw InternalError("Image::at outside the image");
  const std::size_t i = (static_cast<std::size_t>(y) * width_ + x) * 3;
  return {rgb_[i], rgb_[i + 1], rgb_[i + 2]};
}

void Image::set(int x, int y, Color c) {
  if (!inside(x, y)) return;
  const std::size_t i = (static_cast<std::size_t>(y) * width_ + x) * 3;
  rgb_[i] = c.r;
  rgb_[i + 1] = c.g;
  rgb_[i + 2] = c.b;
}

void Image::fillRect(int x0, int y0, int w, int h, Color c) {
  for (int y = std::max(0, y0); y < std::min(height_, y0 + h); ++y)
    for (int x = std::max(0, x0); x < std::min(width_, x0 + w); ++x) set(x, y, c);
}

void Image::blit(const Image& src, int x0, int y0) {
  for (int y = 0; y < src.height(); ++y)
    for (int x = 0; x < src.width(); ++x)
      if (inside(x0 + x, y0 + y)) set(x0 + x, y0 + y, src.at(x, y));
}

// ---- PNG ----------------------------------------------------------------------------------

namespace {

void put32(std::string& s, std::uint32_t v) {
  for (int k = 3; k >= 0; --k) s.push_back(static_cast<char>((v >> (8 * k)) & 0xFF));
}
std::uint32_t get32(const unsigned char* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) | p[3];
}

void chunk(std::string& out, const char* type, const std::string& data) {
  put32(out, static_cast<std::uint32_t>(data.size()));
  std::string body(type, 4);
  body += data;
  out += body;
  put32(out, static_cast<std::uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(body.data()), body.size())));
}

const char kSignature[] = "\x89PNG\r\n\x1a\n";

int paeth(int a, int b, int c) {
  const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}

}  // namespace

std::string encodePng(const Image& image) {
  const int w = image.width(), h = image.height();
  const std::size_t stride = static_cast<std::size_t>(w) * 3;
  const auto& px = image.rgb();
  // Per row, the filter with the smallest sum of absolute residuals (the usual heuristic): the
  // pictures are large flat areas, which the Sub and Up filters turn into runs of zeros.
  std::string raw;
  raw.reserve((stride + 1) * h);
  std::vector<std::uint8_t> best(stride), cand(stride);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* row = px.data() + y * stride;
    const std::uint8_t* up = y > 0 ? row - stride : nullptr;
    long best_score = -1;
    int best_filter = 0;
    for (int f = 0; f < 5; ++f) {
      long score = 0;
      for (std::size_t i = 0; i < stride; ++i) {
        const int a = i >= 3 ? row[i - 3] : 0, b = up ? up[i] : 0, c = (up && i >= 3) ? up[i - 3] : 0;
        int pred = 0;
        if (f == 1) pred = a;
        else if (f == 2) pred = b;
        else if (f == 3) pred = (a + b) / 2;
        else if (f == 4) pred = paeth(a, b, c);
        cand[i] = static_cast<std::uint8_t>(row[i] - pred);
        score += std::abs(static_cast<int>(static_cast<std::int8_t>(cand[i])));
      }
      if (best_score < 0 || score < best_score) {
        best_score = score;
        best_filter = f;
        best.swap(cand);
      }
    }
    raw.push_back(static_cast<char>(best_filter));
    raw.append(reinterpret_cast<const char*>(best.data()), stride);
  }
  uLongf zsize = compressBound(raw.size());
  std::string z(zsize, '\0');
  if (compress2(reinterpret_cast<Bytef*>(z.data()), &zsize, reinterpret_cast<const Bytef*>(raw.data()), raw.size(), 9) !=
      Z_OK)
    throw InternalError("PNG: zlib compression failed");
  z.resize(zsize);

  std::string out(kSignature, 8);
  std::string ihdr;
  put32(ihdr, static_cast<std::uint32_t>(w));
  put32(ihdr, static_cast<std::uint32_t>(h));
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);  // 8-bit, RGB, deflate, adaptive filters, no interlace
  chunk(out, "IHDR", ihdr);
  chunk(out, "IDAT", z);
  chunk(out, "IEND", "");
  return out;
}

void savePng(const std::string& path, const Image& image) { writeFileAtomic(path, encodePng(image)); }

Image decodePng(const std::string& bytes, const std::string& source) {
  auto bad = [&](const std::string& what) { return InputError(source + ": not a PNG this reader supports: " + what); };
  if (bytes.size() < 8 || bytes.compare(0, 8, std::string(kSignature, 8)) != 0) throw bad("no PNG signature");
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  std::size_t pos = 8;
  int w = 0, h = 0, channels = 0;
  std::string z;
  bool ended = false;
  while (pos + 12 <= bytes.size() && !ended) {
    const std::uint32_t len = get32(p + pos);
    if (pos + 12 + len > bytes.size()) throw bad("truncated chunk");
    const std::string type(bytes, pos + 4, 4);
    const unsigned char* d = p + pos + 8;
    if (type == "IHDR") {
      if (len != 13) throw bad("bad IHDR");
      w = static_cast<int>(get32(d));
      h = static_cast<int>(get32(d + 4));
      const int depth = d[8], colour = d[9], interlace = d[12];
      if (depth != 8) throw bad("bit depth " + std::to_string(depth) + " (only 8)");
      if (interlace != 0) throw bad("interlaced");
      switch (colour) {
        case 0: channels = 1; break;
        case 2: channels = 3; break;
        case 4: channels = 2; break;
        case 6: channels = 4; break;
        default: throw bad("colour type " + std::to_string(colour) + " (palette images are not read)");
      }
    } else if (type == "IDAT") {
      z.append(reinterpret_cast<const char*>(d), len);
    } else if (type == "IEND") {
      ended = true;
    }
    pos += 12 + len;
  }
  if (channels == 0 || w <= 0 || h <= 0) throw bad("no IHDR");
  const std::size_t stride = static_cast<std::size_t>(w) * channels;
  std::string raw((stride + 1) * h, '\0');
  uLongf rsize = raw.size();
  if (uncompress(reinterpret_cast<Bytef*>(raw.data()), &rsize, reinterpret_cast<const Bytef*>(z.data()), z.size()) !=
          Z_OK ||
      rsize != raw.size())
    throw bad("corrupt image data");
  std::vector<std::uint8_t> cur(stride), prev(stride, 0);
  Image img(w, h);
  for (int y = 0; y < h; ++y) {
    const auto* row = reinterpret_cast<const std::uint8_t*>(raw.data()) + y * (stride + 1);
    const int f = row[0];
    if (f > 4) throw bad("unknown row filter");
    for (std::size_t i = 0; i < stride; ++i) {
      const int a = i >= std::size_t(channels) ? cur[i - channels] : 0, b = prev[i],
                c = i >= std::size_t(channels) ? prev[i - channels] : 0;
      int pred = 0;
      if (f == 1) pred = a;
      else if (f == 2) pred = b;
      else if (f == 3) pred = (a + b) / 2;
      else if (f == 4) pred = paeth(a, b, c);
      cur[i] = static_cast<std::uint8_t>(row[1 + i] + pred);
    }
    for (int x = 0; x < w; ++x) {
      const std::uint8_t* q = cur.data() + static_cast<std::size_t>(x) * channels;
      Color col;
      double alpha = 1.0;
      if (channels <= 2) col = {q[0], q[0], q[0]};
      else col = {q[0], q[1], q[2]};
      if (channels == 2) alpha = q[1] / 255.0;
      if (channels == 4) alpha = q[3] / 255.0;
      img.set(x, y, Color{255, 255, 255}.mixed(col, alpha));
    }
    prev.swap(cur);
  }
  return img;
}

Image loadPng(const std::string& path) { return decodePng(readFile(path), path); }

// ---- font ---------------------------------------------------------------------------------

namespace {
// The classic 5 x 7 LCD font, printable ASCII from ' ': five columns per glyph, bit 0 at the top.
constexpr std::uint8_t kFont[95][5] = {
    {0x00, 0x00, 0x00, 0x00, 0x00}, {0x00, 0x00, 0x5F, 0x00, 0x00}, {0x00, 0x07, 0x00, 0x07, 0x00},
    {0x14, 0x7F, 0x14, 0x7F, 0x14}, {0x24, 0x2A, 0x7F, 0x2A, 0x12}, {0x23, 0x13, 0x08, 0x64, 0x62},
    {0x36, 0x49, 0x55, 0x22, 0x50}, {0x00, 0x05, 0x03, 0x00, 0x00}, {0x00, 0x1C, 0x22, 0x41, 0x00},
    {0x00, 0x41, 0x22, 0x1C, 0x00}, {0x08, 0x2A, 0x1C, 0x2A, 0x08}, {0x08, 0x08, 0x3E, 0x08, 0x08},
    {0x00, 0x50, 0x30, 0x00, 0x00}, {0x08, 0x08, 0x08, 0x08, 0x08}, {0x00, 0x60, 0x60, 0x00, 0x00},
    {0x20, 0x10, 0x08, 0x04, 0x02}, {0x3E, 0x51, 0x49, 0x45, 0x3E}, {0x00, 0x42, 0x7F, 0x40, 0x00},
    {0x42, 0x61, 0x51, 0x49, 0x46}, {0x21, 0x41, 0x45, 0x4B, 0x31}, {0x18, 0x14, 0x12, 0x7F, 0x10},
    {0x27, 0x45, 0x45, 0x45, 0x39}, {0x3C, 0x4A, 0x49, 0x49, 0x30}, {0x01, 0x71, 0x09, 0x05, 0x03},
    {0x36, 0x49, 0x49, 0x49, 0x36}, {0x06, 0x49, 0x49, 0x29, 0x1E}, {0x00, 0x36, 0x36, 0x00, 0x00},
    {0x00, 0x56, 0x36, 0x00, 0x00}, {0x08, 0x14, 0x22, 0x41, 0x00}, {0x14, 0x14, 0x14, 0x14, 0x14},
    {0x00, 0x41, 0x22, 0x14, 0x08}, {0x02, 0x01, 0x51, 0x09, 0x06}, {0x32, 0x49, 0x79, 0x41, 0x3E},
    {0x7E, 0x11, 0x11, 0x11, 0x7E}, {0x7F, 0x49, 0x49, 0x49, 0x36}, {0x3E, 0x41, 0x41, 0x41, 0x22},
    {0x7F, 0x41, 0x41, 0x22, 0x1C}, {0x7F, 0x49, 0x49, 0x49, 0x41}, {0x7F, 0x09, 0x09, 0x01, 0x01},
    {0x3E, 0x41, 0x41, 0x51, 0x32}, {0x7F, 0x08, 0x08, 0x08, 0x7F}, {0x00, 0x41, 0x7F, 0x41, 0x00},
    {0x20, 0x40, 0x41, 0x3F, 0x01}, {0x7F, 0x08, 0x14, 0x22, 0x41}, {0x7F, 0x40, 0x40, 0x40, 0x40},
    {0x7F, 0x02, 0x04, 0x02, 0x7F}, {0x7F, 0x04, 0x08, 0x10, 0x7F}, {0x3E, 0x41, 0x41, 0x41, 0x3E},
    {0x7F, 0x09, 0x09, 0x09, 0x06}, {0x3E, 0x41, 0x51, 0x21, 0x5E}, {0x7F, 0x09, 0x19, 0x29, 0x46},
    {0x46, 0x49, 0x49, 0x49, 0x31}, {0x01, 0x01, 0x7F, 0x01, 0x01}, {0x3F, 0x40, 0x40, 0x40, 0x3F},
    {0x1F, 0x20, 0x40, 0x20, 0x1F}, {0x7F, 0x20, 0x18, 0x20, 0x7F}, {0x63, 0x14, 0x08, 0x14, 0x63},
    {0x03, 0x04, 0x78, 0x04, 0x03}, {0x61, 0x51, 0x49, 0x45, 0x43}, {0x00, 0x7F, 0x41, 0x41, 0x00},
    {0x02, 0x04, 0x08, 0x10, 0x20}, {0x00, 0x41, 0x41, 0x7F, 0x00}, {0x04, 0x02, 0x01, 0x02, 0x04},
    {0x40, 0x40, 0x40, 0x40, 0x40}, {0x00, 0x01, 0x02, 0x04, 0x00}, {0x20, 0x54, 0x54, 0x54, 0x78},
    {0x7F, 0x48, 0x44, 0x44, 0x38}, {0x38, 0x44, 0x44, 0x44, 0x20}, {0x38, 0x44, 0x44, 0x48, 0x7F},
    {0x38, 0x54, 0x54, 0x54, 0x18}, {0x08, 0x7E, 0x09, 0x01, 0x02}, {0x0C, 0x52, 0x52, 0x52, 0x3E},
    {0x7F, 0x08, 0x04, 0x04, 0x78}, {0x00, 0x44, 0x7D, 0x40, 0x00}, {0x20, 0x40, 0x44, 0x3D, 0x00},
    {0x7F, 0x10, 0x28, 0x44, 0x00}, {0x00, 0x41, 0x7F, 0x40, 0x00}, {0x7C, 0x04, 0x18, 0x04, 0x78},
    {0x7C, 0x08, 0x04, 0x04, 0x78}, {0x38, 0x44, 0x44, 0x44, 0x38}, {0x7C, 0x14, 0x14, 0x14, 0x08},
    {0x08, 0x14, 0x14, 0x18, 0x7C}, {0x7C, 0x08, 0x04, 0x04, 0x08}, {0x48, 0x54, 0x54, 0x54, 0x20},
    {0x04, 0x3F, 0x44, 0x40, 0x20}, {0x3C, 0x40, 0x40, 0x20, 0x7C}, {0x1C, 0x20, 0x40, 0x20, 0x1C},
    {0x3C, 0x40, 0x30, 0x40, 0x3C}, {0x44, 0x28, 0x10, 0x28, 0x44}, {0x0C, 0x50, 0x50, 0x50, 0x3C},
    {0x44, 0x64, 0x54, 0x4C, 0x44}, {0x00, 0x08, 0x36, 0x41, 0x00}, {0x00, 0x00, 0x7F, 0x00, 0x00},
    {0x00, 0x41, 0x36, 0x08, 0x00}, {0x10, 0x08, 0x08, 0x10, 0x08}};

const std::uint8_t* glyph(char ch) {
  const int c = static_cast<unsigned char>(ch);
  return kFont[(c >= 32 && c < 127) ? c - 32 : '?' - 32];
}
}  // namespace

void drawText(Image& image, int x, int y, const std::string& text, Color color, int scale) {
  for (std::size_t k = 0; k < text.size(); ++k) {
    const std::uint8_t* g = glyph(text[k]);
    const int gx = x + static_cast<int>(k) * kGlyphWidth * scale;
    for (int col = 0; col < 5; ++col)
      for (int row = 0; row < 7; ++row)
        if (g[col] & (1 << row)) image.fillRect(gx + col * scale, y + (row + 1) * scale, scale, scale, color);
  }
}

void drawTextVertical(Image& image, int x, int y, const std::string& text, Color color, int scale) {
  // Glyph pixel (col, row) of character k goes to (x + row + 1, y - k * cell - col): turned 90 deg CCW.
  for (std::size_t k = 0; k < text.size(); ++k) {
    const std::uint8_t* g = glyph(text[k]);
    const int gy = y - static_cast<int>(k) * kGlyphWidth * scale;
    for (int col = 0; col < 5; ++col)
      for (int row = 0; row < 7; ++row)
        if (g[col] & (1 << row)) image.fillRect(x + (row + 1) * scale, gy - (col + 1) * scale, scale, scale, color);
  }
}

int textWidth(const std::string& text, int scale) { return static_cast<int>(text.size()) * kGlyphWidth * scale; }

}  // namespace poegrasp::viz
