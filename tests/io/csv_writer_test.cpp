// The trace CSV prints every value as C's printf "%.10g" does (the format files written
// before std::to_chars replaced fmt here): the same bytes for the same trace.

#include "airsusp/io/csv_writer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace airsusp {
namespace {

std::string printf_10g(double v) {
  char text[64];
  std::snprintf(text, sizeof text, "%.10g", v);
  return text;
}

TEST(TraceCsv, ValuesAreThoseOfPrintfTenSignificantDigits) {
  std::vector<double> values = {0.0,
                                1.0,
                                -1.0,
                                0.1,
                                1e-5,
                                1.23456789012e-5,
                                9.9999999995e-5,  // rounds up across the %g exponent switch
                                123456.789,
                                9999999999.5,  // rounds up to 1e+10
                                1e10,
                                1e100,
                                -3.5e-300,
                                std::numeric_limits<double>::min(),
                                std::numeric_limits<double>::denorm_min(),
                                std::numeric_limits<double>::max(),
                                0.5,
                                2.5e-7,
                                500000.0};
  std::mt19937_64 random(20261216);
  std::uniform_real_distribution<double> mantissa(-10.0, 10.0);
  std::uniform_int_distribution<int> exponent(-12, 12);
  for (int i = 0; i < 20000; ++i)
    values.push_back(mantissa(random) * std::pow(10.0, exponent(random)));

  sim::Trace trace({"v"});
  for (double v : values) trace.append(std::span<const double>(&v, 1));
  const std::string csv = io::trace_to_csv(trace, "");
  std::string expected = "v\n";
  for (double v : values) expected += printf_10g(v) + "\n";
  EXPECT_EQ(csv, expected);
}

TEST(TraceCsv, NegativeZeroPrintsAsZeroAndTheCommentComesFirst) {
  sim::Trace trace({"t_s", "x_m"});
  const double row[2] = {-0.0, 2.0};
  trace.append(row);
  EXPECT_EQ(io::trace_to_csv(trace, "a run"), "# a run\nt_s,x_m\n0,2\n");
}

}  // namespace
}  // namespace airsusp
