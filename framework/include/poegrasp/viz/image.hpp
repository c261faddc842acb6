// RGB images for the headless pictures of `poegrasp render` and `plot-model`: 8-bit sRGB pixels,
// PNG encoding and decoding (zlib), a tiny built-in bitmap font for captions and axis labels.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace poegrasp::viz {

struct Color {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Color& o) const { return r == o.r && g == o.g && b == o.b; }
  bool operator!=(const Color& o) const { return !(*this == o); }
  /// This colour scaled by `s` (clamped to [0, 255]).
  Color scaled(double s) const;
  /// (1 - t) * this + t * other.
  Color mixed(const Color& other, double t) const;
};

/// Colours used by the pictures (also the viewer's defaults), so that tests can look for them.
namespace palette {
inline constexpr Color kBackground{255, 255, 255};
inline constexpr Color kHand{70, 110, 200};
inline constexpr Color kGhostHand{175, 190, 225};
inline constexpr Color kCloud{40, 40, 40};
inline constexpr Color kMesh{205, 170, 120};
inline constexpr Color kPath{220, 40, 40};
inline constexpr Color kText{0, 0, 0};
inline constexpr Color kTable{235, 235, 235};
/// A colour of a categorical palette (grasp types in plots), cycling.
Color category(int i);
}  // namespace palette

/// A row-major RGB image.
class Image {
 public:
  Image() = default;
  Image(int width, int height, Color fill = palette::kBackground);
  int width() const { return width_; }
  int height() const { return height_; }
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  Color at(int x, int y) const;
  void set(int x, int y, Color c);  ///< ignored outside the image
  void fillRect(int x0, int y0, int w, int h, Color c);  ///< clipped
  /// Copies `src` with its top-left corner at (x0, y0), clipped.
  void blit(const Image& src, int x0, int y0);
  const std::vector<std::uint8_t>& rgb() const { return rgb_; }

 private:
  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> rgb_;
};

/// PNG bytes (8-bit RGB, zlib-compressed, filter chosen per row).
std::string encodePng(const Image& image);
/// Writes a PNG atomically (InputError naming the path if it cannot be written).
void savePng(const std::string& path, const Image& image);
/// Decodes a non-interlaced 8-bit grey, grey+alpha, RGB or RGBA PNG (alpha composited on white);
/// InputError naming `source` for anything else or a corrupt file.
Image decodePng(const std::string& bytes, const std::string& source = "<png>");
Image loadPng(const std::string& path);

/// The built-in font: 5 x 7 pixel glyphs in a 6 x 9 cell, printable ASCII (others drawn as '?').
inline constexpr int kGlyphWidth = 6, kGlyphHeight = 9;
/// Draws `text` with its top-left corner at (x, y), each font pixel `scale` x `scale` pixels.
void drawText(Image& image, int x, int y, const std::string& text, Color color, int scale = 1);
/// Text drawn turned 90 deg counter-clockwise (reading bottom to top), its bottom-left at (x, y).
void drawTextVertical(Image& image, int x, int y, const std::string& text, Color color, int scale = 1);
int textWidth(const std::string& text, int scale = 1);

}  // namespace poegrasp::viz
