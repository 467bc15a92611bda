// Numbers as text (core/format.h): the same text as printf in the C locale, whatever locale the
// process runs in, without "-0".
#include "wiresculpt/core/format.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <clocale>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>

namespace ws {
namespace {

std::string printf_fixed(double v, int decimals) {
  char buf[400];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

TEST(Format, FixedIsPrintfInTheCLocale) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-5000.0, 5000.0);
  for (int i = 0; i < 20000; ++i) {
    const double v = u(rng);
    for (int d : {0, 1, 2, 5, 6}) {
      if (std::abs(v) < 0.5 * std::pow(10.0, -d)) continue;  // "-0.0" cases: next test
      EXPECT_EQ(format_fixed(v, d), printf_fixed(v, d)) << v;
    }
  }
  // Exact ties round to even, as printf does: 0.125 -> 0.12, 0.375 -> 0.38.
  EXPECT_EQ(format_fixed(0.125, 2), "0.12");
  EXPECT_EQ(format_fixed(0.375, 2), "0.38");
  EXPECT_EQ(format_fixed(2.5, 0), "2");
  EXPECT_EQ(format_fixed(1e20, 1), "100000000000000000000.0");
}

TEST(Format, NoNegativeZero) {
  EXPECT_EQ(format_fixed(-0.0, 2), "0.00");
  EXPECT_EQ(format_fixed(-0.004, 2), "0.00");
  EXPECT_EQ(format_fixed(-0.005001, 2), "-0.01");
  EXPECT_EQ(format_fixed(-0.4, 0), "0");
  EXPECT_EQ(format_shortest(-0.0), "0");
  EXPECT_EQ(format_shortest(-1.5), "-1.5");
}

TEST(Format, ShortestReadsBackExactly) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  for (int i = 0; i < 20000; ++i) {
    const double v = u(rng) * std::pow(10.0, static_cast<int>(rng() % 20) - 10);
    EXPECT_EQ(std::stod(format_shortest(v)), v);
  }
  EXPECT_EQ(format_shortest(0.1), "0.1");
  EXPECT_EQ(format_shortest(123456.0), "123456");
  EXPECT_EQ(format_shortest(1e-7), "1e-07");
}

TEST(Format, AppendsToWhatIsThere) {
  std::string s = "x=";
  append_fixed(s, 1.005, 2);  // 1.00499999999999989...: rounds down
  s += ' ';
  append_shortest(s, 0.25);
  EXPECT_EQ(s, "x=1.00 0.25");
  EXPECT_EQ(format_fixed(1.0, -3), "1");         // decimals clamped to [0, 17]
  EXPECT_EQ(format_fixed(1.0, 40).size(), 19u);  // "1." and 17 zeros
  EXPECT_EQ(format_fixed(std::numeric_limits<double>::infinity(), 2), "inf");
}

// A locale whose decimal point is a comma: an installed one (de_DE, fr_FR, ...), else one made
// with glibc's localedef from a definition of LC_NUMERIC alone, in a temporary folder that
// LOCPATH points to. Empty when neither works.
std::string set_comma_locale() {
  for (const char* name : {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "fr_FR.utf8"})
    if (std::setlocale(LC_NUMERIC, name)) return name;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("ws_format_locale_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "comma.def") << "LC_NUMERIC\ndecimal_point \"<U002C>\"\n"
                                      "thousands_sep \"<U002E>\"\ngrouping 3;3\nEND LC_NUMERIC\n";
  // -c: write the locale although the other categories are not defined (they stay POSIX's).
  const std::string cmd = "localedef -c -i '" + (dir / "comma.def").string() + "' -f UTF-8 '" +
                          (dir / "xx_COMMA.UTF-8").string() + "' > /dev/null 2>&1";
  [[maybe_unused]] const int rc = std::system(cmd.c_str());  // warns (rc 1) yet writes it
  ::setenv("LOCPATH", dir.c_str(), 1);
  const bool ok = std::setlocale(LC_NUMERIC, "xx_COMMA.UTF-8") != nullptr;
  ::unsetenv("LOCPATH");
  std::filesystem::remove_all(dir);
  return ok ? "xx_COMMA.UTF-8" : "";
}

// Under a locale with a decimal comma, printf writes "1,50"; the formatter still writes "1.50".
TEST(Format, IndependentOfTheLocale) {
  const std::string before = std::setlocale(LC_NUMERIC, nullptr);
  const std::string comma = set_comma_locale();
  if (comma.empty()) {
    std::setlocale(LC_NUMERIC, before.c_str());
    GTEST_SKIP() << "no locale with a decimal comma could be set (glibc's localedef missing?)";
  }
  const std::string printed = printf_fixed(1.5, 2);
  const std::string fixed = format_fixed(1.5, 2), shortest = format_shortest(1.5);
  std::string appended;
  append_fixed(appended, -2.25, 1);
  std::setlocale(LC_NUMERIC, before.c_str());
  EXPECT_EQ(printed, "1,50") << comma;
  EXPECT_EQ(fixed, "1.50");
  EXPECT_EQ(shortest, "1.5");
  EXPECT_EQ(appended, "-2.2");
}

}  // namespace
}  // namespace ws
