#!/usr/bin/env python3
"""Do two sweeps of one grid that differ only in draw_seed agree on the best cell?

    scripts/draws_agreement.py SWEEP_A SWEEP_B [--race] [--es-sweep BIN]

Each sweep's best cell must lie in the other's best set, on every sequence (cells.csv, as
`es-sweep collect` writes it). Prints a Markdown report: the agreement table, then both cells.csv
tables. With --race it also replays an F-Race over each sweep's finished runs (race_replay.py) and
reports its run count against the full grid's.
Exit 0 when the sweeps agree on every sequence, 1 when not, 2 on bad input.
"""
import argparse
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sweep_cells import (CellsError, axes_of, best, best_set, by_sequence, markdown_table, race_replay,  # noqa: E402
                         default_es_sweep, race_summary, read_cells, run_script)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('sweeps', nargs=2, metavar='SWEEP')
    parser.add_argument('--es-sweep', default=default_es_sweep(), help='es-sweep binary (for --race; default: build/bin/es-sweep when built, else PATH)')
    parser.add_argument('--race', action='store_true', help="also replay a race over each sweep's runs")
    args = parser.parse_args()
    cells = [read_cells(s) for s in args.sweeps]
    if axes_of(cells[0]) != axes_of(cells[1]):
        raise CellsError('the two sweeps have different axes')
    seqs = [by_sequence(c) for c in cells]
    if list(seqs[0]) != list(seqs[1]):
        raise CellsError('the two sweeps have different sequences')
    names = [os.path.basename(os.path.normpath(s)) for s in args.sweeps]
    out = [f'| sequence | {names[0]} best | {names[0]} best set | {names[1]} best | {names[1]} best set | agree |',
           '|---|---|---|---|---|---|']
    agree_all = True
    for seq in seqs[0]:
        a, b = seqs[0][seq], seqs[1][seq]
        agree = best(a) in best_set(b) and best(b) in best_set(a)
        agree_all &= agree
        out.append(f'| {seq} | {best(a)} | {"; ".join(best_set(a))} | {best(b)} | {"; ".join(best_set(b))} | '
                   f'{"yes" if agree else "no"} |')
    out += ['', f'agreement on every sequence: {"yes" if agree_all else "no"}']
    for name, rows in zip(names, cells):
        out += ['', f'### cells.csv of {name}', '', markdown_table(rows)]
    if args.race:
        with tempfile.TemporaryDirectory() as scratch:
            for name, sweep, rows in zip(names, args.sweeps, cells):
                raced = race_replay(sweep, args.es_sweep, scratch)
                race_runs, full_runs, holds, _ = race_summary(rows, raced)
                out += ['', f'### A race over the runs of {name}', '',
                        f"{race_runs} of the full grid's {full_runs} runs ({race_runs / full_runs:.0%}); its best "
                        f"set holds the full grid's best cell on every sequence: {'yes' if holds else 'no'}.", '',
                        markdown_table(raced)]
    print('\n'.join(out))
    return 0 if agree_all else 1


if __name__ == '__main__':
    run_script(main, 'draws_agreement.py')
