#!/usr/bin/python3
"""The Python half of scripts/acceptance.sh (bash runs the tools; this knows the catalog, the
render cache keys, the targets of issues 5 and 12 and the report). Subcommands:
  twins SEQUENCES_YAML [NAME...]        'name config seconds' per twin (all of the catalog's, or
                                        NAME...; seconds: the twin's own duration_s)
  key SEQUENCES_YAML CONFIG DURATION ES_SIM   the render cache key of one twin
  blackout CONFIG                       'start end' (s) of the config's first blackout
  report SEQUENCES_YAML OUT_DIR         results.csv, results.json, table.md from OUT_DIR/runs/
  publish OUT_DIR REPORT_MD             the dated report: REPORT_MD (the header of
                                        scripts/report.py, then table.md) and its .json
  paper-draws SEQUENCES_YAML SCREEN...  per twin of each vio-screen.sh directory, how many
                                        draws meet the event frames' targets (the paper's figures):
                                        one run of a chaotic estimator is one draw of many
Needs /usr/bin/python3 with PyYAML (Debian's python3-yaml)."""
import csv
import hashlib
import json
import math
import os
import sys

import yaml

import report as reports  # scripts/report.py: the header every generated report starts with

# The targets, all of them here. Issue 12, on the full-length replay twins, Table 2 settings,
# es-eval defaults: event frames at most MAX_REINITIALIZATIONS restarts, position at or below the
# paper's proposed column for the sequence (sequences.yaml's table1, read by paper_figures), yaw at
# or below the larger of the paper's figure and YAW_FLOOR_DEG_PER_M; the rendered images at least
# as good as the event frames (position and yaw) and within the restart bound too. Issue 5's
# initialization time and issue 12's speed (one core: measure with -j 1) on event frames. Issue 31:
# on both kinds of frames, position and yaw at or below those of the paper's estimator on the same
# twin's input (sequences.yaml's vins_fusion, read by vins_fusion_figures; vins_fusion_targets).
MAX_REINITIALIZATIONS = 1
YAW_FLOOR_DEG_PER_M = 0.05
INITIALIZED_BEFORE_S = 3.0  # every twin, both kinds of frames
REALTIME_AT_LEAST = 5.0     # event frames (30 Hz), one core
STAGES = ("tracking", "preintegration", "optimization", "marginalization")


def fail(message):
    print("acceptance_report.py: " + message, file=sys.stderr)
    sys.exit(2)


def load_yaml(path):
    try:
        with open(path) as f:
            return yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        fail(f"{path}: {e}")


def twins(catalog_file, names):
    catalog = load_yaml(catalog_file)
    sequences = catalog.get("sequences") or {}
    known = [n for n, s in sequences.items() if s.get("sim_twin")]
    for name in names:
        if name not in known:
            fail(f"{name}: not a twin of {catalog_file}; expected one of {', '.join(known)}")
    root = os.path.dirname(os.path.abspath(catalog_file))
    # As es::sweep::choose_twin: the replay twin needs the shared data's ground truth; without it
    # the analytic fallback stands in, and stderr says so.
    shared = os.environ.get("ES_SHARED_DIR") or os.path.join(root, "..", "shared")
    have_shared = os.path.isdir(shared)
    for name in names or known:
        entry = sequences[name]
        config = entry["sim_twin"]
        if not have_shared and entry.get("sim_twin_fallback"):
            config = entry["sim_twin_fallback"]
            print(f"{name}: the shared data is absent; analytic twin {config}", file=sys.stderr)
        path = os.path.join(root, config)
        print(name, path, f"{float(load_yaml(path).get('duration_s', 60)):g}")


