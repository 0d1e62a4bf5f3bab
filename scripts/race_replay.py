#!/usr/bin/env python3
"""How many runs would a race have needed, and does it find the full grid's best?

    scripts/race_replay.py SWEEP [--es-sweep BIN]

SWEEP is a finished full grid (no race). An F-Race per sequence is replayed over its runs: the
pipeline is deterministic, so a race's round k is the full grid's draw k of the surviving cells.
Prints, per sequence and in all, the race's runs against the full grid's, whether the race's best
set holds the full grid's best cell, then the race's cells.csv. Exit 0 when it holds on every
sequence and the race used at most half the runs, 1 when not, 2 on bad input.
"""
import argparse
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sweep_cells import (CellsError, best, best_set, by_sequence, markdown_table, race_replay,  # noqa: E402
                         default_es_sweep, race_summary, read_cells, run_script)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('sweep', metavar='SWEEP')
    parser.add_argument('--es-sweep', default=default_es_sweep(), help='es-sweep binary (default: build/bin/es-sweep when built, else PATH)')
    args = parser.parse_args()
    full = read_cells(args.sweep)
    with tempfile.TemporaryDirectory() as scratch:
        raced = race_replay(args.sweep, args.es_sweep, scratch)
    race_runs, full_runs, holds, per_sequence = race_summary(full, raced)
    full_by_seq, raced_by_seq = by_sequence(full), by_sequence(raced)
    out = ['| sequence | full grid best | race best set | race runs | full grid runs | holds |',
           '|---|---|---|---|---|---|']
    for seq, (r, f) in per_sequence.items():
        out.append(f'| {seq} | {best(full_by_seq[seq])} | {"; ".join(best_set(raced_by_seq[seq]))} | {r} | {f} | '
                   f'{"yes" if best(full_by_seq[seq]) in best_set(raced_by_seq[seq]) else "no"} |')
    half = race_runs * 2 <= full_runs
    out += ['', f"race: {race_runs} of the full grid's {full_runs} runs ({race_runs / full_runs:.0%}); "
                f"its best set holds the full grid's best cell on every sequence: {'yes' if holds else 'no'}; "
                f"at most half the runs: {'yes' if half else 'no'}", '', "### The race's cells.csv", '',
            markdown_table(raced)]
    print('\n'.join(out))
    return 0 if holds and half else 1


if __name__ == '__main__':
    run_script(main, 'race_replay.py')
