#include <gtest/gtest.h>

#include "es/core/time.hpp"

using es::Nanoseconds;

TEST(ParseSeconds, KeepsEveryNanosecondOfAbsoluteStamps) {
  Nanoseconds t = 0;
  ASSERT_TRUE(es::parse_seconds("1468941032.275531768799", t));
  EXPECT_EQ(t, 1468941032275531769LL);  // the 10th decimal (7) rounds up
  ASSERT_TRUE(es::parse_seconds("1468941032.275531768499", t));
  EXPECT_EQ(t, 1468941032275531768LL);
}

TEST(ParseSeconds, AcceptsShortAndSignedForms) {
  Nanoseconds t = 0;
  ASSERT_TRUE(es::parse_seconds("12", t));
  EXPECT_EQ(t, 12'000'000'000LL);
  ASSERT_TRUE(es::parse_seconds("0.000001", t));
  EXPECT_EQ(t, 1000);
  ASSERT_TRUE(es::parse_seconds(".5", t));
  EXPECT_EQ(t, 500'000'000);
  ASSERT_TRUE(es::parse_seconds("-0.25", t));
  EXPECT_EQ(t, -250'000'000);
}

TEST(ParseSeconds, RejectsAnythingElse) {
  Nanoseconds t = 0;
  for (const char* bad : {"", "-", ".", "1e3", "1.2.3", "abc", "12a", " 1", "1 ", "99999999999999999999"}) {
    EXPECT_FALSE(es::parse_seconds(bad, t)) << bad;
  }
}

TEST(FormatSeconds, RoundTripsThroughParse) {
  for (Nanoseconds t : {0LL, 1LL, 999'999'999LL, 1468941032275531769LL, -1LL, -1'500'000'000LL}) {
    Nanoseconds back = 0;
    ASSERT_TRUE(es::parse_seconds(es::format_seconds(t), back)) << es::format_seconds(t);
    EXPECT_EQ(back, t);
  }
  EXPECT_EQ(es::format_seconds(1'000'000'001LL), "1.000000001");
  EXPECT_EQ(es::format_seconds(-1'500'000'000LL), "-1.500000000");
}
