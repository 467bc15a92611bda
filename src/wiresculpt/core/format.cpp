#include "wiresculpt/core/format.h"

#include <algorithm>
#include <charconv>

namespace ws {

std::string format_fixed(double v, int decimals) {
  std::string s;
  append_fixed(s, v, decimals);
  return s;
}

void append_fixed(std::string& out, double v, int decimals) {
  decimals = std::clamp(decimals, 0, 17);
  char buf[352];  // a double's largest fixed text, 309 digits, plus sign, point and decimals
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  const char* first = buf;
  // "-0.00": a value that rounds to zero is written without its sign.
  if (buf[0] == '-' && std::all_of(buf + 1, r.ptr, [](char c) { return c == '0' || c == '.'; }))
    ++first;
  out.append(first, static_cast<std::size_t>(r.ptr - first));
}

std::string format_shortest(double v) {
  std::string s;
  append_shortest(s, v);
  return s;
}

void append_shortest(std::string& out, double v) {
  if (v == 0.0) v = 0.0;  // -0 -> 0
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

}  // namespace ws
