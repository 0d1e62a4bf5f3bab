// The fast events.txt parser against an independent line-by-line parse, and each bad input.
#include <random>
#include <sstream>

#include "es/core/text_file.hpp"
#include "es/io/events_text.hpp"
#include "test_io_fixture.hpp"

namespace es::io {
namespace {

using testing::expect_input_error;

Events parse(const std::string& text, int width = 240, int height = 180) {
  return parse_events_text(text, "events.txt", width, height);
}

// Reference: istringstream lines, parse_seconds for t, stoi for the rest.
Events reference_parse(const std::string& text) {
  Events events;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string t, x, y, p;
    if (!(fields >> t >> x >> y >> p) || t[0] == '#') continue;
    Event e{};
    EXPECT_TRUE(parse_seconds(t, e.t)) << t;
    e.x = static_cast<std::uint16_t>(std::stoi(x));
    e.y = static_cast<std::uint16_t>(std::stoi(y));
    e.polarity = static_cast<std::uint8_t>(std::stoi(p));
    events.push_back(e);
  }
  return events;
}

void expect_same(const Events& a, const Events& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].t, b[i].t) << i;
    ASSERT_EQ(a[i].x, b[i].x) << i;
    ASSERT_EQ(a[i].y, b[i].y) << i;
    ASSERT_EQ(a[i].polarity, b[i].polarity) << i;
  }
}

TEST(EventsText, MatchesReferenceOnVariedFormatting) {
  std::mt19937_64 rng(7);
  std::string text = "# t x y p\n";
  std::int64_t whole = 1468941032, micro = 0;
  for (int i = 0; i < 5000; ++i) {
    micro += static_cast<std::int64_t>(rng() % 40);
    const std::int64_t s = whole + micro / 1000000;
    char fraction[16];
    std::snprintf(fraction, sizeof fraction, "%06lld", static_cast<long long>(micro % 1000000));
    std::string t = std::to_string(s) + "." + fraction;
    switch (rng() % 6) {
      case 0: t += "000"; break;                    // 9 decimals as ECD writes
      case 1: t += "0004"; break;                   // 10 decimals, rounded away
      case 2: t = std::to_string(s) + "." + std::string(fraction).substr(0, 6); break;
      default: break;
    }
    const std::string sep = (rng() % 5 == 0) ? "\t" : (rng() % 5 == 0 ? "  " : " ");
    const std::string eol = (rng() % 4 == 0) ? " \r\n" : (rng() % 4 == 0 ? "\r\n" : "\n");
    text += t + sep + std::to_string(rng() % 240) + sep + std::to_string(rng() % 180) + sep +
            std::to_string(rng() % 2) + eol;
    if (rng() % 100 == 0) text += "\n";  // blank lines carry no data and are skipped
  }
  expect_same(parse(text), reference_parse(text));
}

TEST(EventsText, WholeSecondsThatChangeValueAndLengthParseExactly) {
  // The parser reuses the previous line's whole seconds when the bytes match: lines crossing
  // 9 -> 10 -> 11 and 99 -> 100 s, and 1 -> 12 -> 123 (prefixes of each other), fed in blocks of a
  // few whole lines so that lines near a block's end take the path without the reuse.
  std::mt19937_64 rng(11);
  std::string text;
  Nanoseconds t = 8'990'000'000;
  for (int i = 0; i < 4000; ++i) {
    t += static_cast<Nanoseconds>(rng() % 1'000'000);
    if (i == 2000) t = 98'990'000'000;
    text += format_seconds(t) + " " + std::to_string(rng() % 240) + " " + std::to_string(rng() % 180) + " " +
            std::to_string(rng() % 2) + "\n";
  }
  const std::string prefixes = "1.5 1 2 1\n1.6 1 2 1\n12.5 3 4 0\n12.5 3 4 0\n123.5 5 6 1\n1234.000000001 0 0 1\n";
  expect_same(parse(prefixes), reference_parse(prefixes));
  const Events expected = reference_parse(text);
  expect_same(parse(text), expected);
  EventsTextParser parser("events.txt", 240, 180);
  Events streamed;
  for (std::size_t begin = 0; begin < text.size();) {
    std::size_t end = begin;
    for (int n = 1 + static_cast<int>(rng() % 3); n > 0 && end < text.size(); --n) end = text.find('\n', end) + 1;
    parser.parse_lines(text.data() + begin, text.data() + end, streamed);
    begin = end;
  }
  expect_same(streamed, expected);
}

TEST(EventsText, ExactNanoseconds) {
  const Events events = parse("1468941032.275531768 1 2 1\n1468941032.2755317685 0 0 0\n");
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].t, 1468941032275531768);
  EXPECT_EQ(events[1].t, 1468941032275531769);  // half a nanosecond rounds away from zero
}

