#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <type_traits>

#include "es/core/error.hpp"
#include "es/core/text_file.hpp"

namespace {

std::string write_temp(const std::string& name, const std::string& content) {
  const auto path = std::filesystem::temp_directory_path() / ("es_test_text_file_" + name);
  std::ofstream(path) << content;
  return path.string();
}

}  // namespace

TEST(TextFile, SkipsCommentsAndBlankLinesAndCountsLines) {
  es::TextFile f(write_temp("a.txt", "# header\n\n1 2\n  \n3 4\n"));
  std::string_view line;
  std::size_t n = 0;
  ASSERT_TRUE(f.next(line, n));
  EXPECT_EQ(line, "1 2");
  EXPECT_EQ(n, 3u);
  ASSERT_TRUE(f.next(line, n));
  EXPECT_EQ(n, 5u);
  EXPECT_FALSE(f.next(line, n));
}

TEST(TextFile, MissingFileIsAnInputErrorNamingIt) {
  try {
    es::TextFile f("/nonexistent/es/file.txt");
    FAIL();
  } catch (const es::InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/es/file.txt");
    EXPECT_NE(std::string(e.what()).find("/nonexistent/es/file.txt"), std::string::npos);
  }
}

TEST(FieldLine, NamesFileLineTextAndExpectation) {
  const std::string file = "imu.txt";
  try {
    es::FieldLine f(file, 7, "0.1 2 x 4", 4, "'t a b c'");
    f.number(2, "b");
    FAIL();
  } catch (const es::InputError& e) {
    EXPECT_EQ(e.line(), 7u);
    EXPECT_EQ(e.text(), "x");
    const std::string msg = e.what();
    EXPECT_NE(msg.find("imu.txt:7"), std::string::npos) << msg;
    EXPECT_NE(msg.find("a number for 'b'"), std::string::npos) << msg;
  }
  EXPECT_THROW(es::FieldLine(file, 1, "1 2 3", 4, "'t a b c'"), es::InputError);
}

// FieldLine keeps the file name by reference, so a temporary name (path.string()) must not compile.
static_assert(!std::is_constructible_v<es::FieldLine, std::string, std::size_t, std::string_view, std::size_t,
                                       std::string_view>);
static_assert(std::is_constructible_v<es::FieldLine, const std::string&, std::size_t, std::string_view, std::size_t,
                                      std::string_view>);

TEST(ParseNumbers, AreStrict) {
  double d = 0;
  EXPECT_TRUE(es::parse_double("-1.5e-3", d));
  EXPECT_DOUBLE_EQ(d, -1.5e-3);
  EXPECT_TRUE(es::parse_double("+2", d));
  EXPECT_FALSE(es::parse_double("1.5x", d));
  EXPECT_FALSE(es::parse_double("nan", d));
  EXPECT_FALSE(es::parse_double("", d));
  std::int64_t i = 0;
  EXPECT_TRUE(es::parse_int64("239", i));
  EXPECT_FALSE(es::parse_int64("2.0", i));
}

TEST(SplitFields, HandlesTabsCommasAndCarriageReturns) {
  const auto f = es::split_fields("1\t2, 3 \r");
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f[2], "3");
}
