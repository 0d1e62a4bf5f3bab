#!/usr/bin/python3
"""The Python half of scripts/report.sh and scripts/acceptance.sh: the header every generated
report starts with, the benchmark logs turned into results/benchmarks.md and .json, and the
README's results block. Subcommands:
  header TITLE COMMAND LOADAVG            the Markdown header of a report (date, command, commit,
                                          machine, load at the start)
  provenance COMMAND LOADAVG              the same as JSON
  benchmarks LOG_DIR COMMAND LOADAVG OUT  OUT.md and OUT.json from the benches' logs in LOG_DIR
                                          (KEY.log each, commands.tsv: KEY<tab>command)
  realism REALISM_MD COMMAND LOADAVG OUT  OUT.md: es-realism's table under the header
  speed LOG_DIR COMMAND LOADAVG OUT BASELINE
                                          OUT.md and OUT.json from es-bench-vio's logs
                                          speed.<build>.<twin>.<frames>.<repeat>.log (build: new or
                                          baseline, BASELINE its bin directory or empty)
  steadiness SCREENS COMMAND LOADAVG OUT  OUT.md and OUT.json from vio-screen.sh's summaries in
                                          SCREENS/events and SCREENS/images, each twin's medians
                                          beside VINS-Fusion's (sequences.yaml's vins_fusion)
  scenes SCREENS SEEDS COMMAND LOADAVG OUT
                                          OUT.md and OUT.json: the summaries in SCREENS/seed<S>/events
                                          and /images for each of the comma-separated SEEDS against
                                          the default scene's in SCREENS/events and /images
  verdict SWEEP COMMAND LOADAVG OUT       OUT.md and OUT.json: the paper grid's verdict from the
                                          files es-sweep collect writes in SWEEP (manifest.json,
                                          results.csv, cells.csv, paper_verdict.csv), its runs and
                                          their time
  readme README RESULTS_DIR               rewrites README's blocks between the results markers and
                                          the verdict markers from RESULTS_DIR/*.json (idempotent)
Needs /usr/bin/python3 (and python3-yaml for the steadiness report's VINS-Fusion column)."""
import csv
import datetime
import json
import math
import os
import re
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BEGIN, END = "<!-- results:begin -->", "<!-- results:end -->"
VERDICT_BEGIN, VERDICT_END = "<!-- verdict:begin -->", "<!-- verdict:end -->"


def fail(message):
    print("report.py: " + message, file=sys.stderr)
    sys.exit(2)


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown CPU"


# What the reports themselves write: a change there does not change what is measured, so it does
# not make the commit "dirty" (one report after another would otherwise name the tree dirty).
GENERATED = ("README.md", "results", "docs")


