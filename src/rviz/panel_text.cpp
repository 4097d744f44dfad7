#include "panel_text.h"

#include <algorithm>
#include <cctype>

#include "yamabico_leg/core/reply.h"

namespace yamabico_leg {
namespace panel {

namespace {

// Parses a positive decimal integer at text[*pos], moving *pos past it.
bool parseInt(std::string_view text, std::size_t* pos, int* value) {
  const std::size_t start = *pos;
  long v = 0;
  while (*pos < text.size() && std::isdigit(static_cast<unsigned char>(text[*pos])) &&
         *pos - start < 9) {
    v = v * 10 + (text[*pos] - '0');
    ++*pos;
  }
  if (*pos == start || v <= 0) return false;
  *value = static_cast<int>(v);
  return true;
}

// How the parser shows one byte of the text in an error (core::shownText).
std::string shownByte(char c) { return core::shownText(std::string_view(&c, 1), 1); }

bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v'; }

}  // namespace

int utf16Length(std::string_view utf8) {
  int units = 0;
  for (std::size_t i = 0; i < utf8.size();) {
    const unsigned char c = static_cast<unsigned char>(utf8[i]);
    std::size_t n = 1;
    if (c >= 0xf0 && c < 0xf8) {
      n = 4;
    } else if (c >= 0xe0) {
      n = c < 0xf0 ? 3 : 1;
    } else if (c >= 0xc0) {
      n = 2;
    }
    bool valid = n > 1 && i + n <= utf8.size();
    for (std::size_t k = 1; valid && k < n; ++k) {
      valid = (static_cast<unsigned char>(utf8[i + k]) & 0xc0) == 0x80;
    }
    if (!valid) n = 1;
    units += n == 4 ? 2 : 1;
    i += n;
  }
  return units;
}

std::optional<TextMark> locateError(std::string_view message, std::string_view text) {
  TextMark mark;
  std::size_t pos = 0;
  if (!parseInt(message, &pos, &mark.line) || pos >= message.size() || message[pos] != ':') {
    return std::nullopt;
  }
  ++pos;
  if (!parseInt(message, &pos, &mark.column) || message.compare(pos, 2, ": ") != 0) {
    return std::nullopt;
  }
  // The byte offset of line:column.
  std::size_t line_start = 0;
  for (int line = 1; line < mark.line; ++line) {
    const std::size_t newline = text.find('\n', line_start);
    if (newline == std::string_view::npos) return std::nullopt;
    line_start = newline + 1;
  }
  const std::size_t line_end = std::min(text.find('\n', line_start), text.size());
  const std::size_t offset = line_start + static_cast<std::size_t>(mark.column - 1);
  if (offset > line_end) return std::nullopt;  // beyond the line: not this text

  // The quoted offending text: after the first ": got '", up to the quote before ", expected"
  // (or the last quote).
  std::string_view quoted;
  const std::size_t got = message.find(": got '", pos);
  if (got != std::string_view::npos) {
    const std::size_t begin = got + 7;
    std::size_t end = message.rfind("', expected ");
    if (end == std::string_view::npos || end < begin) end = message.rfind('\'');
    if (end != std::string_view::npos && end >= begin) quoted = message.substr(begin, end - begin);
  }

  std::size_t length = 0;
  if (!quoted.empty() && offset < text.size()) {
    // As many bytes from the offset as their shown form matches the quote.
    std::size_t matched = 0;
    for (std::size_t i = offset; i < text.size(); ++i) {
      const std::string shown = shownByte(text[i]);
      if (quoted.compare(matched, shown.size(), shown) != 0) break;
      matched += shown.size();
      length = i + 1 - offset;
      if (matched >= quoted.size()) break;
    }
  }
  std::size_t begin = offset;
  if (length == 0) {
    if (offset < line_end && !isBlank(text[offset])) {
      length = 1;  // something else is there: its first character
    } else {
      // The end of the text or of a line: the last non-blank character before it.
      std::size_t i = offset;
      while (i > 0 && isBlank(text[i - 1])) --i;
      if (i == 0) {
        if (text.empty()) return std::nullopt;
        i = 1;
      }
      begin = i - 1;
      length = 1;
    }
  }
  // Extend a single byte to its whole UTF-8 character.
  std::size_t end = begin + length;
  while (end < text.size() && (static_cast<unsigned char>(text[end]) & 0xc0) == 0x80) ++end;
  mark.byte_begin = begin;
  mark.byte_end = end;
  mark.utf16_begin = utf16Length(text.substr(0, begin));
  mark.utf16_end = mark.utf16_begin + utf16Length(text.substr(begin, end - begin));
  return mark;
}

}  // namespace panel
}  // namespace yamabico_leg
