// number_text(v) (common/number_text.hpp): the shortest text that reads back as exactly v, the
// form every refusal quotes a value in. References: strtod (the C library's own reader) and
// printf's %.17g, which always round-trips and so bounds the shortest text's length.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>

#include "tubempc/common/number_text.hpp"
#include "tubempc/qp/stage_qp.hpp"

using namespace tubempc;

namespace {
std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}
double from_bits(std::uint64_t b) {
  double v;
  std::memcpy(&v, &b, sizeof v);
  return v;
}
}  // namespace

TEST(NumberText, QuotesTheValuesAUserWrites) {
  EXPECT_EQ(number_text(12), "12");
  EXPECT_EQ(number_text(-0.5), "-0.5");
  EXPECT_EQ(number_text(0.1), "0.1");
  EXPECT_EQ(number_text(0.005), "0.005");
  EXPECT_EQ(number_text(-1e-7), "-1e-07");
  EXPECT_EQ(number_text(1e13), "1e+13");
  EXPECT_EQ(number_text(0.0), "0");
  EXPECT_EQ(number_text(-0.0), "-0");
  EXPECT_EQ(number_text(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(number_text(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(number_text(-std::numeric_limits<double>::infinity()), "-inf");
}

// Every finite double reads back bit for bit and is no longer than %.17g's text. The double is
// built from its fields: a third of the draws subnormal (exponent field 0), a third in the
// largest binade (2046), a third at any exponent; the mantissa uniform over its 52 bits.
RC_GTEST_PROP(NumberText, EveryFiniteDoubleReadsBackExactlyAndNoLongerThanSeventeenDigits, ()) {
  const std::uint64_t sign = *rc::gen::inRange<std::uint64_t>(0, 2);
  const std::uint64_t exponent = *rc::gen::oneOf(rc::gen::just<std::uint64_t>(0), rc::gen::just<std::uint64_t>(2046),
                                                 rc::gen::inRange<std::uint64_t>(0, 2047));
  const std::uint64_t mantissa = *rc::gen::inRange<std::uint64_t>(0, std::uint64_t(1) << 52);
  const double v = from_bits(sign << 63 | exponent << 52 | mantissa);
  RC_CLASSIFY(std::fpclassify(v) == FP_SUBNORMAL || v == 0, "subnormal or zero");
  RC_CLASSIFY(std::abs(v) > 1e307, "above 1e307");
  const std::string text = number_text(v);
  RC_ASSERT(bits(std::strtod(text.c_str(), nullptr)) == bits(v));
  char g17[40];
  std::snprintf(g17, sizeof g17, "%.17g", v);
  RC_ASSERT(text.size() <= std::strlen(g17));
}

// Values a person types: a short decimal mantissa times a power of ten. Their text is the value
// itself, so a refusal of "-1e-9" never reads "-0.000000".
RC_GTEST_PROP(NumberText, ATypedDecimalReadsBackAsItsOwnValue, ()) {
  const int mantissa = *rc::gen::inRange(-99999, 100000);
  const int exponent = *rc::gen::inRange(-15, 16);
  char typed[40];
  std::snprintf(typed, sizeof typed, "%de%d", mantissa, exponent);
  const double v = std::strtod(typed, nullptr);
  const std::string text = number_text(v);
  RC_ASSERT(std::strtod(text.c_str(), nullptr) == v);
  // At most the mantissa's digits (5), sign, point, 'e', exponent sign and three digits.
  RC_ASSERT(text.size() <= 13u);
}

// The program's own refusals quote the value this way (stage_qp.cpp is one of the files that
// used std::to_string, which printed "-0.000000" here).
TEST(NumberText, AnOptionsRefusalQuotesTheValueItRefuses) {
  StageQpOptions o;
  o.primal_tolerance = -1e-9;
  std::string why;
  ASSERT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "primal_tolerance = -1e-09 must be positive and finite");
  o = StageQpOptions();
  o.dependency_tolerance = 1.25;
  ASSERT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "dependency_tolerance = 1.25 must lie in (0, 1)");
}
