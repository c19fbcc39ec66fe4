// Whether text is well-formed UTF-8: every string of a config, a campaign spec or a fault
// schedule goes into JSON (nlohmann-json throws on anything else) and into reports.
#ifndef BIOFORAGE_CORE_UTIL_UTF8_H_
#define BIOFORAGE_CORE_UTIL_UTF8_H_

#include <cstdint>
#include <string>

namespace bioforage {

// Whether `s` is well-formed UTF-8 (no overlong forms, surrogates or code points past U+10FFFF).
inline bool ValidUtf8(const std::string& s) {
  static constexpr uint32_t kMin[] = {0, 0x80, 0x800, 0x10000};
  size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    size_t n = 0;  // continuation bytes
    uint32_t cp = c;
    if (c >= 0xF0 && c < 0xF8) {
      n = 3, cp = c & 0x07;
    } else if (c >= 0xE0 && c < 0xF0) {
      n = 2, cp = c & 0x0F;
    } else if (c >= 0xC0 && c < 0xE0) {
      n = 1, cp = c & 0x1F;
    } else if (c >= 0x80) {
      return false;
    }
    if (n >= s.size() - i) return false;
    for (size_t k = 1; k <= n; ++k) {
      const auto d = static_cast<unsigned char>(s[i + k]);
      if ((d & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (d & 0x3F);
    }
    if (cp < kMin[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += n + 1;
  }
  return true;
}

}  // namespace bioforage

#endif  // BIOFORAGE_CORE_UTIL_UTF8_H_
