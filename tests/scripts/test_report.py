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
REPORT = os.path.join(SCRIPTS, 'report.py')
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


def readme_block_of(report_json, name, scratch):
    """The README block of a results directory that holds only `report_json`, as `name`."""
    results = os.path.join(scratch, 'results')
    os.makedirs(results)
    os.rename(report_json, os.path.join(results, name))
    return report.readme_block(results)


def vio_log(total, tracking, span=59.8):
    return (f"/x/t (events): 1794 frames, sequence {span} s, wall 10 s, CPU 9 s\n"
            f"  real-time factor 6.0 (wall), {1000 / 30 / total:.3f} (CPU)\n  CPU ms per frame:\n"
            f"    tracking {tracking:12.3f}\n    total {total:15.3f}\n  events 1, peak RSS 90.0 MB\n")


class Speed(unittest.TestCase):
    def test_each_twin_gets_the_median_of_its_runs_and_the_baseline_its_speed_up(self):
        with tempfile.TemporaryDirectory() as d:
            logs = os.path.join(d, 'logs')
            os.makedirs(logs)
            for r, (new, old) in enumerate([(3.0, 6.0), (3.4, 6.6), (3.2, 5.0)], start=1):
                for build, total in (('new', new), ('baseline', old)):
                    with open(os.path.join(logs, f'speed.{build}.poster_6dof.events.{r}.log'), 'w') as f:
                        f.write(vio_log(total, total / 2))
            out = os.path.join(d, 'speed')
            report.speed(logs, 'scripts/report.sh speed --twins T', '0.1 0.1 0.1 1/1 1', out, '/old/bin')
            with open(out + '.json') as f:
                data = json.load(f)
            [new] = [r for r in data['rows'] if r['build'] == 'new']
            self.assertEqual(new['total_ms'], [3.0, 3.4, 3.2])
            self.assertEqual(new['median_ms_per_frame'], {'total': 3.2, 'tracking': 1.6})
            with open(out + '.md') as f:
                md = f.read()
            # median 3.2 ms against the baseline's 6.0: 1.88x; 1000 / 30 / 3.2 = 10.4x real time
            self.assertIn('| poster_6dof | 59.8 | 3.200 | 10.42 |', md)
            self.assertIn('| 6.000 | 1.88x |', md)
            self.assertIn('1 of 1 twins at 10x or more', md)
            block = readme_block_of(out + '.json', 'speed.json', d)
            self.assertIn('| es-vio speed | 1 twins, events, 60 s | median 3.20 ms per frame by CPU, slowest 3.20 '
                          '(poster_6dof); 1 of 1 at 10x real time or more |', block)

    def test_a_log_without_the_stage_table_is_an_error_naming_it(self):
        with tempfile.TemporaryDirectory() as d:
            with open(os.path.join(d, 'speed.new.poster_6dof.events.1.log'), 'w') as f:
                f.write('es-bench-vio: error: no such twin\n')
            done = subprocess.run([sys.executable, os.path.join(SCRIPTS, 'report.py'), 'speed', d, 'c', '0 0 0',
                                   os.path.join(d, 'out'), ''], capture_output=True, text=True)
            self.assertNotEqual(done.returncode, 0)
            self.assertIn('speed.new.poster_6dof.events.1.log', done.stderr)


def written_report(writer, d, name, *args):
    """Runs a report writer on the inputs in d; its output path (d/name) and its Markdown."""
    out = os.path.join(d, name)
    writer(d, *args, f'scripts/report.sh {name}', '0 0 0', out)
    with open(out + '.md') as f:
        return out, f.read()


