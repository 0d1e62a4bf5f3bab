#!/usr/bin/env python3
"""Compares screens of research/screening/vio-screen.sh against a base screen, with the draws'
own spread.

  research/screening/screen_compare.py BASE_DIR NEW_DIR [NEW_DIR ...] [--json]

Each DIR holds a screen's summary.json. Per twin, the errors of all draws are taken as logs: the
twin's figure is the mean of the logs, and its uncertainty the variance of that mean (the draws'
sample variance over their number). A screen against the base is the mean over the twins of the
difference of those means, given as a ratio (x0.90: 10 % smaller errors), with one standard error
from the same variances. Single runs of es-vio on event frames move by ~2x from draw to draw, so
three draws resolve a ratio of about +-9 % (one standard error) over the 10 twins, nine draws about
+-5 % (DEVELOPERS.md, "How far a screen can see"). Twins missing from a screen, or with a draw that
gave no result, are left out of that comparison and named. Exit 2 on bad arguments or files.
"""
import json
import math
import sys

KEYS = (('position_pct', 'position'), ('yaw_deg_per_m', 'yaw'))


def fail(message):
    print(f'screen_compare.py: {message}', file=sys.stderr)
    sys.exit(2)


def load(directory):
    path = f'{directory}/summary.json'
    try:
        with open(path) as f:
            summary = json.load(f)
        return {row['sequence']: row for row in summary['sequences']}
    except OSError as e:
        fail(f'{path}: cannot read ({e.strerror})')
    except (ValueError, KeyError, TypeError) as e:
        fail(f'{path}: expected a vio-screen summary.json with "sequences" rows ({e})')


def log_mean(values):
    """Mean of the logs and the variance of that mean; None when a draw is missing or not positive."""
    if not values or any(v is None or not v > 0 for v in values):
        return None
    logs = [math.log(v) for v in values]
    mean = sum(logs) / len(logs)
    if len(logs) < 2:
        return mean, 0.0
    variance = sum((x - mean) ** 2 for x in logs) / (len(logs) - 1)
    return mean, variance / len(logs)


def compare(base, new):
    """Per key: the ratio, its standard error on the log, the twins compared, better on, left out."""
    result = {}
    for key, name in KEYS:
        diffs, variances, per_twin, left_out = [], [], {}, []
        for sequence in base:
            if sequence not in new:
                left_out.append(sequence)
                continue
            a, b = log_mean(base[sequence].get(key)), log_mean(new[sequence].get(key))
            if a is None or b is None:
                left_out.append(sequence)
                continue
            diffs.append(b[0] - a[0])
            variances.append(a[1] + b[1])
            per_twin[sequence] = math.exp(b[0] - a[0])
        n = len(diffs)
        result[name] = {
            'ratio': math.exp(sum(diffs) / n) if n else None,
            'log_standard_error': math.sqrt(sum(variances)) / n if n else None,
            'twins': n,
            'better_on': sum(1 for d in diffs if d < 0),
            'per_twin_ratio': per_twin,
            'left_out': left_out,
        }
    return result


def main(argv):
    as_json = '--json' in argv
    dirs = [a for a in argv if a != '--json']
    if len(dirs) < 2 or any(d.startswith('-') for d in dirs):
        fail('usage: screen_compare.py BASE_DIR NEW_DIR [NEW_DIR ...] [--json]')
    base = load(dirs[0])
    results = {d: compare(base, load(d)) for d in dirs[1:]}
    if as_json:
        print(json.dumps({'base': dirs[0], 'screens': results}, indent=1))
        return
    for d, r in results.items():
        line = [f'{d} against {dirs[0]}:']
        for _, name in KEYS:
            c = r[name]
            if c['ratio'] is None:
                line.append(f'{name} -')
                continue
            line.append(f"{name} x{c['ratio']:.3f} +- {c['log_standard_error']:.3f} "
                        f"(smaller on {c['better_on']} of {c['twins']})")
            if c['left_out']:
                line.append(f"[{name} leaves out {', '.join(c['left_out'])}]")
        print(' '.join(line))


if __name__ == '__main__':
    main(sys.argv[1:])
