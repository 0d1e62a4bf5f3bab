#pragma once
// Tiny hand-made event streams for the accumulator tests.
#include "es/accumulator/settings.hpp"
#include "es/core/types.hpp"

namespace es::accumulator::test {

constexpr Nanoseconds kMs = 1'000'000;

inline Event ev(Nanoseconds t, int x, int y, int polarity) {
  return Event{t, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y), static_cast<std::uint8_t>(polarity)};
}

/// Step decay, rectify, [0, 1] from neutral 0: the settings the tests start from.
inline AccumulatorSettings plain_settings(SliceMethod method, double contribution) {
  AccumulatorSettings s;
  s.slice_method = method;
  s.event_contribution = contribution;
  return s;
}

}  // namespace es::accumulator::test