def sha256_file(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def key(catalog_file, config, duration, es_sim):
    # What a render depends on: the config, the duration, the sensors es-sim takes from the catalog
    # (camera, extrinsics, IMU noise, rates) and es-sim itself.
    sensors = json.dumps(load_yaml(catalog_file).get("sensors"), sort_keys=True)
    h = hashlib.sha256()
    for part in (sha256_file(config), f"{float(duration):.9g}", sensors, sha256_file(es_sim)):
        h.update(part.encode() + b"\0")
    print(h.hexdigest()[:16])


def blackout(config):
    intervals = load_yaml(config).get("blackout") or []
    if not intervals:
        fail(f"{config}: no blackout: [{{start_s, end_s}}] interval")
    print(intervals[0]["start_s"], intervals[0]["end_s"])


def paper_figures(catalog_file):
    """{sequence: (position %, yaw deg/m)}: the paper's proposed column, as sequences.yaml has it."""
    sequences = load_yaml(catalog_file).get("sequences") or {}
    figures = {}
    for name, entry in sequences.items():
        proposed = ((entry or {}).get("table1") or {}).get("proposed") or {}
        if "position_pct" in proposed and "yaw_deg_per_m" in proposed:
            figures[name] = (float(proposed["position_pct"]), float(proposed["yaw_deg_per_m"]))
    return figures


def vins_fusion_figures(catalog_file):
    """{sequence: {"events"|"images": {"position_pct", "yaw_deg_per_m" (the median or None),
    "yaw_range" ((lowest, highest) of the draws or None)}}}: sequences.yaml's vins_fusion blocks."""
    sequences = load_yaml(catalog_file).get("sequences") or {}
    figures = {}
    for name, entry in sequences.items():
        block = (entry or {}).get("vins_fusion")
        if block is None:
            continue
        figures[name] = {}
        for frames in ("events", "images"):
            where = f"{catalog_file}: {name}: vins_fusion: {frames}"
            given = (block.get(frames) if isinstance(block, dict) else None) or {}
            try:
                yaw, yaw_range = given.get("yaw_deg_per_m"), given.get("yaw_deg_per_m_range")
                figures[name][frames] = {
                    "position_pct": float(given["position_pct"]),
                    "yaw_deg_per_m": None if yaw is None else float(yaw),
                    "yaw_range": None if yaw_range is None else tuple(float(v) for v in yaw_range),
                }
            except (KeyError, TypeError, ValueError, AttributeError):
                fail(f"{where}: expected {{position_pct, yaw_deg_per_m and/or yaw_deg_per_m_range: [lowest, highest]}}")
            f = figures[name][frames]
            if (f["yaw_range"] is not None and len(f["yaw_range"]) != 2) or (f["yaw_deg_per_m"] is None and f["yaw_range"] is None):
                fail(f"{where}: expected a yaw_deg_per_m or a yaw_deg_per_m_range: [lowest, highest]")
    return figures


def vins_fusion_targets(figures):
    """Position and yaw at or below which es-vio is at or below VINS-Fusion's median (None: no
    figures). Where only the draws' yaw range is known, its lowest draw: at or below that is at
    or below their median, whatever it was."""
    if not figures:
        return None, None
    yaw = figures["yaw_deg_per_m"]
    return figures["position_pct"], yaw if yaw is not None else figures["yaw_range"][0]


def event_targets(paper_position, paper_yaw):
    """Issue 12's position and yaw targets for event frames from the paper's figures (None: none)."""
    return paper_position, None if paper_yaw is None else max(paper_yaw, YAW_FLOOR_DEG_PER_M)


def paper_draws(catalog_file, screens):
    """A markdown table per screen: for each twin the draws whose position, and whose position and
    yaw, meet event_targets; a draw without a result meets none."""
    paper = paper_figures(catalog_file)
    for screen in screens:
        path = os.path.join(screen, "summary.json")
        summary = read_json(path)
        if summary is None:
            fail(f"{path}: cannot read it as JSON (is {screen} a research/screening/vio-screen.sh directory?)")
        try:
            rows = [(e["sequence"], list(e["position_pct"]), list(e["yaw_deg_per_m"])) for e in summary["sequences"]]
        except (TypeError, KeyError):
            rows = None
        if rows is None or any(len(position) != len(yaw) for _, position, yaw in rows):
            fail(f"{path}: expected research/screening/vio-screen.sh's summary: sequences, each with position_pct and "
                 "yaw_deg_per_m lists of one value per draw")
        print(f"{screen} ({summary.get('frames', '?')}): draws meeting the event frames' targets\n")
        print("| twin | draws | position | position and yaw | targets pos / yaw |")
        print("|---|---:|---:|---:|---|")
        for name, position, yaw in rows:
            position_target, yaw_target = event_targets(*paper.get(name, (None, None)))
            if position_target is None:
                print(f"| {name} | {len(position)} | - | - | no paper figures |")
                continue
            meets = [p is not None and p <= position_target for p in position]
            both = [m and y is not None and y <= yaw_target for m, y in zip(meets, yaw)]
            print(f"| {name} | {len(position)} | {sum(meets)} | {sum(both)} | {position_target:g} / {yaw_target:g} |")
        print()


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def read_states(path):
    """Frame times (pose stamp - td, s) of the rows of an es-vio --states CSV."""
    times = []
    with open(path) as f:
        rows = csv.DictReader(f)
        for row in rows:
            times.append(float(row["t"]) - float(row["td"]))
    return times


def fmt(value, digits, kind="f"):
    return "—" if value is None or (isinstance(value, float) and math.isnan(value)) else f"{value:.{digits}{kind}}"


def vins_fusion_cell(figures):
    """'position / yaw' of VINS-Fusion's figures: the yaw median, else the draws' range."""
    if not figures:
        return "—"
    yaw = figures["yaw_deg_per_m"]
    yaw_text = fmt(yaw, 3, "g") if yaw is not None else "–".join(fmt(v, 3, "g") for v in figures["yaw_range"])
    return f"{fmt(figures['position_pct'], 3, 'g')} / {yaw_text}"


def run_row(runs, name, frames, paper, events=None, peer=None):
    base = os.path.join(runs, f"{name}.{frames}")
    vio = read_json(base + ".json")
    if vio is None:
        return {"sequence": name, "frames": frames, "checks": 1, "failed_checks": "es-vio", "verdict": "ERROR",
                "note": f"no es-vio result, see runs/{name}.{frames}.log"}
    se3 = read_json(base + ".eval.json") or {}
    sim3 = read_json(base + ".sim3.json") or {}
    frames_n = max(vio.get("frames", 0), 1)
    stage = {s: vio.get("stage_ms", {}).get(s, 0.0) for s in STAGES}
    ms_per_frame = 1e3 * vio.get("wall_s", 0.0) / frames_n
    row = {
        "sequence": name, "frames": frames,
        "position_pct": se3.get("mean_position_error_pct"),
        "yaw_deg_per_m": se3.get("mean_yaw_error_deg_per_m"),
        "sim3_scale": (sim3.get("alignment") or {}).get("s"),
        "initialized_at_s": vio.get("initialized_at_s"),
        "reinitializations": vio.get("reinitializations"),
        "failures": len(vio.get("failures", [])),
        "poses": vio.get("poses"),
        "realtime_factor": vio.get("realtime_factor"),
        # By CPU time: the wall clock of a loaded machine says little about one core's speed.
        "realtime_factor_cpu": (vio["sequence_s"] / vio["cpu_s"]) if vio.get("cpu_s") and vio.get("sequence_s") else None,
        **{f"ms_{s}": stage[s] for s in STAGES},
        "ms_other": ms_per_frame - sum(stage.values()),
        "ms_per_frame": ms_per_frame,
    }
    eval_error = base + ".eval.err"
    row["note"] = ""
    if not se3 and os.path.exists(eval_error):
        message = open(eval_error).read().strip().splitlines()
        row["note"] = message[-1].removeprefix("es-eval: ") if message else "es-eval gave no result"
    # The checks that apply to this run (the targets at the top of this file). Images are held to
    # the events' figures of the same twin (`events`, that run's row) where those exist.
    checks = []
    paper_position, paper_yaw = paper.get(name, (None, None))
    row["paper_position_pct"], row["paper_yaw_deg_per_m"] = paper_position, paper_yaw
    if frames == "events":
        position_target, yaw_target = event_targets(paper_position, paper_yaw)
    else:
        position_target = (events or {}).get("position_pct")
        yaw_target = (events or {}).get("yaw_deg_per_m")
    if position_target is not None:
        checks.append((f"pos<={position_target:.3g}", row["position_pct"] is not None and row["position_pct"] <= position_target))
    if yaw_target is not None:
        checks.append((f"yaw<={yaw_target:.3g}", row["yaw_deg_per_m"] is not None and row["yaw_deg_per_m"] <= yaw_target))
    peer_figures = (peer or {}).get(name, {}).get(frames)
    row["vins_fusion"] = peer_figures
    row["vins_fusion_position_pct"], row["vins_fusion_yaw_target_deg_per_m"] = vins_fusion_targets(peer_figures)
    row["vins_fusion_yaw_deg_per_m"] = (peer_figures or {}).get("yaw_deg_per_m")
    row["vins_fusion_yaw_lowest_deg_per_m"], row["vins_fusion_yaw_highest_deg_per_m"] = (
        (peer_figures or {}).get("yaw_range") or (None, None))
    for metric, label, target in (("position_pct", "vf_pos", row["vins_fusion_position_pct"]),
                                  ("yaw_deg_per_m", "vf_yaw", row["vins_fusion_yaw_target_deg_per_m"])):
        if target is not None:
            checks.append((f"{label}<={target:.3g}", row[metric] is not None and row[metric] <= target))
    reinit = row["reinitializations"]
    checks.append((f"reinit<={MAX_REINITIALIZATIONS}", reinit is not None and reinit <= MAX_REINITIALIZATIONS))
    init = row["initialized_at_s"]
    checks.append((f"init<{INITIALIZED_BEFORE_S:g}s", init is not None and 0 <= init < INITIALIZED_BEFORE_S))
    if frames == "events":
        checks.append((f"rt>={REALTIME_AT_LEAST:g}", (row["realtime_factor_cpu"] or 0) >= REALTIME_AT_LEAST))
    row["position_target_pct"], row["yaw_target_deg_per_m"] = position_target, yaw_target
    row["checks"] = len(checks)
    row["failed_checks"] = " ".join(c for c, ok in checks if not ok)
    row["verdict"] = "PASS" if not row["failed_checks"] else "FAIL"
    return row


def blackout_result(runs):
    info = read_json(os.path.join(runs, "blackout.info.json"))
    vio = read_json(os.path.join(runs, "blackout.json"))
    if info is None:
        return None
    if vio is None:  # es-vio did not finish: not survived
        return {"blackout_s": [info["start_s"], info["end_s"]], "exit_status": info["exit_status"], "failures": [],
                "failures_in_blackout": 0, "reinitializations": 0, "poses_during_blackout": 0,
                "poses_after_blackout": 0, "first_pose_after_s": None, "checks": 1,
                "failed_checks": "es-vio gave no result, see runs/blackout.log", "verdict": "FAIL"}
    start, end, frame_s = info["start_s"], info["end_s"], 1.0 / 30
    failure_times = [float(f.split(" ", 1)[0]) for f in vio.get("failures", [])]
    frame_times = read_states(os.path.join(runs, "blackout.states.csv"))
    # The frame at the blackout's start still shows events from before it, the first frame after
    # its end shows new ones; the frames in between show none.
    during = sum(1 for t in frame_times if start + 0.5 * frame_s < t < end + 0.5 * frame_s)
    after = [t for t in frame_times if t > end]
    r = {
        "blackout_s": [start, end], "exit_status": info["exit_status"],
        "failures": vio.get("failures", []),
        "failures_in_blackout": sum(1 for t in failure_times if start <= t < end),
        "reinitializations": vio.get("reinitializations", 0),
        "poses_during_blackout": during, "poses_after_blackout": len(after),
        "first_pose_after_s": round(min(after) - end, 3) if after else None,
        "last_pose_s": round(max(frame_times), 3) if frame_times else None,
    }
    checks = [("exit 0", r["exit_status"] == 0), ("failure in blackout", r["failures_in_blackout"] >= 1),
              ("reinitialized", r["reinitializations"] >= 1), ("no poses from blackout frames", during == 0),
              ("poses after", len(after) > 0)]
    r["checks"] = len(checks)
    r["failed_checks"] = ", ".join(c for c, ok in checks if not ok)
    r["verdict"] = "PASS" if not r["failed_checks"] else "FAIL"
    return r


def report(catalog_file, out):
    runs = os.path.join(out, "runs")
    meta = read_json(os.path.join(out, "meta.json")) or {}
    paper, peer = paper_figures(catalog_file), vins_fusion_figures(catalog_file)
    rows = []
    for name in meta.get("twins", []):
        events = run_row(runs, name, "events", paper, peer=peer)
        rows += [events, run_row(runs, name, "images", paper, events if events["verdict"] != "ERROR" else None, peer)]
    determinism = read_json(os.path.join(runs, "determinism.json"))
    black = blackout_result(runs)

    commit = (meta.get("provenance") or {}).get("commit", "?")
    lines = [f"# VIO acceptance, issues 5, 12 and 31 ({commit}, {meta.get('duration', '?')}, -j {meta.get('jobs', '?')})",
             "", "| twin | frames | pos % | yaw deg/m | paper pos / yaw | VINS-Fusion pos / yaw | reinit | sim3 s | init s | poses | RT x CPU (wall) | ms/frame: track pre opt marg other | verdict |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["verdict"] == "ERROR":
            lines.append(f"| {r['sequence']} | {r['frames']} |" + " |" * 10 + f" ERROR: {r['note']} |")
            continue
        ms = " ".join(fmt(r[f"ms_{s}"], 1) for s in (*STAGES, "other"))
        verdict = r["verdict"] + (f" ({r['failed_checks']})" if r["failed_checks"] else "")
        if r["note"]:
            verdict += f"; es-eval: {r['note']}"
        paper_cell = f"{fmt(r['paper_position_pct'], 2)} / {fmt(r['paper_yaw_deg_per_m'], 2)}"
        lines.append(f"| {r['sequence']} | {r['frames']} | {fmt(r['position_pct'], 3)} | {fmt(r['yaw_deg_per_m'], 3)} | "
                     f"{paper_cell} | {vins_fusion_cell(r['vins_fusion'])} | {r['reinitializations']} | {fmt(r['sim3_scale'], 2)} | {fmt(r['initialized_at_s'], 2)} | {r['poses']} | "
                     f"{fmt(r['realtime_factor_cpu'], 2)} ({fmt(r['realtime_factor'], 2)}) | {ms} | {verdict} |")
    lines.append("")
    if any(r.get("vins_fusion") for r in rows):
        lines.append("VINS-Fusion: the paper's estimator on the same full-length twin's input, the median of its "
                     "draws (sequences.yaml's vins_fusion); a yaw range a–b: only the draws' range is known, and "
                     "vf_yaw is checked against its lowest draw.")
    checks = sum(r["checks"] for r in rows)
    passed = sum(r["checks"] - len(r["failed_checks"].split()) for r in rows)
    if determinism:
        ok = determinism["identical"]
        checks, passed = checks + 1, passed + (1 if ok else 0)
        lines.append(f"Determinism ({determinism['sequence']}, events, two runs, trajectory and states): "
                     f"{'PASS, bit-identical' if ok else 'FAIL, ' + determinism['difference']}")
    if black:
        checks += black["checks"]
        passed += black["checks"] - (len(black["failed_checks"].split(", ")) if black["failed_checks"] else 0)
        s, e = black["blackout_s"]
        lines.append(f"Blackout (poster_6dof, no events {s:g}-{e:g} s): {black['verdict']}"
                     + (f" ({black['failed_checks']})" if black["failed_checks"] else "")
                     + f"; failures in it {black['failures_in_blackout']}, reinitializations {black['reinitializations']}, "
                     f"poses from its frames {black['poses_during_blackout']}, first pose "
                     f"{fmt(black['first_pose_after_s'], 2)} s after it, {black['poses_after_blackout']} poses after it")
        for f in black["failures"]:
            lines.append(f"  - failure at {f}")
    if int(meta.get("jobs", 1)) > 1:
        lines.append(f"Real-time factors measured with -j {meta['jobs']}: runs shared the cores, not one-core figures.")
    lines.append(f"Checks passed: {passed} of {checks}")
    table = "\n".join(lines) + "\n"

    columns = ["sequence", "frames", "position_pct", "yaw_deg_per_m", "paper_position_pct", "paper_yaw_deg_per_m",
               "vins_fusion_position_pct", "vins_fusion_yaw_deg_per_m", "vins_fusion_yaw_lowest_deg_per_m",
               "vins_fusion_yaw_highest_deg_per_m", "vins_fusion_yaw_target_deg_per_m",
               "sim3_scale", "initialized_at_s",
               "reinitializations", "failures", "poses", "realtime_factor", "realtime_factor_cpu", *[f"ms_{s}" for s in STAGES], "ms_other",
               "ms_per_frame", "position_target_pct", "yaw_target_deg_per_m", "verdict", "failed_checks", "note"]
    write_atomic(os.path.join(out, "results.csv"), lambda f: write_csv(f, columns, rows))
    summary = {"meta": meta, "runs": rows, "determinism": determinism, "blackout": black,
               "checks": checks, "passed": passed}
    write_atomic(os.path.join(out, "results.json"), lambda f: json.dump(summary, f, indent=2))
    write_atomic(os.path.join(out, "table.md"), lambda f: f.write(table))
    sys.stdout.write(table)


def publish(out, report_md):
    summary = read_json(os.path.join(out, "results.json"))
    table = reports.read(os.path.join(out, "table.md"))
    if not summary or not table:
        fail(f"{out}: no results.json or table.md (run the report first)")
    provenance = summary["meta"].get("provenance") or {}
    lines = reports.header_lines("The estimator's acceptance", provenance)
    lines += ["es-vio on every twin's event frames (Table 2 settings) and rendered images, scored by es-eval "
              "(SE3 on 3-8 s; sim3 for the scale), against the paper's proposed column (a reference: see the "
              "README's known limits) and against VINS-Fusion, the paper's estimator, on the same twins' "
              "inputs (its medians over draws, sequences.yaml's vins_fusion), with one twin run twice for bit-identity and the event blackout twin. "
              "One run per twin is one draw of a chaotic process. The targets are at the top of "
              "scripts/acceptance_report.py.", ""]
    duration = summary["meta"].get("duration", "full-length")
    if duration.endswith(" s"):  # --duration S; otherwise "full-length" or the --twins directory
        lines += [f"These runs are {duration} of each twin (`--duration`), not the full-length acceptance: a quick "
                  "look, whose errors are not comparable with full-length ones.", ""]
    lines += ["#" + l if l.startswith("# ") else l for l in table.rstrip().splitlines()]
    reports.write_atomic(report_md, "\n".join(lines) + "\n")
    base = report_md[:-3] if report_md.endswith(".md") else report_md
    reports.write_atomic(base + ".json", json.dumps({"provenance": provenance, **summary}, indent=2) + "\n")


def write_csv(f, columns, rows):
    w = csv.DictWriter(f, fieldnames=columns, extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    w.writerows(rows)


def write_atomic(path, write):
    tmp = f"{path}.tmp.{os.getpid()}"
    with open(tmp, "w") as f:
        write(f)
    os.replace(tmp, path)


def main(argv):
    if len(argv) < 2:
        fail(__doc__)
    command, args = argv[1], argv[2:]
    if command == "twins" and args:
        twins(args[0], args[1:])
    elif command == "key" and len(args) == 4:
        key(*args)
    elif command == "blackout" and len(args) == 1:
        blackout(args[0])
    elif command == "report" and len(args) == 2:
        report(args[0], args[1])
    elif command == "publish" and len(args) == 2:
        publish(*args)
    elif command == "paper-draws" and len(args) >= 2:
        paper_draws(args[0], args[1:])
    else:
        fail(__doc__)


if __name__ == "__main__":
    main(sys.argv)
