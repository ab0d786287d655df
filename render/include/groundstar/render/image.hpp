#pragma once
// RGB images (8 bits a channel, rows top to bottom), PNG encoding, and the few 2D drawing
// primitives the overlays and plots need: rectangles, lines, text from a built-in 5x7 font.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace groundstar::render {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

class Image {
 public:
  Image() = default;
  Image(int width, int height, Rgb fill = {255, 255, 255});

  int width() const { return width_; }
  int height() const { return height_; }
  /// Row-major RGB bytes, row 0 at the top.
  const std::vector<std::uint8_t>& bytes() const { return data_; }
  std::vector<std::uint8_t>& bytes() { return data_; }
  void resize(int width, int height);

  Rgb at(int x, int y) const {
    const std::uint8_t* p = data_.data() + (std::size_t(y) * std::size_t(width_) + x) * 3;
    return {p[0], p[1], p[2]};
  }
  void set(int x, int y, Rgb c) {
    if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
    std::uint8_t* p = data_.data() + (std::size_t(y) * std::size_t(width_) + x) * 3;
    p[0] = c.r;
    p[1] = c.g;
    p[2] = c.b;
  }
  /// Blends `c` over the pixel with opacity `alpha` in [0, 1]; clipped.
  void blend(int x, int y, Rgb c, double alpha);

 private:
  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> data_;
};

/// PNG file contents (8-bit RGB). Throws std::runtime_error if libpng fails.
[[nodiscard]] std::string encode_png(const Image& image);
/// The image in PNG file contents (any colour type libpng reads, as 8-bit RGB; alpha is
/// composited over black). Throws InputError naming libpng's complaint when `png` is not a
/// PNG, is damaged or is larger than 64 Mpixel.
[[nodiscard]] Image decode_png(std::string_view png);

// --- 2D drawing (clipped to the image) ---

void fill_rect(Image& img, int x0, int y0, int x1, int y1, Rgb c, double alpha = 1.0);
/// A line `thickness` pixels wide between two points (pixel coordinates, may be fractional).
void draw_line(Image& img, double x0, double y0, double x1, double y1, Rgb c,
               double thickness = 1.0);
/// A dashed line: `dash` pixels on, `dash` off.
void draw_dashed_line(Image& img, double x0, double y0, double x1, double y1, Rgb c,
                      double thickness, double dash);

/// Text from the built-in 5x7 font (printable ASCII; others draw as '?'), each font pixel
/// `scale` x `scale` image pixels, top-left corner at (x, y). '\n' starts a new line.
void draw_text(Image& img, int x, int y, std::string_view text, Rgb c, int scale = 1);
/// The size draw_text covers: 6 x 8 font cells (glyph plus spacing) per character.
[[nodiscard]] int text_width(std::string_view text, int scale = 1);
[[nodiscard]] int text_height(std::string_view text, int scale = 1);
/// draw_text on a translucent box, for overlays readable over any background.
void draw_label(Image& img, int x, int y, std::string_view text, Rgb fg, Rgb bg, int scale = 1,
                double bg_alpha = 0.7);

/// FNV-1a 64 of the pixel bytes, for comparing frames.
[[nodiscard]] std::uint64_t hash_pixels(const Image& img);

}  // namespace groundstar::render
