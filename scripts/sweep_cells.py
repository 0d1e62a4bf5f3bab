"""Reading a sweep's cells.csv, and replaying an F-Race over a sweep's finished runs.

Shared by draws_agreement.py and race_replay.py. Bad input raises CellsError with the file (and
line) and what was expected; the scripts print it and exit 2.
"""
import csv
import json
import os
import subprocess
import sys

FIXED_COLUMNS = {'sequence', 'draws', 'metric_median', 'metric_ci_low', 'metric_ci_high', 'yaw_median', 'yaw_ci_low',
                 'yaw_ci_high', 'in_best_set', 'best', 'eliminated_after'}


class CellsError(Exception):
    pass


def read_cells(sweep):
    """The rows of SWEEP/cells.csv, as es-sweep collect writes it."""
    path = os.path.join(sweep, 'cells.csv')
    try:
        with open(path, newline='') as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise CellsError(f'{path}: {e.strerror} (run es-sweep collect {sweep} first)')
    if not rows:
        raise CellsError(f'{path}: no cells')
    for n, row in enumerate(rows, start=2):
        for column in ('sequence', 'in_best_set', 'best', 'draws'):
            if row.get(column) is None:
                raise CellsError(f'{path}:{n}: expected a {column} column')
        if not row['draws'].isdigit():
            raise CellsError(f'{path}:{n}: expected a count of draws, got "{row["draws"]}"')
    return rows


def axes_of(rows):
    return [c for c in rows[0].keys() if c not in FIXED_COLUMNS]


def cell_name(row, axes):
    return ', '.join(row[a] for a in axes)


def by_sequence(rows):
    out = {}
    for row in rows:
        out.setdefault(row['sequence'], []).append(row)
    return out


def best(rows):
    """The best cell of one sequence's rows ('-' when there is none)."""
    axes = axes_of(rows)
    chosen = [cell_name(r, axes) for r in rows if r['best'] == 'true']
    return chosen[0] if chosen else '-'


def best_set(rows):
    axes = axes_of(rows)
    return [cell_name(r, axes) for r in rows if r['in_best_set'] == 'true']


def markdown_table(rows):
    columns = list(rows[0].keys())
    lines = ['| ' + ' | '.join(columns) + ' |', '|' + '---|' * len(columns)]
    lines += ['| ' + ' | '.join(row[c] for c in columns) + ' |' for row in rows]
    return '\n'.join(lines)


def default_es_sweep():
    """The checkout's build/bin/es-sweep ($ES_BUILD_DIR/bin) when it is built, else es-sweep on PATH."""
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    built = os.path.join(root, os.environ.get('ES_BUILD_DIR', 'build'), 'bin', 'es-sweep')
    return built if os.access(built, os.X_OK) else 'es-sweep'


def race_replay(sweep, es_sweep, scratch):
    """cells.csv of an F-Race (per sequence) over SWEEP's finished runs: a copy of its manifest with
    race: per_sequence beside the same runs/, collected by es-sweep collect in `scratch`."""
    manifest_file = os.path.join(sweep, 'manifest.json')
    try:
        with open(manifest_file) as f:
            manifest = json.load(f)
    except (OSError, ValueError) as e:
        raise CellsError(f'{manifest_file}: {e}')
    manifest['race'] = 'per_sequence'
    replay = os.path.join(scratch, os.path.basename(os.path.normpath(sweep)))
    os.makedirs(replay)
    with open(os.path.join(replay, 'manifest.json'), 'w') as f:
        json.dump(manifest, f)
    os.symlink(os.path.abspath(os.path.join(sweep, 'runs')), os.path.join(replay, 'runs'))
    try:
        done = subprocess.run([es_sweep, 'collect', replay, '--no-plots'], capture_output=True, text=True)
    except OSError as e:
        raise CellsError(f'{es_sweep}: {e.strerror} (build es-sweep, or name it with --es-sweep BIN)')
    if done.returncode != 0:
        raise CellsError(f'es-sweep collect {replay} failed: {done.stderr.strip()}')
    return read_cells(replay)


def race_summary(full_rows, raced_rows):
    """(runs of the race, runs of the full grid, whether the race's best set holds the full grid's
    best cell on every sequence, per sequence (race runs, full runs))."""
    full_best = {seq: best(rows) for seq, rows in by_sequence(full_rows).items()}
    holds = all(full_best[seq] in best_set(rows) for seq, rows in by_sequence(raced_rows).items())
    per_sequence = {seq: (sum(int(r['draws']) for r in rows),
                          sum(int(r['draws']) for r in by_sequence(full_rows)[seq]))
                    for seq, rows in by_sequence(raced_rows).items()}
    return (sum(int(r['draws']) for r in raced_rows), sum(int(r['draws']) for r in full_rows), holds, per_sequence)


def run_script(main, name):
    """Runs a script's main(), its CellsError printed with the script's name and exit 2."""
    try:
        sys.exit(main())
    except CellsError as e:
        print(f'{name}: {e}', file=sys.stderr)
        sys.exit(2)
