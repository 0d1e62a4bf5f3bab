#!/usr/bin/env python3
"""research/screening/screen_compare.py against figures worked out by hand."""
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(__file__), '..', '..', 'research', 'screening', 'screen_compare.py')


def screen(directory, rows):
    os.makedirs(directory, exist_ok=True)
    with open(os.path.join(directory, 'summary.json'), 'w') as f:
        json.dump({'sequences': [{'sequence': s, 'position_pct': p, 'yaw_deg_per_m': y} for s, p, y in rows]}, f)
    return directory


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


class ScreenCompare(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def test_ratio_and_standard_error_are_the_closed_form(self):
        # Twin a: every draw twice the base's (x2), the logs spread by log 2 either side; twin b: x0.5,
        # no spread. Mean ratio exp((log 2 + log 0.5) / 2) = 1. Variance of a's mean: the logs
        # 0, L, 2L (L = log 2) have sample variance L^2, over 3 draws L^2 / 3, the same in both
        # screens, so the standard error is sqrt(2 L^2 / 3) / 2.
        base = screen(f'{self.dir}/base', [('a', [1, 2, 4], [1, 1, 1]), ('b', [1, 1], [1, 1])])
        new = screen(f'{self.dir}/new', [('a', [2, 4, 8], [1, 1, 1]), ('b', [0.5, 0.5], [3, 3])])
        out = run(base, new, '--json')
        self.assertEqual(out.returncode, 0, out.stderr)
        position = json.loads(out.stdout)['screens'][new]['position']
        L = math.log(2)
        self.assertAlmostEqual(position['ratio'], 1.0, places=12)
        self.assertAlmostEqual(position['log_standard_error'], math.sqrt(2 * L * L / 3) / 2, places=12)
        self.assertEqual(position['better_on'], 1)
        self.assertEqual(position['twins'], 2)
        self.assertAlmostEqual(position['per_twin_ratio']['a'], 2.0, places=12)
        yaw = json.loads(out.stdout)['screens'][new]['yaw']
        self.assertAlmostEqual(yaw['ratio'], math.sqrt(3), places=12)
        self.assertEqual(yaw['log_standard_error'], 0.0)

    def test_a_twin_with_a_failed_draw_or_missing_is_left_out_and_named(self):
        base = screen(f'{self.dir}/base', [('a', [1, 2], [1, 1]), ('b', [1, 1], [1, 1]), ('c', [1, 1], [1, 1])])
        new = screen(f'{self.dir}/new', [('a', [2, None], [1, 1]), ('b', [3, 3], [1, 1])])
        out = run(base, new)
        self.assertEqual(out.returncode, 0, out.stderr)
        self.assertIn('position x3.000 +- 0.000 (smaller on 0 of 1)', out.stdout)
        self.assertIn('leaves out a, c', out.stdout)

    def test_a_missing_or_malformed_summary_is_an_error_naming_the_file(self):
        base = screen(f'{self.dir}/base', [('a', [1], [1])])
        out = run(base, f'{self.dir}/nothing')
        self.assertEqual(out.returncode, 2)
        self.assertIn(f'{self.dir}/nothing/summary.json: cannot read', out.stderr)
        os.makedirs(f'{self.dir}/bad')
        with open(f'{self.dir}/bad/summary.json', 'w') as f:
            f.write('{"rows": []}')
        out = run(base, f'{self.dir}/bad')
        self.assertEqual(out.returncode, 2)
        self.assertIn('bad/summary.json: expected a vio-screen summary.json', out.stderr)
        self.assertEqual(run(base).returncode, 2)


if __name__ == '__main__':
    unittest.main()