def commit():
    """git describe --always, and -dirty when a tracked file other than the generated ones differs."""
    try:
        name = subprocess.run(["git", "-C", ROOT, "describe", "--always"], capture_output=True, text=True,
                              check=True).stdout.strip()
        changed = subprocess.run(["git", "-C", ROOT, "diff", "--quiet", "HEAD", "--", "."] +
                                 [f":(exclude){g}" for g in GENERATED], capture_output=True)
        return name + ("-dirty" if changed.returncode else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def provenance(command, loadavg):
    """What produced a report; the date is SOURCE_DATE_EPOCH's when set (reproducible output)."""
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    now = (datetime.datetime.fromtimestamp(int(epoch), datetime.timezone.utc) if epoch
           else datetime.datetime.now(datetime.timezone.utc))
    return {"date_utc": now.strftime("%Y-%m-%d %H:%M UTC"), "command": command, "commit": commit(),
            "nproc": os.cpu_count(), "cpu": cpu_model(), "loadavg_at_start": loadavg.strip()}


def header_lines(title, p):
    load = p["loadavg_at_start"].split()
    load_text = " ".join(load[:3]) if len(load) >= 3 else p["loadavg_at_start"]
    return [f"# {title}", "",
            f"- date: {p['date_utc']}",
            f"- command: `{p['command']}`",
            f"- commit: `{p['commit']}` (git describe; -dirty when a tracked file other than README.md, results/ "
            "and docs/ differs)",
            f"- machine: {p['nproc']} cores, {p['cpu']}",
            f"- load at the start (1, 5, 15 min): {load_text}. Wall times on a loaded machine say more about "
            "its other jobs than about es; CPU times are the figures to compare, and they too rise with the load.",
            ""]


def write_atomic(path, text):
    tmp = f"{path}.tmp.{os.getpid()}"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def read(path):
    try:
        with open(path) as f:
            return f.read()
    except OSError:
        return ""


def number(text):
    return float(text) if text not in ("nan", "inf", "-nan") else None


# es-bench-io: "<what> <thread> wall S s R M events/s M MB/s | cpu S s R M events/s M MB/s"
IO_LINE = re.compile(r"^(?P<what>.+?)\s+(?P<thread>yes|no|-)\s+wall\s+(?P<wall_s>[\d.]+) s\s+(?P<wall_meps>[\d.]+) M events/s"
                     r"\s+[\d.]+ MB/s \| cpu\s+(?P<cpu_s>[\d.]+) s\s+(?P<cpu_meps>[\d.]+) M events/s")
# es-bench-accumulator: "decay polarity inner [wall] production [wall] frames/s real-timex"
ACC_LINE = re.compile(r"^(?P<decay>\w+)\s+(?P<polarity>rectify|keep)\s+(?P<inner>[\d.e+]+) \[\s*(?P<inner_wall>[\d.e+]+)\]"
                      r"\s+(?P<production>[\d.e+]+) \[\s*(?P<production_wall>[\d.e+]+)\]\s+(?P<frames_per_s>[\d.]+)\s+(?P<realtime>[\d.]+)x")
# es-bench-vio
VIO_RT = re.compile(r"real-time factor (?P<wall>[\d.]+) \(wall\), (?P<cpu>[\d.]+) \(CPU\)")
VIO_STAGE = re.compile(r"^\s{4}(?P<stage>\w+)\s+(?P<ms>[\d.]+)$")
VIO_RSS = re.compile(r"peak RSS (?P<mb>[\d.]+) MB")
VIO_SPAN = re.compile(r"sequence (?P<s>[\d.]+) s")


def parse_io(text):
    rows = []
    for line in text.splitlines():
        m = IO_LINE.match(line)
        if m:
            rows.append({"form": m["what"].strip(), "reader_thread": m["thread"],
                         **{k: number(m[k]) for k in ("wall_s", "wall_meps", "cpu_s", "cpu_meps")}})
    return rows


def parse_accumulator(text):
    return [{k: (m[k] if k in ("decay", "polarity") else number(m[k])) for k in ACC_LINE.groupindex}
            for m in map(ACC_LINE.match, text.splitlines()) if m]


def parse_sim(text):
    lines = [l.split() for l in text.splitlines() if l.strip()]
    if not lines or lines[0][0] != "twin":
        return []
    names = lines[0]
    return [dict(zip(names, [l[0]] + [number(v) for v in l[1:]])) for l in lines[1:] if len(l) == len(names)]


def parse_vio(text):
    m = VIO_RT.search(text)
    if not m:
        return None
    stages = {s["stage"]: number(s["ms"]) for s in map(VIO_STAGE.match, text.splitlines()) if s}
    rss, span = VIO_RSS.search(text), VIO_SPAN.search(text)
    return {"sequence_s": number(span["s"]) if span else None, "realtime_factor_wall": number(m["wall"]), "realtime_factor_cpu": number(m["cpu"]), "ms_per_frame": stages,
            "peak_rss_mb": number(rss["mb"]) if rss else None}


def benchmarks(log_dir, command, loadavg, out):
    p = provenance(command, loadavg)
    commands = dict(l.split("\t", 1) for l in read(os.path.join(log_dir, "commands.tsv")).splitlines() if "\t" in l)
    data = {"provenance": p, "commands": commands,
            "io": parse_io(read(os.path.join(log_dir, "io.log"))),
            "accumulator": parse_accumulator(read(os.path.join(log_dir, "accumulator.log"))),
            "sim": parse_sim(read(os.path.join(log_dir, "sim.log"))), "vio": []}
    for name in sorted(os.listdir(log_dir)):
        m = re.match(r"vio\.(?P<twin>.+)\.(?P<frames>events|images)\.log$", name)
        if m:
            parsed = parse_vio(read(os.path.join(log_dir, name)))
            if parsed:
                data["vio"].append({"twin": m["twin"], "frames": m["frames"], **parsed})
    lines = header_lines("Benchmarks", p)
    lines += ["Each section is one program's output, as printed, under the command that ran it "
              "(tools/bench/; the machine-readable figures are in benchmarks.json); $SCRATCH is the run's temporary "
              "directory, removed afterwards.", ""]
    for key, title in (("io", "Reading events (es-bench-io)"), ("accumulator", "Accumulating (es-bench-accumulator)"),
                       ("sim", "Rendering twins (es-bench-sim)")):
        lines += [f"## {title}", "", f"`{commands.get(key, '?')}`", "", "```",
                  read(os.path.join(log_dir, f"{key}.log")).rstrip(), "```", ""]
    lines += ["## The estimator (es-bench-vio)", ""]
    for name in sorted(os.listdir(log_dir)):
        m = re.match(r"vio\.(?P<twin>.+)\.(?P<frames>events|images)\.log$", name)
        if m:
            lines += [f"`{commands.get(name[:-4], '?')}`", "", "```", read(os.path.join(log_dir, name)).rstrip(), "```", ""]
    write_atomic(out + ".md", "\n".join(lines))
    write_atomic(out + ".json", json.dumps(data, indent=2) + "\n")


def realism(realism_md, command, loadavg, out):
    p = provenance(command, loadavg)
    body = read(realism_md)
    if not body:
        fail(f"{realism_md}: empty or missing")
    lines = header_lines("Realism: the twins against real DAVIS240C windows", p)
    lines += ["es-realism renders each twin of configs/realism.yaml over the half second before the end of a real "
              "event window of the shared data (same recording time) and compares the last 10,000 events of both. "
              "Ratios are twin / real; the translation windows are held to the target range, the rotation "
              "recordings have no ground truth here, so their twins move otherwise and carry no target. "
              "The pictures' real halves are derived from the ECD (CC BY-NC-SA 3.0).", ""]
    # es-realism's own title becomes a section under the report's.
    for l in body.rstrip().splitlines():
        m = re.match(r"^### (\S+) ", l)
        lines.append(re.sub(r"^### ", "## ", l))
        if m:  # es-realism --out writes one picture per case: the real frame left, the twin's right
            lines += ["", f"![real (left) and twin (right), {m[1]}](realism/{m[1]}.png)"]
    write_atomic(out + ".md", "\n".join(lines) + "\n")
    write_atomic(out + ".provenance.json", json.dumps(p, indent=2) + "\n")


# The estimator's target: 10x real time by CPU (3.3 ms per 30 Hz event frame, 4.2 per 24 Hz image).
SPEED_TARGET_REALTIME = 10.0
SPEED_LOG = re.compile(r"speed\.(?P<build>new|baseline)\.(?P<twin>.+)\.(?P<frames>events|images)\.(?P<repeat>\d+)\.log$")


def median(values):
    """The median of the values that are known (None without any)."""
    known = [v for v in values if v is not None]
    return statistics.median(known) if known else None


def speed_rows(log_dir):
    """Per build, twin and input: the median over the repeats of each stage's CPU ms per frame and of
    the total, with the repeats' totals."""
    runs = {}
    for name in sorted(os.listdir(log_dir)):
        m = SPEED_LOG.match(name)
        if not m:
            continue
        parsed = parse_vio(read(os.path.join(log_dir, name)))
        if not parsed or "total" not in parsed["ms_per_frame"]:
            fail(f"{os.path.join(log_dir, name)}: expected es-bench-vio's stage table with a total")
        runs.setdefault((m["build"], m["twin"], m["frames"]), []).append(parsed)
    rows = []
    for (build, twin, frames), parsed in sorted(runs.items()):
        stages = sorted({k for p in parsed for k in p["ms_per_frame"]})
        rows.append({"build": build, "twin": twin, "frames": frames, "repeats": len(parsed),
                     "sequence_s": parsed[0]["sequence_s"],
                     "total_ms": [p["ms_per_frame"]["total"] for p in parsed],
                     "median_ms_per_frame": {k: median([p["ms_per_frame"].get(k) for p in parsed]) for k in stages},
                     "median_realtime_factor_cpu": median([p["realtime_factor_cpu"] for p in parsed])})
    return rows


def speed(log_dir, command, loadavg, out, baseline):
    data = {"provenance": provenance(command, loadavg), "baseline": baseline or None,
            "target_realtime_factor": SPEED_TARGET_REALTIME, "rows": speed_rows(log_dir)}
    write_atomic(out + ".md", speed_markdown(data))
    write_atomic(out + ".json", json.dumps(data, indent=2) + "\n")


def speed_markdown(data):
    rows, baseline = data["rows"], data["baseline"]
    by_key = {(r["build"], r["twin"], r["frames"]): r for r in rows}
    new_rows = [r for r in rows if r["build"] == "new"]
    order = []
    for r in new_rows:
        if r["twin"] not in order:
            order.append(r["twin"])
    lines = header_lines("es-vio speed", data["provenance"])
    lines += [f"es-bench-vio on each twin, {new_rows[0]['repeats'] if new_rows else 0} runs per twin and input, one "
              "at a time on one core; each figure is the median over the runs of CPU ms per frame (30 Hz event "
              "frames; the rendered images come at the APS's 24 Hz), each stage's median on its own, so the stages "
              f"need not add up to the total. The target is {SPEED_TARGET_REALTIME:.0f}x real time by CPU: "
              f"{1000 / 30 / SPEED_TARGET_REALTIME:.1f} ms per event frame, {1000 / 24 / SPEED_TARGET_REALTIME:.1f} ms "
              "per image." +
              (f" The baseline is `{baseline}/es-bench-vio`, run alternately with this build in the same sitting."
               if baseline else ""), ""]
    for frames in ("events", "images"):
        chosen = [by_key[("new", t, frames)] for t in order if ("new", t, frames) in by_key]
        if not chosen:
            continue
        stages = ["tracking", "optimization", "marginalization", "event_reading", "frame_generation"]
        head = "| twin | s | ms per frame | x real time (CPU) | " + " | ".join(stages) + " | runs' totals |"
        if baseline:
            head += " baseline ms per frame | speed-up |"
        lines += [f"## {frames.capitalize()}", "", head, "|---" * (head.count("|") - 1) + "|"]
        for r in chosen:
            ms = r["median_ms_per_frame"]
            cells = [r["twin"], fmt(r["sequence_s"], 1), fmt(ms["total"], 3), fmt(r["median_realtime_factor_cpu"], 2)]
            cells += [fmt(ms.get(k), 3) for k in stages] + [" ".join(fmt(t, 3) for t in r["total_ms"])]
            if baseline:
                b = by_key.get(("baseline", r["twin"], frames))
                old = b["median_ms_per_frame"]["total"] if b else None
                cells += [fmt(old, 3), f"{old / ms['total']:.2f}x" if old and ms["total"] else "-"]
            lines.append("| " + " | ".join(cells) + " |")
        totals = [r["median_ms_per_frame"]["total"] for r in chosen]
        factors = [r["median_realtime_factor_cpu"] for r in chosen]
        met = sum(1 for f in factors if f is not None and f >= SPEED_TARGET_REALTIME)
        lines += ["", f"{frames}: median over the twins {fmt(median(totals), 3)} ms per frame, slowest "
                      f"{fmt(max(totals), 3)} ms; slowest {fmt(min(factors), 2)}x real time by CPU; {met} of "
                      f"{len(chosen)} twins at {SPEED_TARGET_REALTIME:.0f}x or more.", ""]
    return "\n".join(lines)


# The bar for the spread from draw to draw: sd of log position error per twin.
STEADINESS_SD = 0.10
# The bar for a twin on another scene: its median position error at most this many times the
# default scene's (and no restart, no failed draw).
SCENE_RATIO = 1.5


def screen_rows(summary):
    """A vio-screen.sh summary.json: the screen, and per twin its draws' position errors, the
    median position and yaw, the spread, the restarts over the draws and the draws without a result."""
    try:
        with open(summary) as f:
            screen = json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{summary}: {e}")
    rows = []
    try:
        for r in screen.get("sequences", []):
            restarts = [n for n in r.get("reinitializations", []) if n is not None]
            rows.append({"sequence": r["sequence"], "position_pct": r["position_pct"],
                         "median_position_pct": r["median_position_pct"],
                         "median_yaw_deg_per_m": r["median_yaw_deg_per_m"], "sd_log_position": r.get("sd_log_position"),
                         "restarts": sum(restarts), "failed_draws": sum(1 for x in r["position_pct"] if x is None)})
    except (KeyError, TypeError) as e:
        fail(f"{summary}: expected vio-screen.sh's rows ({e})")
    return screen, rows


def vins_fusion(catalog):
    """{sequence: {frames: (position %, yaw deg/m)}}: the figures at or below which es-vio's median is
    at or below VINS-Fusion's, as the acceptance takes them (scripts/acceptance_report.py, which
    reads sequences.yaml's vins_fusion blocks)."""
    import acceptance_report  # imported here: it imports this module for its report header
    return {name: {frames: acceptance_report.vins_fusion_targets(figures)
                   for frames, figures in by_frames.items()}
            for name, by_frames in acceptance_report.vins_fusion_figures(catalog).items()}


def steadiness(screens, command, loadavg, out, catalog=os.path.join(ROOT, "sequences.yaml")):
    p = provenance(command, loadavg)
    data = {"provenance": p, "sd_target": STEADINESS_SD, "inputs": {}}
    lines = header_lines("es-vio from draw to draw", p)
    lines += ["research/screening/vio-screen.sh over frame-clock draws (es-vio --draw k --draws N: the frame clock "
              "moved by k/N of a period; images: the estimator starts at image k), SE3 on seconds 3-8. Per twin: the "
              "median over the draws, the spread (standard deviation of log position error; a failed draw makes it "
              "'-') and the restarts of each draw.", ""]
    peer = vins_fusion(catalog)
    for frames in ("events", "images"):
        screen, rows = screen_rows(os.path.join(screens, frames, "summary.json"))
        steady = sum(1 for r in rows if r["sd_log_position"] is not None and r["sd_log_position"] <= STEADINESS_SD)
        for r in rows:
            target = peer.get(r["sequence"], {}).get(frames)
            r["vins_fusion_position_pct"], r["vins_fusion_yaw_deg_per_m"] = target or (None, None)
            r["ahead_of_vins_fusion"] = (None if target is None else
                                         finite(r["median_position_pct"]) and finite(r["median_yaw_deg_per_m"]) and
                                         r["median_position_pct"] <= target[0] and r["median_yaw_deg_per_m"] <= target[1])
        judged = [r for r in rows if r["ahead_of_vins_fusion"] is not None]
        ahead = sum(1 for r in judged if r["ahead_of_vins_fusion"])
        data["inputs"][frames] = {"draws": len(screen.get("draws", [])), "rows": rows, "steady_twins": steady,
                                  "ahead_of_vins_fusion": ahead, "judged_against_vins_fusion": len(judged),
                                  "geometric_mean_position_pct": screen.get("geometric_mean_position_pct"),
                                  "geometric_mean_yaw_deg_per_m": screen.get("geometric_mean_yaw_deg_per_m")}
        lines += [f"## {frames.capitalize()}, {len(screen.get('draws', []))} draws", "",
                  "| twin | position % per draw | median | sd of log position | yaw deg/m median | restarts | "
                  "VINS-Fusion position / yaw | at or below it |",
                  "|---|---|---|---|---|---|---|---|"]
        for r in rows:
            verdict = {None: "-", True: "yes", False: "no"}[r["ahead_of_vins_fusion"]]
            lines.append(f"| {r['sequence']} | {' '.join(fmt(x, 3) for x in r['position_pct'])} | "
                         f"{fmt(r['median_position_pct'], 3)} | {fmt(r['sd_log_position'], 3)} | "
                         f"{fmt(r['median_yaw_deg_per_m'], 3)} | {r['restarts']} | "
                         f"{fmt(r['vins_fusion_position_pct'], 3)} / {fmt(r['vins_fusion_yaw_deg_per_m'], 3)} | {verdict} |")
        behind = ", ".join(r["sequence"] for r in judged if not r["ahead_of_vins_fusion"]) or "none"
        lines += ["", f"{frames}: {steady} of {len(rows)} twins with a spread of at most {STEADINESS_SD:.2f}; geometric "
                      f"mean of the medians {fmt(screen.get('geometric_mean_position_pct'), 3)} % and "
                      f"{fmt(screen.get('geometric_mean_yaw_deg_per_m'), 3)} deg/m; "
                      f"{sum(r['restarts'] for r in rows)} restarts, {sum(r['failed_draws'] for r in rows)} failed draws; "
                      f"medians at or below VINS-Fusion's in position and yaw on {ahead} of {len(judged)} (not: {behind}).",
                  ""]
    write_atomic(out + ".md", "\n".join(lines))
    write_atomic(out + ".json", json.dumps(data, indent=2) + "\n")


def finite(value):
    return value is not None and math.isfinite(value)


def scenes(screens, seeds, command, loadavg, out):
    """es-vio on each twin rendered with other seeds against the default scene: per twin and seed
    the median over the draws, its ratio to the default scene's, the restarts and the draws without
    a result. A twin holds when, on every seed, no draw restarted or failed and the median is at
    most SCENE_RATIO times the default scene's."""
    seed_list = seeds.split(",")
    p = provenance(command, loadavg)
    data = {"provenance": p, "ratio_target": SCENE_RATIO, "seeds": seed_list, "inputs": {}}
    lines = header_lines("es-vio on other scenes", p)
    lines += [f"Each twin rendered again by es-sim with seed {', '.join(seed_list)} (`--seed`: the scene's layout and "
              "texture, the events' noise and the IMU's noise drawn anew; the motion is the recording's), then "
              "research/screening/vio-screen.sh over the same frame-clock draws as the default scene's screens (the "
              "steadiness report's), SE3 on seconds 3-8. Per twin and seed: the median position error over the draws, "
              "its ratio to the default scene's median, and the restarts and failed draws over the draws. A twin holds "
              f"when on every seed no draw restarted or failed and the median is at most {SCENE_RATIO:g}x the default "
              "scene's.", ""]
    for frames in ("events", "images"):
        base_screen, base = screen_rows(os.path.join(screens, frames, "summary.json"))
        # Each screen's own geometric mean of its twins' medians (vio-screen.sh's: none when a twin has none).
        means = {"default": base_screen.get("geometric_mean_position_pct")}
        per_seed = {}
        for seed in seed_list:
            screen, rows = screen_rows(os.path.join(screens, f"seed{seed}", frames, "summary.json"))
            if len(screen.get("draws", [])) != len(base_screen.get("draws", [])):
                fail(f"{screens}/seed{seed}/{frames}: {len(screen.get('draws', []))} draws, the default scene's "
                     f"screen {len(base_screen.get('draws', []))}")
            per_seed[seed] = {r["sequence"]: r for r in rows}
            means[f"seed{seed}"] = screen.get("geometric_mean_position_pct")
        rows = []
        for b in base:
            row = {"sequence": b["sequence"], "default": b, "seeds": {}}
            for seed in seed_list:
                r = per_seed[seed].get(b["sequence"])
                if r is None:
                    fail(f"{screens}/seed{seed}/{frames}/summary.json: no row for {b['sequence']}")
                ratio = (r["median_position_pct"] / b["median_position_pct"]
                         if finite(r["median_position_pct"]) and finite(b["median_position_pct"]) and
                         b["median_position_pct"] > 0 else None)
                holds = r["restarts"] == 0 and r["failed_draws"] == 0 and ratio is not None and ratio <= SCENE_RATIO
                row["seeds"][seed] = dict(r, ratio=ratio, holds=holds)
            row["holds"] = all(x["holds"] for x in row["seeds"].values())
            rows.append(row)
        held = sum(1 for r in rows if r["holds"])
        data["inputs"][frames] = {"draws": len(base_screen.get("draws", [])), "rows": rows, "twins_holding": held,
                                  "geometric_mean_position_pct": means}
        seed_heads = " | ".join(f"seed {seed}: median (x default), yaw, restarts, failed" for seed in seed_list)
        lines += [f"## {frames.capitalize()}, {len(base_screen.get('draws', []))} draws per twin and scene", "",
                  f"| twin | default scene: median, yaw, restarts | {seed_heads} | holds |",
                  "|---|---|" + "---|" * len(seed_list) + "---|"]
        for r in rows:
            d = r["default"]
            cells = [f"{fmt(x['median_position_pct'], 3)} (x{fmt(x['ratio'])}), {fmt(x['median_yaw_deg_per_m'], 3)}, "
                     f"{x['restarts']}, {x['failed_draws']}" for x in (r["seeds"][seed] for seed in seed_list)]
            lines.append(f"| {r['sequence']} | {fmt(d['median_position_pct'], 3)}, {fmt(d['median_yaw_deg_per_m'], 3)}, "
                         f"{d['restarts']} | {' | '.join(cells)} | {'yes' if r['holds'] else 'no'} |")
        lines += ["", f"{frames}: {held} of {len(rows)} twins hold on every seed; geometric mean of the medians "
                      + ", ".join(f"{k.replace('seed', 'seed ')} {fmt(v, 3)} %" for k, v in means.items())
                      + " ('-': a twin without a median).", ""]
    write_atomic(out + ".md", "\n".join(lines))
    write_atomic(out + ".json", json.dumps(data, indent=2) + "\n")


def read_csv(path):
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except OSError as e:
        fail(f"{path}: {e} (run es-sweep collect on the sweep first)")


def verdict(sweep, command, loadavg, out):
    """The paper grid's verdict (is each sequence's Table 2 setting in its best set?) with what the
    sweep cost: the runs it ran against the full grid's, and their time on one core and on two."""
    try:
        with open(os.path.join(sweep, "manifest.json")) as f:
            manifest = json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{os.path.join(sweep, 'manifest.json')}: {e}")
    runs = read_csv(os.path.join(sweep, "results.csv"))
    cells = read_csv(os.path.join(sweep, "cells.csv"))
    table = read_csv(os.path.join(sweep, "paper_verdict.csv"))
    finished = [r for r in runs if r["status"] in ("ok", "failed")]
    walls = [float(r["wall_s"]) for r in finished if r.get("wall_s") not in (None, "", "nan")]
    planned = len(manifest.get("runs", []))
    # The runs still to run: the draws that the cells left in the race (all, without a race) lack.
    eliminated = sum(1 for c in cells if c.get("eliminated_after"))
    pending = sum(manifest.get("draws", 1) - int(c["draws"]) for c in cells if not c.get("eliminated_after"))
    run_s = sum(walls)
    mean_s = run_s / len(walls) if walls else None
    judged = [r for r in table if r.get("in the best set") in ("yes", "no")]  # Table 2 a cell of the grid
    p = provenance(command, loadavg)
    data = {"provenance": p, "version": manifest.get("version"),
            "draws": manifest.get("draws"), "draw_seed": manifest.get("draw_seed"), "race": manifest.get("race"),
            "swept_keys": manifest.get("swept_keys"), "cells_per_sequence": manifest.get("cells"),
            "runs_planned": planned, "runs_finished": len(finished), "runs_pending": pending,
            "runs_failed": sum(1 for r in finished if r["status"] == "failed"),
            "sequence_cells": len(cells), "cells_eliminated": eliminated, "run_hours_one_core": run_s / 3600,
            "hours_on_two_cores": run_s / 3600 / 2, "mean_run_s": mean_s,
            "full_grid_hours_on_two_cores": planned * mean_s / 3600 / 2 if mean_s else None,
            "rows": table, "in_best_set": sum(1 for r in judged if r["in the best set"] == "yes"),
            "sequences": len(judged)}
    lines = header_lines("The paper's Table 2 settings over draws", p)
    lines += [f"es-sweep over {', '.join(data['swept_keys'] or [])}: {data['cells_per_sequence']} cells per sequence, "
              f"{data['draws']} draws (draw_seed {data['draw_seed']}), race {data['race']}; es {data['version']}. "
              "Per sequence: is the cell with the paper's Table 2 setting in the best set (the cells that a paired "
              "test on log errors, Holm-corrected, cannot tell from the best at 5 %)?", ""]
    lines += verdict_table(table)
    lines += ["", f"The Table 2 setting is in the best set on {data['in_best_set']} of the {data['sequences']} sequences "
                  f"whose Table 2 setting is a cell of the grid ({len(table)} sequences swept).", "",
              f"Runs: {len(finished)} of the full grid's {planned} ({100 * len(finished) / planned:.0f} %)"
              f"{f'; {pending} not run yet' if pending else ''}, {data['runs_failed']} of them "
              f"failed (no initialization or no score: a setting's failure, counted as the worst); {eliminated} "
              f"sequence-cells dropped by the race.",
              f"Time: the runs' wall times add up to {fmt(data['run_hours_one_core'], 2)} h (a mean of "
              f"{fmt(mean_s, 1)} s per run), {fmt(data['hours_on_two_cores'], 2)} h on 2 cores (two workers, one "
              f"run each at a time); the full grid would take about {fmt(data['full_grid_hours_on_two_cores'], 1)} h "
              "on 2 cores.", ""]
    write_atomic(out + ".md", "\n".join(lines))
    write_atomic(out + ".json", json.dumps(data, indent=2) + "\n")


def verdict_table(rows):
    """paper_verdict.csv's rows as a Markdown table, its columns in their order."""
    if not rows:
        return ["| (no verdict) |", "|---|"]
    keys = list(rows[0].keys())
    return (["| " + " | ".join(keys) + " |", "|---" * len(keys) + "|"] +
            ["| " + " | ".join(r.get(k, "") for k in keys) + " |" for r in rows])


def verdict_block(results):
    """The README's verdict table, from RESULTS_DIR/paper_verdict.json."""
    data = json.loads(read(os.path.join(results, "paper_verdict.json")) or "null")
    lines = [VERDICT_BEGIN, "<!-- written by scripts/report.sh verdict; edit the report, not this table -->"]
    if not data or not data.get("rows"):
        return "\n".join(lines + ["(no verdict measured yet: scripts/report.sh verdict --sweep DIR)", VERDICT_END])
    p = data["provenance"]
    lines += verdict_table(data["rows"])
    sizes = [int(r["best set size"]) for r in data["rows"] if r.get("best set size", "").isdigit()]
    lines += ["", f"In the best set on {data['in_best_set']} of {data['sequences']}; best sets of "
                  f"{min(sizes, default=0)}-{max(sizes, default=0)} of the {data['cells_per_sequence']} cells; the race "
                  f"dropped {data['cells_eliminated']} of {data['sequence_cells']} "
                  f"sequence-cells; {data['runs_finished']} of the "
                  f"full grid's {data['runs_planned']} runs, {fmt(data['hours_on_two_cores'], 2)} h on 2 cores (the full "
                  f"grid: about {fmt(data['full_grid_hours_on_two_cores'], 1)} h). "
                  f"[results/paper_verdict.md](results/paper_verdict.md), {p['date_utc']}, `{p['commit']}`.", VERDICT_END]
    return "\n".join(lines)


def fmt(value, digits=2):
    """A figure, or '-' for none (None, or the infinity a screen gives a twin with a failed draw)."""
    return "-" if value is None or not math.isfinite(value) else f"{value:.{digits}f}"


def readme_block(results):
    """The README's results table: a few headline figures per report, each linked to its report."""
    rows = []
    bench = json.loads(read(os.path.join(results, "benchmarks.json")) or "null")
    if bench:
        when = f"{bench['provenance']['date_utc']}, `{bench['provenance']['commit']}`"
        # The forms a user reads, each as es reads it by default: a directory's text, a deflated zip
        # (with its reader thread), a bag, and the binary cache of a second read.
        headline = ("directory: events.txt stream", "entry (default)", "bag (lz4): /dvs/events stream",
                    "cache stream (directory, cache hit)")
        for r in bench["io"]:
            if any(r["form"].endswith(h) for h in headline) and (r["reader_thread"] != "yes" or "(default)" in r["form"]):
                form = r["form"].replace(" (default)", "") + (", reader thread" if r["reader_thread"] == "yes" else "")
                rows.append(("reading events", form, f"{fmt(r['cpu_meps'], 1)} M events/s by CPU", "benchmarks.md", when))
        for r in bench["accumulator"][:1]:
            rows.append(("accumulating", f"{r['decay']} decay, {r['polarity']}", f"{r['inner']:.3g} events/s by CPU",
                         "benchmarks.md", when))
        for r in bench["sim"]:
            rows.append(("rendering a twin", f"{r['twin']}, {fmt(r.get('seconds'), 0)} s",
                         f"{fmt(r.get('x_real'), 2)}x real time by CPU, {fmt(r.get('rss_MB'), 0)} MB peak",
                         "benchmarks.md", when))
        for r in bench["vio"]:
            rows.append(("es-vio", f"{r['twin']} ({fmt(r.get('sequence_s'), 0)} s), {r['frames']}",
                         f"{fmt(r['realtime_factor_cpu'], 2)}x real time by CPU",
                         "benchmarks.md", when))
    fast = json.loads(read(os.path.join(results, "speed.json")) or "null")
    if fast:
        when = f"{fast['provenance']['date_utc']}, `{fast['provenance']['commit']}`"
        for frames in ("events", "images"):
            chosen = [r for r in fast["rows"] if r["build"] == "new" and r["frames"] == frames]
            if chosen:
                totals = [r["median_ms_per_frame"]["total"] for r in chosen]
                slowest = max(chosen, key=lambda r: r["median_ms_per_frame"]["total"])
                factors = [r["median_realtime_factor_cpu"] for r in chosen]
                met = sum(1 for f in factors if f is not None and f >= fast["target_realtime_factor"])
                rows.append(("es-vio speed", f"{len(chosen)} twins, {frames}, {fmt(median([r['sequence_s'] for r in chosen]), 0)} s",
                             f"median {fmt(median(totals), 2)} ms per frame by CPU, slowest {fmt(max(totals), 2)} "
                             f"({slowest['twin']}); {met} of {len(chosen)} at "
                             f"{fast['target_realtime_factor']:.0f}x real time or more", "speed.md", when))
    steady = json.loads(read(os.path.join(results, "steadiness.json")) or "null")
    if steady:
        when = f"{steady['provenance']['date_utc']}, `{steady['provenance']['commit']}`"
        for frames, r in steady["inputs"].items():
            rows.append(("es-vio over draws", f"{len(r['rows'])} twins, {frames}, {r['draws']} draws",
                         f"spread (sd of log position) at most {steady['sd_target']:.2f} on {r['steady_twins']} of "
                         f"{len(r['rows'])}; geometric mean of medians {fmt(r['geometric_mean_position_pct'], 3)} %; "
                         f"{sum(x['restarts'] for x in r['rows'])} restarts"
                         + (f"; medians at or below VINS-Fusion's on {r['ahead_of_vins_fusion']} of "
                            f"{r['judged_against_vins_fusion']}" if "ahead_of_vins_fusion" in r else ""),
                         "steadiness.md", when))
    other = json.loads(read(os.path.join(results, "scenes.json")) or "null")
    if other:
        when = f"{other['provenance']['date_utc']}, `{other['provenance']['commit']}`"
        for frames, r in other["inputs"].items():
            restarts = sum(x["restarts"] for row in r["rows"] for x in row["seeds"].values())
            failed = sum(x["failed_draws"] for row in r["rows"] for x in row["seeds"].values())
            rows.append(("es-vio on other scenes", f"{len(r['rows'])} twins, {frames}, seeds {', '.join(other['seeds'])}, "
                         f"{r['draws']} draws", f"{r['twins_holding']} of {len(r['rows'])} hold (no restart, median at "
                         f"most {other['ratio_target']:g}x the default scene's); {restarts} restarts, {failed} failed draws",
                         "scenes.md", when))
    ver = json.loads(read(os.path.join(results, "paper_verdict.json")) or "null")
    if ver:
        when = f"{ver['provenance']['date_utc']}, `{ver['provenance']['commit']}`"
        rows.append(("paper's Table 2 over draws", f"{ver['sequences']} twins, {ver['draws']} draws, race {ver['race']}",
                     f"Table 2 setting in the best set on {ver['in_best_set']} of {ver['sequences']}; "
                     f"{ver['runs_finished']} of {ver['runs_planned']} runs, {fmt(ver['hours_on_two_cores'], 2)} h on 2 cores",
                     "paper_verdict.md", when))
    real = json.loads(read(os.path.join(results, "realism.json")) or "null")
    real_p = json.loads(read(os.path.join(results, "realism.provenance.json")) or "null")
    if real:
        when = f"{real_p['date_utc']}, `{real_p['commit']}`" if real_p else "-"
        low, high = real.get("target", [None, None])
        for case in real.get("cases", []):
            if case.get("checked"):
                figures = ", ".join(f"{re.sub(r' [(].*[)]', '', f['name'])} {fmt(f['ratio'])}" for f in case.get("figures", []))
                verdict = "within" if case.get("pass") else "NOT within"
                rows.append(("realism", f"{case.get('sample')}, twin / real",
                             f"{figures}: {verdict} {fmt(low)}-{fmt(high)}", "realism.md", when))
    acc = json.loads(read(os.path.join(results, "acceptance.json")) or "null")
    if acc:
        p = acc.get("provenance", {})
        when = f"{p.get('date_utc', '-')}, `{p.get('commit', '-')}`"
        length = acc.get("meta", {}).get("duration", "?")
        for frames in ("events", "images"):
            runs = [r for r in acc.get("runs", []) if r.get("frames") == frames and r.get("position_pct") is not None]
            if runs:
                met = sum(1 for r in runs if r["position_pct"] <= r["paper_position_pct"])
                restarts = sum(int(r.get("reinitializations") or 0) for r in runs)
                rows.append(("acceptance", f"{len(runs)} twins, {frames}, {length}",
                             f"paper's position met on {met} of {len(runs)}; {restarts} restarts in all",
                             "acceptance.md", when))
        rows.append(("acceptance", "all checks", f"{acc.get('passed')} of {acc.get('checks')} passed", "acceptance.md", when))
    lines = [BEGIN,
             "<!-- written by scripts/report.sh readme from results/*.json; edit the reports, not this table -->",
             "| what | measured on | figure | report | when, commit |", "|---|---|---|---|---|"]
    lines += [f"| {a} | {b} | {c} | [{d}](results/{d}) | {e} |" for a, b, c, d, e in rows]
    if not rows:
        lines.append("| (no report yet) | | | | |")
    lines.append(END)
    return "\n".join(lines)


def replace_block(text, begin, end, block):
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    return head + block + tail


def readme(readme_path, results):
    text = read(readme_path)
    if BEGIN not in text or END not in text:
        fail(f"{readme_path}: no {BEGIN} ... {END} block")
    new = replace_block(text, BEGIN, END, readme_block(results))
    if VERDICT_BEGIN in new and VERDICT_END in new:
        new = replace_block(new, VERDICT_BEGIN, VERDICT_END, verdict_block(results))
    if new != text:
        write_atomic(readme_path, new)


def main(argv):
    if len(argv) < 2:
        fail(__doc__)
    command, args = argv[1], argv[2:]
    if command == "header" and len(args) == 3:
        print("\n".join(header_lines(args[0], provenance(args[1], args[2]))))
    elif command == "provenance" and len(args) == 2:
        print(json.dumps(provenance(args[0], args[1])))
    elif command == "benchmarks" and len(args) == 4:
        benchmarks(*args)
    elif command == "realism" and len(args) == 4:
        realism(*args)
    elif command == "steadiness" and len(args) == 4:
        steadiness(*args)
    elif command == "scenes" and len(args) == 5:
        scenes(*args)
    elif command == "speed" and len(args) == 5:
        speed(*args)
    elif command == "verdict" and len(args) == 4:
        verdict(*args)
    elif command == "readme" and len(args) == 2:
        readme(*args)
    else:
        fail(__doc__)


if __name__ == "__main__":
    main(sys.argv)