def write_screen(directory, rows, draws=3, geometric_mean=0.4):
    """A vio-screen.sh summary.json: rows of (sequence, position per draw, median, sd of log, restarts
    per draw), and the screen's geometric mean of the medians (None: a twin without one)."""
    os.makedirs(directory)
    with open(os.path.join(directory, 'summary.json'), 'w') as f:
        json.dump({'draws': [f'k{k}of{draws}' for k in range(draws)], 'geometric_mean_position_pct': geometric_mean,
                   'geometric_mean_yaw_deg_per_m': 0.05,
                   'sequences': [{'sequence': s, 'position_pct': p, 'median_position_pct': m, 'median_yaw_deg_per_m': 0.1,
                                  'sd_log_position': sd, 'reinitializations': n} for s, p, m, sd, n in rows]}, f)


class Steadiness(unittest.TestCase):
    def test_each_input_counts_its_steady_twins_and_restarts(self):
        with tempfile.TemporaryDirectory() as d:
            for frames, rows in (('events', [('poster_6dof', [0.5, 0.55, 0.6], 0.55, 0.09, [0, 0, 0]),
                                             ('boxes_6dof', [0.3, 0.6, None], 0.55, None, [0, 1, None]),
                                             ('dynamic_6dof', [2.0] * 3, 2.0, 0.0, [0] * 3),
                                             ('not_in_the_catalog', [0.1] * 3, 0.1, 0.0, [0] * 3)]),
                                 ('images', [('poster_6dof', [0.1, 0.1, 0.1], 0.55, 0.0, [0, 0, 0])])):
                write_screen(os.path.join(d, frames), rows)
            out, md = written_report(report.steadiness, d, 'steadiness')
            # VINS-Fusion's figures are the catalog's (poster_6dof events 60.9 % / 1.2 deg/m, the lowest
            # draw's yaw where only the range is known; dynamic_6dof 1.82 % / 0.21).
            self.assertIn('| poster_6dof | 0.500 0.550 0.600 | 0.550 | 0.090 | 0.100 | 0 | 60.900 / 1.200 | yes |', md)
            self.assertIn('| boxes_6dof | 0.300 0.600 - | 0.550 | - | 0.100 | 1 | 804.000 / 1.200 | yes |', md)
            self.assertIn('| dynamic_6dof | 2.000 2.000 2.000 | 2.000 | 0.000 | 0.100 | 0 | 1.820 / 0.210 | no |', md)
            self.assertIn('| not_in_the_catalog | 0.100 0.100 0.100 | 0.100 | 0.000 | 0.100 | 0 | - / - | - |', md)
            self.assertIn('events: 3 of 4 twins with a spread of at most 0.10', md)
            self.assertIn("1 restarts, 1 failed draws; medians at or below VINS-Fusion's in position and yaw on 2 of 3 "
                          "(not: dynamic_6dof).", md)
            self.assertIn('| es-vio over draws | 4 twins, events, 3 draws | spread (sd of log position) at most 0.10 on 3 '
                          "of 4; geometric mean of medians 0.400 %; 1 restarts; medians at or below VINS-Fusion's on 2 "
                          'of 3 |',
                          readme_block_of(out + '.json', 'steadiness.json', d))


