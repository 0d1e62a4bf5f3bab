#!/usr/bin/env python3
"""scripts/report.py: the benches' lines parsed to the figures they print, and the README's
results block rewritten in place, the same on a second run, the rest of the file untouched."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPTS = os.path.join(os.path.dirname(__file__), '..', '..', 'scripts')
sys.path.insert(0, SCRIPTS)
import report  # noqa: E402

IO = ("directory: events.txt stream                 no     wall   0.723 s     6.9 M events/s    206.9 MB/s | "
      "cpu   0.091 s    55.0 M events/s   1645.1 MB/s")
VIO = """/x/poster_6dof (events): 299 frames, sequence 9.965 s, wall 13.888 s, CPU 1.754 s
  real-time factor 0.718 (wall), 5.683 (CPU)
  CPU ms per frame:
    tracking             2.914
    total                5.865
  events 4016187, peak RSS 97.816 MB
"""
SIM = """twin               seconds      events aps_rend   wall_s    cpu_s  x_real   events/s   rss_MB   text_MB
poster_6dof            5.0     1402339      142     24.1      3.0    1.65     462239    112.2        28
(x_real: simulated seconds per CPU second)
"""


class Parsing(unittest.TestCase):
    def test_an_io_line_gives_its_wall_and_cpu_rates(self):
        [row] = report.parse_io(IO)
        self.assertEqual(row['form'], 'directory: events.txt stream')
        self.assertEqual(row['reader_thread'], 'no')
        self.assertEqual((row['wall_meps'], row['cpu_meps'], row['cpu_s']), (6.9, 55.0, 0.091))

    def test_a_vio_run_gives_its_realtime_factors_stages_and_span(self):
        v = report.parse_vio(VIO)
        self.assertEqual((v['realtime_factor_wall'], v['realtime_factor_cpu']), (0.718, 5.683))
        self.assertEqual(v['ms_per_frame'], {'tracking': 2.914, 'total': 5.865})
        self.assertEqual((v['sequence_s'], v['peak_rss_mb']), (9.965, 97.816))

    def test_a_sim_table_gives_one_row_per_twin(self):
        [row] = report.parse_sim(SIM)
        self.assertEqual((row['twin'], row['seconds'], row['x_real'], row['rss_MB']), ('poster_6dof', 5.0, 1.65, 112.2))


class ReadmeBlock(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.results = os.path.join(self.tmp.name, 'results')
        os.makedirs(self.results)
        self.readme = os.path.join(self.tmp.name, 'README.md')
        with open(self.readme, 'w') as f:
            f.write('# title\nbefore\n' + report.BEGIN + '\nstale row\n' + report.END + '\nafter\n')

    def tearDown(self):
        self.tmp.cleanup()

    def run_readme(self):
        return subprocess.run([sys.executable, os.path.join(SCRIPTS, 'report.py'), 'readme', self.readme, self.results],
                              capture_output=True, text=True)

    def text(self):
        with open(self.readme) as f:
            return f.read()

    def test_the_block_is_replaced_and_the_rest_kept_and_a_second_run_changes_nothing(self):
        p = {'date_utc': '2000-01-01 00:00 UTC', 'commit': 'abc1234'}
        bench = {'provenance': p, 'io': [], 'accumulator': [], 'sim': [],
                 'vio': [{'twin': 'poster_6dof', 'frames': 'events', 'sequence_s': 10.0, 'realtime_factor_cpu': 6.25}]}
        with open(os.path.join(self.results, 'benchmarks.json'), 'w') as f:
            json.dump(bench, f)
        self.assertEqual(self.run_readme().returncode, 0)
        first = self.text()
        self.assertTrue(first.startswith('# title\nbefore\n' + report.BEGIN))
        self.assertTrue(first.endswith(report.END + '\nafter\n'))
        self.assertNotIn('stale row', first)
        self.assertIn('| es-vio | poster_6dof (10 s), events | 6.25x real time by CPU |', first)
        self.assertEqual(first.count(report.BEGIN), 1)
        self.assertEqual(self.run_readme().returncode, 0)
        self.assertEqual(self.text(), first)

    def test_a_readme_without_the_markers_is_an_error(self):
        with open(self.readme, 'w') as f:
            f.write('# no block\n')
        result = self.run_readme()
        self.assertEqual(result.returncode, 2)
        self.assertIn('results:begin', result.stderr)


if __name__ == '__main__':
    unittest.main()
