// Numbers as text, independent of the C locale (std::to_chars): the one formatter for every file
// WireSculpt writes (JSON is written by nlohmann::json, which is locale-independent too).
#pragma once

#include <string>

namespace ws {

// v rounded to `decimals` (0..17) places, "%.*f" in the C locale; a result that rounds to zero
// is written without a minus sign ("0.00", never "-0.00").
std::string format_fixed(double v, int decimals);

// Appends format_fixed(v, decimals) to out without a temporary string.
void append_fixed(std::string& out, double v, int decimals);

// The shortest text that reads back as exactly v ("0.1", "1e-07", "123456"); -0 is "0".
std::string format_shortest(double v);

// Appends format_shortest(v) to out without a temporary string.
void append_shortest(std::string& out, double v);

}  // namespace ws
