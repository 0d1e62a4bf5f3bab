#!/usr/bin/env python3
"""scripts/acceptance_report.py paper-draws against counts worked out by hand."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(__file__), '..', '..', 'scripts', 'acceptance_report.py')

CATALOG = """sequences:
  a: {table1: {proposed: {position_pct: 0.2, yaw_deg_per_m: 0.02}}}
  b: {table1: {proposed: {position_pct: 0.5, yaw_deg_per_m: 0.08}}}
  c: {}
"""


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, 'paper-draws', *args], capture_output=True, text=True)


class PaperDraws(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.catalog = os.path.join(self.tmp.name, 'sequences.yaml')
        with open(self.catalog, 'w') as f:
            f.write(CATALOG)

    def tearDown(self):
        self.tmp.cleanup()

    def screen(self, rows, name='screen'):
        directory = os.path.join(self.tmp.name, name)
        os.makedirs(directory)
        with open(os.path.join(directory, 'summary.json'), 'w') as f:
            json.dump({'frames': 'events', 'sequences': [
                {'sequence': s, 'position_pct': p, 'yaw_deg_per_m': y} for s, p, y in rows]}, f)
        return directory

    def test_counts_follow_the_targets_and_the_yaw_floor(self):
        # a: targets 0.2 % and max(0.02, 0.05) = 0.05 deg/m. Draws: at the targets (both met), under
        # in position but over in yaw, over in position, and a failed draw (meets none).
        # b: targets 0.5 and 0.08 (the paper's yaw is over the floor): 0.5 / 0.09 meets position only.
        # c: no paper figures.
        screen = self.screen([('a', [0.2, 0.1, 0.3, None], [0.05, 0.06, 0.01, None]),
                              ('b', [0.5], [0.09]), ('c', [1.0], [1.0])])
        out = run(self.catalog, screen)
        self.assertEqual(out.returncode, 0, out.stderr)
        self.assertIn('| a | 4 | 2 | 1 | 0.2 / 0.05 |', out.stdout)
        self.assertIn('| b | 1 | 1 | 0 | 0.5 / 0.08 |', out.stdout)
        self.assertIn('| c | 1 | - | - | no paper figures |', out.stdout)

    def test_a_missing_or_malformed_summary_exits_2_naming_the_file(self):
        missing = os.path.join(self.tmp.name, 'nothing')
        out = run(self.catalog, missing)
        self.assertEqual(out.returncode, 2)
        self.assertIn(os.path.join(missing, 'summary.json'), out.stderr)
        uneven = self.screen([('a', [0.1, 0.2], [0.01])], name='uneven')
        out = run(self.catalog, uneven)
        self.assertEqual(out.returncode, 2)
        self.assertIn(os.path.join(uneven, 'summary.json'), out.stderr)
        self.assertIn('one value per draw', out.stderr)


if __name__ == '__main__':
    unittest.main()
