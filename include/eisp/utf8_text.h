// UTF-8 text that comes from input files: decoding, the control characters a name may not hold,
// and escape_for_terminal, the one escaping every message eisp prints about its input goes through.
// Header-only so that InputError (and eisp_render, which does not link the planner library) can
// use it.
#pragma once

#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>

namespace eisp::utf8 {

// One decoded character: its code point and how many bytes it takes; bytes == 0 when the text at
// that place is not valid UTF-8 (a stray byte, a truncated or overlong sequence, a surrogate, a
// value above U+10FFFF).
struct Decoded {
  char32_t code_point = 0;
  std::size_t bytes = 0;
};

inline Decoded decode_at(std::string_view text, std::size_t at) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  const unsigned char lead = byte(at);
  if (lead < 0x80) return {lead, 1};
  std::size_t length = 0;
  char32_t value = 0, least = 0;
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2, value = lead & 0x1F, least = 0x80;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3, value = lead & 0x0F, least = 0x800;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4, value = lead & 0x07, least = 0x10000;
  } else {
    return {};
  }
  if (at + length > text.size()) return {};
  for (std::size_t i = 1; i < length; ++i) {
    if ((byte(at + i) & 0xC0) != 0x80) return {};
    value = (value << 6) | (byte(at + i) & 0x3F);
  }
  if (value < least || value > 0x10FFFF || (value >= 0xD800 && value <= 0xDFFF)) return {};
  return {value, length};
}

// C0 (U+0000..U+001F), DEL (U+007F) and C1 (U+0080..U+009F): the characters a terminal may act on.
inline bool is_control(char32_t c) {
  return c < 0x20 || (c >= 0x7F && c <= 0x9F);
}

// Invisible characters that change how a terminal lays out the text around them: line and
// paragraph separators and the bidirectional overrides, embeddings and isolates.
inline bool is_layout_control(char32_t c) {
  return c == 0x061C || c == 0x200E || c == 0x200F || c == 0x2028 || c == 0x2029 || (c >= 0x202A && c <= 0x202E) ||
         (c >= 0x2066 && c <= 0x2069);
}

// The text with every control and layout character written as \uXXXX (ESC as \u001b, a newline
// as \u000a) and every byte that is not valid UTF-8 as \xHH; all else is copied. The result holds
// no byte below 0x20 and no DEL, so nothing from an input file reaches the terminal raw. Applying
// it twice gives the same text as once.
inline std::string escape_for_terminal(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  char buffer[16];
  for (std::size_t at = 0; at < text.size();) {
    const Decoded d = decode_at(text, at);
    if (d.bytes == 0) {
      std::snprintf(buffer, sizeof buffer, "\\x%02x", static_cast<unsigned char>(text[at]));
      out += buffer;
      ++at;
      continue;
    }
    if (is_control(d.code_point) || is_layout_control(d.code_point)) {
      std::snprintf(buffer, sizeof buffer, "\\u%04x", static_cast<unsigned>(d.code_point));
      out += buffer;
    } else {
      out.append(text.substr(at, d.bytes));
    }
    at += d.bytes;
  }
  return out;
}

}  // namespace eisp::utf8