class Scenes(unittest.TestCase):
    def test_a_twin_holds_only_without_restarts_or_failures_and_within_the_ratio_on_every_seed(self):
        with tempfile.TemporaryDirectory() as d:
            base = [(name, [1.0] * 3, 1.0, 0.1, [0] * 3) for name in 'abcd']
            # a holds (1.5x is within); b is 1.6x on seed 2; c restarts once on seed 1; d fails a draw.
            seeds = {'1': [('a', [1.5] * 3, 1.5, 0.1, [0] * 3), ('b', [1.0] * 3, 1.0, 0.1, [0] * 3),
                           ('c', [1.0] * 3, 1.0, 0.1, [0, 1, 0]), ('d', [1.0, None, 1.0], float('inf'), None, [0, None, 0])],
                     '2': [('a', [0.5] * 3, 0.5, 0.1, [0] * 3), ('b', [1.6] * 3, 1.6, 0.1, [0] * 3),
                           ('c', [1.0] * 3, 1.0, 0.1, [0] * 3), ('d', [1.0] * 3, 1.0, 0.1, [0] * 3)]}
            # The screens' geometric means as vio-screen.sh gives them: none where a twin has no median.
            means = {'1': None, '2': (0.5 * 1.6) ** 0.25}
            for frames in ('events', 'images'):
                write_screen(os.path.join(d, frames), base, geometric_mean=1.0)
                for seed, rows in seeds.items():
                    write_screen(os.path.join(d, f'seed{seed}', frames), rows, geometric_mean=means[seed])
            out, md = written_report(report.scenes, d, 'scenes', '1,2')
            self.assertIn('| a | 1.000, 0.100, 0 | 1.500 (x1.50), 0.100, 0, 0 | 0.500 (x0.50), 0.100, 0, 0 | yes |', md)
            self.assertIn('| b | 1.000, 0.100, 0 | 1.000 (x1.00), 0.100, 0, 0 | 1.600 (x1.60), 0.100, 0, 0 | no |', md)
            self.assertIn('| c | 1.000, 0.100, 0 | 1.000 (x1.00), 0.100, 1, 0 | 1.000 (x1.00), 0.100, 0, 0 | no |', md)
            self.assertIn('| d | 1.000, 0.100, 0 | - (x-), 0.100, 0, 1 |', md)
            self.assertIn('events: 1 of 4 twins hold on every seed; geometric mean of the medians default 1.000 %, '
                          'seed 1 - %', md)
            self.assertIn('| es-vio on other scenes | 4 twins, events, seeds 1, 2, 3 draws | 1 of 4 hold (no restart, '
                          "median at most 1.5x the default scene's); 1 restarts, 1 failed draws |",
                          readme_block_of(out + '.json', 'scenes.json', d))

    def test_a_seed_screened_over_other_draws_is_an_error(self):
        with tempfile.TemporaryDirectory() as d:
            for frames in ('events', 'images'):
                write_screen(os.path.join(d, frames), [('a', [1.0] * 3, 1.0, 0.1, [0] * 3)])
                write_screen(os.path.join(d, 'seed1', frames), [('a', [1.0] * 5, 1.0, 0.1, [0] * 5)], draws=5)
            result = subprocess.run([sys.executable, REPORT, 'scenes', d, '1', 'cmd', '0 0 0', os.path.join(d, 'x')],
                                    capture_output=True, text=True)
            self.assertEqual(result.returncode, 2)
            self.assertIn('5 draws', result.stderr)


    def test_report_sh_refuses_bad_seeds_and_missing_screens_before_building_anything(self):
        with tempfile.TemporaryDirectory() as d:
            env = dict(os.environ, ES_BUILD_DIR=os.path.join(d, 'no-build'))
            script = os.path.join(SCRIPTS, 'report.sh')
            bad = subprocess.run(['bash', script, 'scenes', '--screens', d, '--seeds', '1,x'], capture_output=True,
                                 text=True, env=env)
            self.assertEqual(bad.returncode, 2)
            self.assertIn("--seeds: expected comma-separated integers, got '1,x'", bad.stderr)
            missing = subprocess.run(['bash', script, 'scenes', '--screens', d], capture_output=True, text=True, env=env)
            self.assertEqual(missing.returncode, 2)
            self.assertIn(f'no {d}/events/summary.json', missing.stderr)
            self.assertFalse(os.path.exists(env['ES_BUILD_DIR']))


