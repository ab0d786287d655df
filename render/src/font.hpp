#pragma once
// Private: a 5x7 bitmap font for printable ASCII (0x20..0x7e), five column bytes per glyph,
// bit 0 the top row.

#include <array>
#include <cstdint>

namespace groundstar::render::font {

inline constexpr int kGlyphW = 5, kGlyphH = 7, kCellW = 6, kCellH = 8;
/// The glyph of `c` ('?' for anything outside printable ASCII).
const std::array<std::uint8_t, 5>& glyph(char c);

}  // namespace groundstar::render::font
