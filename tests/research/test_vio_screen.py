#!/usr/bin/env python3
"""research/screening/vio-screen.sh: its bad arguments are exit 2 with a message that names them,
before any run (--clock-draws among them); a finished run is stale once the catalog changes."""
import os
import subprocess
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(__file__), '..', '..', 'research', 'screening', 'vio-screen.sh')


def screen(*args, catalog='sequences: {}\n'):
    # Stand-ins for the tools and the catalog, so that the checks before any run are what is tested,
    # whatever is built.
    with tempfile.TemporaryDirectory() as build:
        os.makedirs(os.path.join(build, 'bin'))
        os.makedirs(os.path.join(build, 'share', 'es'))
        with open(os.path.join(build, 'share', 'es', 'sequences.yaml'), 'w') as f:
            f.write(catalog)
        for tool in ('es-vio', 'es-eval'):
            path = os.path.join(build, 'bin', tool)
            with open(path, 'w') as f:
                f.write('#!/bin/sh\nexit 1\n')
            os.chmod(path, 0o755)
        return subprocess.run(['bash', SCRIPT, *args], capture_output=True, text=True,
                              env={**os.environ, 'ES_BUILD_DIR': build})


class BadArguments(unittest.TestCase):
    def test_a_clock_draw_count_that_is_not_a_positive_integer_is_exit_2(self):
        with tempfile.TemporaryDirectory() as twins:
            for bad in ('0', 'five', '-3'):
                done = screen('--twins', twins, '--clock-draws', bad)
                self.assertEqual(done.returncode, 2, bad)
                self.assertIn(f"--clock-draws: expected a positive integer, got '{bad}'", done.stderr)

    def test_a_missing_twin_is_exit_2_naming_it(self):
        with tempfile.TemporaryDirectory() as twins:
            done = screen('--twins', twins, '--clock-draws', '3', '--sequences', 'poster_6dof')
            self.assertEqual(done.returncode, 2)
            self.assertIn(f'no twin {twins}/poster_6dof', done.stderr)

    def test_an_f_threshold_draw_that_is_not_a_number_is_exit_2(self):
        with tempfile.TemporaryDirectory() as twins:
            os.makedirs(os.path.join(twins, 'poster_6dof'))
            open(os.path.join(twins, 'poster_6dof', 'groundtruth.txt'), 'w').close()
            done = screen('--twins', twins, '--draws', 'abc', '--sequences', 'poster_6dof', '--out',
                          os.path.join(twins, 'out'))
            self.assertEqual(done.returncode, 2)
            self.assertIn("--draws: 'abc' is not a number", done.stderr)



class FinishedRuns(unittest.TestCase):
    def test_a_changed_catalog_makes_a_finished_run_stale_and_the_same_one_keeps_it(self):
        with tempfile.TemporaryDirectory() as twins:
            os.makedirs(os.path.join(twins, 'poster_6dof'))
            open(os.path.join(twins, 'poster_6dof', 'groundtruth.txt'), 'w').close()
            out = os.path.join(twins, 'out')
            finished = os.path.join(out, 'poster_6dof.k0of1.eval.json')
            args = ('--twins', twins, '--clock-draws', '1', '--sequences', 'poster_6dof', '--out', out)
            screen(*args)
            with open(os.path.join(out, 'vio_k0of1.yaml')) as f:
                self.assertIn('catalog: ', f.read())
            open(finished, 'w').close()
            screen(*args)
            self.assertTrue(os.path.exists(finished), 'the same catalog keeps the finished run')
            screen(*args, catalog='sequences: {}\nestimator: {max_cnt: 150}\n')
            self.assertFalse(os.path.exists(finished), 'a changed catalog makes it stale')


if __name__ == '__main__':
    unittest.main()
