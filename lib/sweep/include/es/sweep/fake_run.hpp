#pragma once
// A stand-in for the pipeline that tests the sweep machinery (grid, keys, resume, workers, shards,
// collection, tables, the regression gate) in milliseconds: its metrics are a closed-form function
// of event_contribution and event_window_size, lowest at 0.2 and 10000, and it fails when the
// contribution is not positive. A grid's fake: map multiplies the score by seeded log-normal noise
// per (sequence, cell, draw) and per (sequence, draw) (grid.hpp: FakeNoise), a function of the
// draw's offset, so the statistics over draws are tested against a known truth: the closed form is
// each cell's true median. It never reads data and never pretends to estimate anything: es-sweep
// uses it only when asked with --runner fake.
#include "es/sweep/run.hpp"

namespace es::sweep {

RunOutcome fake_run(const RunSpec& run, RunContext& context);

}  // namespace es::sweep