TEST(EventsText, RoundTripThroughFormatter) {
  std::mt19937_64 rng(3);
  Events events;
  Nanoseconds t = 1468941032275531768;
  for (int i = 0; i < 20000; ++i) {
    t += static_cast<Nanoseconds>(rng() % 3000);  // equal stamps too
    events.push_back({t, static_cast<std::uint16_t>(rng() % 240), static_cast<std::uint16_t>(rng() % 180),
                      static_cast<std::uint8_t>(rng() % 2)});
  }
  events.push_back({t + 999999999, 239, 179, 1});
  std::string text;
  append_events_text(text, events.data(), events.size());
  expect_same(parse(text), events);
  EXPECT_EQ(text.substr(0, text.find('\n') + 1), format_seconds(events[0].t) + " " + std::to_string(events[0].x) +
                                                     " " + std::to_string(events[0].y) + " " +
                                                     std::to_string(events[0].polarity) + "\n");
}

TEST(EventsText, FormatsRelativeAndNegativeTimes) {
  const Events events = {{-1500000000, 1, 2, 0}, {0, 3, 4, 1}, {5, 6, 7, 0}};
  std::string text;
  append_events_text(text, events.data(), events.size());
  EXPECT_EQ(text, "-1.500000000 1 2 0\n0.000000000 3 4 1\n0.000000005 6 7 0\n");
}

TEST(EventsText, CompleteLastLineWithoutNewline) {
  const Events events = parse("0.1 1 2 1\n0.2 3 4 0");
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[1].t, 200000000);
  EXPECT_EQ(events[1].x, 3);
}

TEST(EventsText, BadInput) {
  expect_input_error([] { parse("0.1 1 2 1\n0.5 12\n"); }, 2, "4 fields");
  expect_input_error([] { parse("0.1 1 2 1\n0.5 12"); }, 2, "truncated");
  expect_input_error([] { parse("0.1 1 2 1\n0.5 12 3 1 7\n"); }, 2, "4 fields");
  expect_input_error([] { parse("0.1 1 2 1\n0.2 a 3 1\n"); }, 2, "integer for 'x'");
  expect_input_error([] { parse("0.1 1 2 1\n0.2x 1 3 1\n"); }, 2, "decimal time");
  expect_input_error([] { parse("0.1 1 2 1\n1e-3 1 3 1\n"); }, 2, "decimal time");
  expect_input_error([] { parse("0.1 1 2 1\n0.2 1.5 3 1\n"); }, 2, "integer for 'x'");
  expect_input_error([] { parse("0.1 240 2 1\n"); }, 1, "[0, 240)");
  expect_input_error([] { parse("0.1 -1 2 1\n"); }, 1, "[0, 240)");
  expect_input_error([] { parse("0.1 1 180 1\n"); }, 1, "[0, 180)");
  expect_input_error([] { parse("0.1 1 2 2\n"); }, 1, "polarity 0 or 1");
  expect_input_error([] { parse("0.1 1 2 -1\n"); }, 1, "polarity 0 or 1");
  expect_input_error([] { parse("0.1 1 2 10\n"); }, 1, "polarity 0 or 1");
  expect_input_error([] { parse("0.2 1 2 1\n0.2 1 2 1\n0.1 1 2 1\n"); }, 3, "not before");
  expect_input_error([] { parse("99999999999999999999.1 1 2 1\n"); }, 1, "decimal time");
  // Non-digits inside a nine-decimal fraction (the 8-digit block), including ':' and '/' beside '0'-'9'.
  for (const char* t : {"0.1234567:9", "0.12345/789", "0.1234567a9", "0.:23456789", "0.12345678:"}) {
    expect_input_error([t] { parse(std::string(t) + " 1 2 1\n"); }, 1, "decimal time");
  }
  expect_input_error([] { parse(""); }, 0, "no events");
  expect_input_error([] { parse("# only a comment\n\n"); }, 0, "no events");
}

TEST(EventsText, ErrorNamesFileAndText) {
  try {
    parse_events_text("0.1 1 2 1\n0.2 1 2 7\n", "/data/seq/events.txt", 240, 180);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/data/seq/events.txt");
    EXPECT_EQ(e.text(), "7");
    EXPECT_NE(std::string(e.what()).find("0.2 1 2 7"), std::string::npos) << e.what();
  }
}

TEST(EventsText, SensorSizeBoundsCoordinates) {
  EXPECT_EQ(parse("0.1 345 259 1\n", 346, 260).size(), 1u);
  expect_input_error([] { parse("0.1 345 259 1\n", 240, 180); }, 1, "[0, 240)");
}

}  // namespace
}  // namespace es::io
