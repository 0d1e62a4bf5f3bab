#!/usr/bin/env python3
"""scripts/acceptance_report.py report: the VINS-Fusion column and checks against verdicts worked out by hand."""
import csv
import json
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'scripts')
SCRIPT = os.path.join(SCRIPTS, 'acceptance_report.py')
sys.path.insert(0, SCRIPTS)
import acceptance_report  # noqa: E402

# a: a yaw median on both inputs. b: on event frames only the draws' yaw range. c: no VINS-Fusion figures.
CATALOG = """sequences:
  a:
    table1: {proposed: {position_pct: 0.5, yaw_deg_per_m: 0.10}}
    vins_fusion: {events: {position_pct: 1.0, yaw_deg_per_m: 0.20}, images: {position_pct: 0.3, yaw_deg_per_m: 0.05}}
  b:
    table1: {proposed: {position_pct: 0.5, yaw_deg_per_m: 0.30}}
    vins_fusion: {events: {position_pct: 2.0, yaw_deg_per_m_range: [0.1, 0.4]},
                  images: {position_pct: 0.3, yaw_deg_per_m: 0.05}}
  c:
    table1: {proposed: {position_pct: 0.5, yaw_deg_per_m: 0.10}}
"""

# (position %, yaw deg/m) of each run; every other check (restarts, initialization, speed) passes.
RUNS = {('a', 'events'): (0.4, 0.20), ('a', 'images'): (0.31, 0.04),
        ('b', 'events'): (0.4, 0.15), ('b', 'images'): (0.2, 0.05),
        ('c', 'events'): (0.4, 0.05), ('c', 'images'): (0.3, 0.05)}


class VinsFusionColumn(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.catalog = os.path.join(self.tmp.name, 'sequences.yaml')
        with open(self.catalog, 'w') as f:
            f.write(CATALOG)
        self.out = os.path.join(self.tmp.name, 'acc')
        runs = os.path.join(self.out, 'runs')
        os.makedirs(runs)
        with open(os.path.join(self.out, 'meta.json'), 'w') as f:
            json.dump({'twins': ['a', 'b', 'c'], 'jobs': 1, 'duration': 'full-length'}, f)
        for (name, frames), (position, yaw) in RUNS.items():
            base = os.path.join(runs, f'{name}.{frames}')
            with open(base + '.json', 'w') as f:
                json.dump({'frames': 300, 'wall_s': 1.0, 'cpu_s': 1.0, 'sequence_s': 10.0, 'realtime_factor': 10.0,
                           'initialized_at_s': 1.0, 'reinitializations': 0, 'failures': [], 'poses': 290,
                           'stage_ms': {}}, f)
            with open(base + '.eval.json', 'w') as f:
                json.dump({'mean_position_error_pct': position, 'mean_yaw_error_deg_per_m': yaw}, f)

    def tearDown(self):
        self.tmp.cleanup()

    def report(self):
        out = subprocess.run([sys.executable, SCRIPT, 'report', self.catalog, self.out], capture_output=True, text=True)
        self.assertEqual(out.returncode, 0, out.stderr)
        rows = {}
        for line in out.stdout.splitlines():
            cells = [c.strip() for c in line.strip('|').split('|')]
            if len(cells) == 13 and cells[0] in 'abc':
                rows[(cells[0], cells[1])] = cells
        return out.stdout, rows

    def test_each_row_is_checked_against_its_own_inputs_figures(self):
        table, rows = self.report()
        # The column: position / the yaw median, or the draws' yaw range where only that is known.
        self.assertEqual(rows[('a', 'events')][5], '1 / 0.2')
        self.assertEqual(rows[('a', 'images')][5], '0.3 / 0.05')
        self.assertEqual(rows[('b', 'events')][5], '2 / 0.1–0.4')
        self.assertEqual(rows[('c', 'events')][5], '—')
        # a events: VINS-Fusion's yaw met at equality, the paper's yaw (0.10) missed.
        self.assertEqual(rows[('a', 'events')][12], 'FAIL (yaw<=0.1)')
        # a images: the events' figures met, VINS-Fusion's position (0.3) missed by 0.31.
        self.assertEqual(rows[('a', 'images')][12], 'FAIL (vf_pos<=0.3)')
        # b events: 0.15 lies within the draws' range 0.1-0.4, so it may be above their median: not met.
        self.assertEqual(rows[('b', 'events')][12], 'FAIL (vf_yaw<=0.1)')
        self.assertEqual(rows[('b', 'images')][12], 'PASS')
        # c: no VINS-Fusion checks, the others as before.
        self.assertEqual(rows[('c', 'events')][12], 'PASS')
        self.assertEqual(rows[('c', 'images')][12], 'PASS')
        # Checks: events 5 (+2 with VINS-Fusion figures), images 4 (+2): a 7+6, b 7+6, c 5+4; 3 missed.
        self.assertIn('Checks passed: 32 of 35', table)
        self.assertIn('checked against its lowest draw', table)

    def test_results_csv_carries_the_figures_and_targets(self):
        self.report()
        with open(os.path.join(self.out, 'results.csv')) as f:
            rows = {(r['sequence'], r['frames']): r for r in csv.DictReader(f)}
        b = rows[('b', 'events')]
        self.assertEqual((b['vins_fusion_position_pct'], b['vins_fusion_yaw_deg_per_m']), ('2.0', ''))
        self.assertEqual((b['vins_fusion_yaw_lowest_deg_per_m'], b['vins_fusion_yaw_highest_deg_per_m']), ('0.1', '0.4'))
        self.assertEqual(b['vins_fusion_yaw_target_deg_per_m'], '0.1')
        self.assertEqual(rows[('a', 'images')]['vins_fusion_yaw_target_deg_per_m'], '0.05')
        self.assertEqual(rows[('c', 'events')]['vins_fusion_position_pct'], '')

    def test_a_malformed_block_exits_2_naming_the_file_and_sequence(self):
        with open(self.catalog, 'w') as f:
            f.write('sequences:\n  a: {vins_fusion: {events: {position_pct: x, yaw_deg_per_m: 1}}}\n')
        out = subprocess.run([sys.executable, SCRIPT, 'report', self.catalog, self.out], capture_output=True, text=True)
        self.assertEqual(out.returncode, 2)
        self.assertIn(f'{self.catalog}: a: vins_fusion: events', out.stderr)


class ProjectCatalog(unittest.TestCase):
    def test_every_twin_has_both_inputs_and_the_issue_figures(self):
        catalog = os.path.join(SCRIPTS, '..', 'sequences.yaml')
        figures = acceptance_report.vins_fusion_figures(catalog)
        self.assertEqual(len(figures), 10)
        for name, f in figures.items():
            self.assertEqual(set(f), {'events', 'images'}, name)
        # The four yaw figures es-vio has yet to meet, and a twin known only by its draws' range.
        self.assertEqual(figures['dynamic_6dof']['events']['yaw_deg_per_m'], 0.21)
        self.assertEqual(figures['boxes_translation']['events']['yaw_deg_per_m'], 0.020)
        self.assertEqual(figures['dynamic_6dof']['images']['yaw_deg_per_m'], 0.025)
        self.assertEqual(figures['dynamic_translation']['images']['yaw_deg_per_m'], 0.046)
        self.assertEqual(acceptance_report.vins_fusion_targets(figures['poster_6dof']['events']), (60.9, 1.2))


if __name__ == '__main__':
    unittest.main()
