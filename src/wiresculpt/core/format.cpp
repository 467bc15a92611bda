#include "wiresculpt/core/format.h"

#include <algorithm>
#include <charconv>

namespace ws {

std::string format_fixed(double v, int decimals) {
  decimals = std::clamp(decimals, 0, 17);
  char buf[352];  // a double's largest fixed text, 309 digits, plus sign, point and decimals
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  std::string s(buf, r.ptr);
  if (!s.empty() && s.front() == '-' && s.find_first_not_of("-0.") == std::string::npos)
    s.erase(0, 1);
  return s;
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
