#include "groundstar/render/image.hpp"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "font.hpp"
#include "groundstar/common/error.hpp"

namespace groundstar::render {

Image::Image(int width, int height, Rgb fill) {
  resize(width, height);
  for (std::size_t i = 0; i < data_.size(); i += 3) {
    data_[i] = fill.r;
    data_[i + 1] = fill.g;
    data_[i + 2] = fill.b;
  }
}

void Image::resize(int width, int height) {
  width_ = std::max(width, 0);
  height_ = std::max(height, 0);
  data_.resize(std::size_t(width_) * std::size_t(height_) * 3);
}

void Image::blend(int x, int y, Rgb c, double alpha) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  alpha = std::clamp(alpha, 0.0, 1.0);
  std::uint8_t* p = data_.data() + (std::size_t(y) * std::size_t(width_) + x) * 3;
  const auto mix = [alpha](std::uint8_t under, std::uint8_t over) {
    return static_cast<std::uint8_t>(std::lround(under + (over - under) * alpha));
  };
  p[0] = mix(p[0], c.r);
  p[1] = mix(p[1], c.g);
  p[2] = mix(p[2], c.b);
}

std::string encode_png(const Image& image) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width());
  png.height = static_cast<png_uint_32>(image.height());
  png.format = PNG_FORMAT_RGB;
  const png_int_32 stride = image.width() * 3;
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&png, nullptr, &size, 0, image.bytes().data(), stride, nullptr)) {
    throw std::runtime_error(std::string("libpng: ") + png.message);
  }
  std::string out(size, '\0');
  if (!png_image_write_to_memory(&png, out.data(), &size, 0, image.bytes().data(), stride,
                                 nullptr)) {
    throw std::runtime_error(std::string("libpng: ") + png.message);
  }
  out.resize(size);
  png_image_free(&png);
  return out;
}

Image decode_png(std::string_view bytes) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&png, bytes.data(), bytes.size())) {
    throw InputError(std::string("not a PNG (libpng: ") + png.message + ")");
  }
  png.format = PNG_FORMAT_RGB;
  // The header's size, bounded so a hostile one cannot ask for more than 64 Mpixel.
  constexpr png_uint_32 kMaxPixels = 1u << 26;
  if (png.width == 0 || png.height == 0 || png.width > kMaxPixels / png.height) {
    png_image_free(&png);
    throw InputError("a PNG of " + std::to_string(png.width) + " x " + std::to_string(png.height) +
                     " pixels: at most 64 Mpixel are read");
  }
  Image out(int(png.width), int(png.height));
  if (!png_image_finish_read(&png, nullptr, out.bytes().data(), png_int_32(png.width) * 3,
                             nullptr)) {
    const std::string why = png.message;
    png_image_free(&png);
    throw InputError("a damaged PNG (libpng: " + why + ")");
  }
  return out;
}

void fill_rect(Image& img, int x0, int y0, int x1, int y1, Rgb c, double alpha) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, img.width());
  y1 = std::min(y1, img.height());
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      if (alpha >= 1.0) {
        img.set(x, y, c);
      } else {
        img.blend(x, y, c, alpha);
      }
    }
  }
}

void draw_line(Image& img, double x0, double y0, double x1, double y1, Rgb c, double thickness) {
  // Distance-to-segment coverage over the line's bounding box: anti-aliased, any thickness.
  const double r = std::max(thickness, 1.0) * 0.5;
  const int bx0 = int(std::floor(std::min(x0, x1) - r - 1));
  const int bx1 = int(std::ceil(std::max(x0, x1) + r + 1));
  const int by0 = int(std::floor(std::min(y0, y1) - r - 1));
  const int by1 = int(std::ceil(std::max(y0, y1) + r + 1));
  const double dx = x1 - x0, dy = y1 - y0;
  const double len2 = dx * dx + dy * dy;
  for (int y = std::max(by0, 0); y <= std::min(by1, img.height() - 1); ++y) {
    for (int x = std::max(bx0, 0); x <= std::min(bx1, img.width() - 1); ++x) {
      const double px = x + 0.5 - x0, py = y + 0.5 - y0;
      const double t = len2 > 0 ? std::clamp((px * dx + py * dy) / len2, 0.0, 1.0) : 0.0;
      const double ex = px - t * dx, ey = py - t * dy;
      const double d = std::sqrt(ex * ex + ey * ey);
      const double cover = std::clamp(r + 0.5 - d, 0.0, 1.0);
      if (cover > 0) img.blend(x, y, c, cover);
    }
  }
}

void draw_dashed_line(Image& img, double x0, double y0, double x1, double y1, Rgb c,
                      double thickness, double dash) {
  const double len = std::hypot(x1 - x0, y1 - y0);
  if (len <= 0 || dash <= 0) return;
  for (double s = 0; s < len; s += 2 * dash) {
    const double e = std::min(s + dash, len);
    draw_line(img, x0 + (x1 - x0) * s / len, y0 + (y1 - y0) * s / len, x0 + (x1 - x0) * e / len,
              y0 + (y1 - y0) * e / len, c, thickness);
  }
}

void draw_text(Image& img, int x, int y, std::string_view text, Rgb c, int scale) {
  scale = std::max(scale, 1);
  int cx = x, cy = y;
  for (const char ch : text) {
    if (ch == '\n') {
      cx = x;
      cy += font::kCellH * scale;
      continue;
    }
    const auto& g = font::glyph(ch);
    for (int col = 0; col < font::kGlyphW; ++col) {
      for (int row = 0; row < font::kGlyphH; ++row) {
        if ((g[std::size_t(col)] >> row) & 1) {
          fill_rect(img, cx + col * scale, cy + row * scale, cx + (col + 1) * scale,
                    cy + (row + 1) * scale, c);
        }
      }
    }
    cx += font::kCellW * scale;
  }
}

int text_width(std::string_view text, int scale) {
  std::size_t longest = 0, cur = 0;
  for (const char ch : text) {
    cur = ch == '\n' ? 0 : cur + 1;
    longest = std::max(longest, cur);
  }
  return int(longest) * font::kCellW * std::max(scale, 1);
}

int text_height(std::string_view text, int scale) {
  const int lines = 1 + int(std::count(text.begin(), text.end(), '\n'));
  return lines * font::kCellH * std::max(scale, 1);
}

void draw_label(Image& img, int x, int y, std::string_view text, Rgb fg, Rgb bg, int scale,
                double bg_alpha) {
  const int pad = 2 * std::max(scale, 1);
  fill_rect(img, x - pad, y - pad, x + text_width(text, scale) + pad,
            y + text_height(text, scale) + pad / 2, bg, bg_alpha);
  draw_text(img, x, y, text, fg, scale);
}

std::uint64_t hash_pixels(const Image& img) {
  std::uint64_t h = 1469598103934665603ull;
  for (const std::uint8_t b : img.bytes()) {
    h ^= b;
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace groundstar::render
