#!/usr/bin/env python3
"""scripts/draws_agreement.py and sweep_cells.py: the agreement verdict on hand-made cells.csv
files (each best cell in the other's best set), the race's run count against the full grid's,
and a clear exit 2 for a missing or broken cells.csv."""
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPTS = os.path.join(os.path.dirname(__file__), '..', '..', 'scripts')
sys.path.insert(0, SCRIPTS)
import sweep_cells  # noqa: E402

HEADER = ('sequence,accumulator.event_window_size,draws,metric_median,metric_ci_low,metric_ci_high,yaw_median,'
          'yaw_ci_low,yaw_ci_high,in_best_set,best,eliminated_after\n')


def cells(rows):
    """rows: (sequence, window, draws, in_best_set, best, eliminated_after)."""
    return HEADER + ''.join(f'{s},{w},{d},1,0.5,2,0.1,0.05,0.2,{str(i).lower()},{str(b).lower()},{e}\n'
                            for s, w, d, i, b, e in rows)


def sweep(directory, name, text):
    path = os.path.join(directory, name)
    os.makedirs(path)
    with open(os.path.join(path, 'cells.csv'), 'w') as f:
        f.write(text)
    return path


def agreement(a, b):
    return subprocess.run([sys.executable, os.path.join(SCRIPTS, 'draws_agreement.py'), a, b],
                          capture_output=True, text=True)


class Agreement(unittest.TestCase):
    def test_each_best_in_the_others_best_set_agrees(self):
        with tempfile.TemporaryDirectory() as d:
            a = sweep(d, 'a', cells([('poster_6dof', 5000, 5, True, True, ''), ('poster_6dof', 10000, 5, True, False, '')]))
            b = sweep(d, 'b', cells([('poster_6dof', 5000, 5, True, False, ''), ('poster_6dof', 10000, 5, True, True, '')]))
            done = agreement(a, b)
            self.assertEqual(done.returncode, 0, done.stderr)
            self.assertIn('| poster_6dof | 5000 | 5000; 10000 | 10000 | 5000; 10000 | yes |', done.stdout)
            self.assertIn('agreement on every sequence: yes', done.stdout)

    def test_a_best_cell_outside_the_others_best_set_disagrees(self):
        with tempfile.TemporaryDirectory() as d:
            a = sweep(d, 'a', cells([('poster_6dof', 5000, 5, True, True, ''), ('poster_6dof', 10000, 5, False, False, '')]))
            b = sweep(d, 'b', cells([('poster_6dof', 5000, 5, False, False, ''), ('poster_6dof', 10000, 5, True, True, '')]))
            done = agreement(a, b)
            self.assertEqual(done.returncode, 1)
            self.assertIn('| no |', done.stdout)

    def test_a_missing_or_broken_cells_csv_is_exit_2_naming_the_file(self):
        with tempfile.TemporaryDirectory() as d:
            a = sweep(d, 'a', cells([('poster_6dof', 5000, 5, True, True, '')]))
            done = agreement(a, os.path.join(d, 'nowhere'))
            self.assertEqual(done.returncode, 2)
            self.assertIn(os.path.join(d, 'nowhere', 'cells.csv'), done.stderr)
            broken = sweep(d, 'broken', HEADER + 'poster_6dof,5000,five,1,0.5,2,0.1,0.05,0.2,true,true,\n')
            done = agreement(a, broken)
            self.assertEqual(done.returncode, 2)
            self.assertIn('cells.csv:2: expected a count of draws, got "five"', done.stderr)


class RaceSummary(unittest.TestCase):
    def test_the_race_counts_its_draws_against_the_full_grids(self):
        full = list(sweep_cells.csv.DictReader(cells([('s', 1, 10, False, False, ''), ('s', 2, 10, True, True, ''),
                                                       ('s', 3, 10, False, False, '')]).splitlines()))
        raced = list(sweep_cells.csv.DictReader(cells([('s', 1, 3, False, False, 3), ('s', 2, 10, True, True, ''),
                                                       ('s', 3, 4, False, False, 4)]).splitlines()))
        race_runs, full_runs, holds, per_sequence = sweep_cells.race_summary(full, raced)
        self.assertEqual((race_runs, full_runs, holds), (17, 30, True))
        self.assertEqual(per_sequence, {'s': (17, 30)})

    def test_an_es_sweep_that_is_not_there_is_exit_2_naming_it(self):
        with tempfile.TemporaryDirectory() as d:
            full = sweep(d, 'full', cells([('poster_6dof', 5000, 5, True, True, '')]))
            with open(os.path.join(full, 'manifest.json'), 'w') as f:
                f.write('{"draws": 5, "runs": []}')
            os.makedirs(os.path.join(full, 'runs'))
            missing = os.path.join(d, 'no-es-sweep')
            done = subprocess.run([sys.executable, os.path.join(SCRIPTS, 'race_replay.py'), full, '--es-sweep', missing],
                                  capture_output=True, text=True)
            self.assertEqual(done.returncode, 2, done.stderr)
            self.assertIn(f'race_replay.py: {missing}: No such file or directory', done.stderr)


if __name__ == '__main__':
    unittest.main()