class Verdict(unittest.TestCase):
    def sweep(self, d):
        """A raced sweep of 2 cells on 2 sequences, 5 draws: 20 runs planned, 14 run, one cell dropped."""
        with open(os.path.join(d, 'manifest.json'), 'w') as f:
            json.dump({'draws': 5, 'draw_seed': 0, 'race': 'per_sequence', 'cells': 2, 'version': 'v1',
                       'swept_keys': ['accumulator.event_window_size'], 'runs': [{}] * 20}, f)
        with open(os.path.join(d, 'results.csv'), 'w') as f:
            f.write('sequence,draw,status,wall_s\n')
            f.write(''.join(f'a,{k},ok,10\n' for k in range(5)) + ''.join(f'a,{k},missing,\n' for k in range(3, 5)))
            f.write(''.join(f'a,{k},failed,2\n' for k in range(3)) + ''.join(f'b,{k},ok,20\n' for k in range(6)))
        with open(os.path.join(d, 'cells.csv'), 'w') as f:
            f.write('sequence,accumulator.event_window_size,draws,eliminated_after\na,5000,5,\na,10000,3,3\n'
                    'b,5000,3,\nb,10000,3,\n')
        with open(os.path.join(d, 'paper_verdict.csv'), 'w') as f:
            f.write('sequence,Table 2 setting,in the best set,best cell,best set size,draws\n'
                    'a,event_window_size=10000,no,accumulator.event_window_size=5000,1,3\n'
                    'b,event_window_size=5000,yes,accumulator.event_window_size=5000,2,3\n'
                    'c,(not a cell of this grid),-,accumulator.event_window_size=5000,1,-\n')

    def test_the_verdict_counts_the_runs_and_their_time_and_fills_the_readme(self):
        with tempfile.TemporaryDirectory() as d:
            self.sweep(d)
            out = os.path.join(d, 'paper_verdict')
            report.verdict(d, 'scripts/report.sh verdict', '0 0 0', out)
            with open(out + '.json') as f:
                data = json.load(f)
            self.assertEqual((data['runs_planned'], data['runs_finished'], data['runs_failed']), (20, 14, 3))
            self.assertAlmostEqual(data['run_hours_one_core'], (5 * 10 + 3 * 2 + 6 * 20) / 3600)
            self.assertAlmostEqual(data['hours_on_two_cores'], data['run_hours_one_core'] / 2)
            self.assertAlmostEqual(data['full_grid_hours_on_two_cores'], 20 * (176 / 14) / 3600 / 2)  # the mean run
            self.assertEqual((data['in_best_set'], data['sequences'], data['cells_eliminated']), (1, 2, 1))
            with open(out + '.md') as f:
                md = f.read()
            self.assertIn('| b | event_window_size=5000 | yes | accumulator.event_window_size=5000 | 2 | 3 |', md)
            self.assertIn('Runs: 14 of the full grid\'s 20 (70 %); 4 not run yet, 3 of them failed', md)
            self.assertEqual(data['runs_pending'], 4)  # b's two cells lack draws 3 and 4; a's 10000 was dropped
            self.assertIn('best set on 1 of the 2 sequences whose Table 2 setting is a cell of the grid (3 sequences', md)
            results = os.path.join(d, 'results')
            os.makedirs(results)
            os.rename(out + '.json', os.path.join(results, 'paper_verdict.json'))
            block = report.verdict_block(results)
            self.assertTrue(block.startswith(report.VERDICT_BEGIN) and block.endswith(report.VERDICT_END))
            self.assertIn('| a | event_window_size=10000 | no | accumulator.event_window_size=5000 | 1 | 3 |', block)
            self.assertIn('In the best set on 1 of 2; best sets of 1-2 of the 2 cells; the race dropped 1 of 4 '
                          'sequence-cells; 14 of the full grid\'s 20 runs', block)
            self.assertIn('| paper\'s Table 2 over draws | 2 twins, 5 draws, race per_sequence | Table 2 setting in '
                          'the best set on 1 of 2; 14 of 20 runs', report.readme_block(results))

    def test_a_sweep_without_its_verdict_is_an_error_naming_the_file(self):
        with tempfile.TemporaryDirectory() as d:
            self.sweep(d)
            os.remove(os.path.join(d, 'paper_verdict.csv'))
            result = subprocess.run([sys.executable, os.path.join(SCRIPTS, 'report.py'), 'verdict', d, 'c', '0',
                                     os.path.join(d, 'out')], capture_output=True, text=True)
            self.assertEqual(result.returncode, 2)
            self.assertIn('paper_verdict.csv', result.stderr)


if __name__ == '__main__':
    unittest.main()
