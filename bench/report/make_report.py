#!/usr/bin/env python3
"""Folds the parts of scripts/run_bench.sh into one results/benchmark.md and one results/benchmark.csv.

Inputs (all written by the programs run_bench.sh runs, none edited by hand):
  --peer-dir DIR        peer_benchmark's benchmark.md (Markdown sections) and benchmark.csv (one row per
                        scenario and planner)
  --factory-md/-csv F   factory_speedup's stdout (a "## Factory" section) and its --csv (measure,workers,value,unit)
  --micro-json F        Google Benchmark JSON (--benchmark_out, aggregates only), repeatable
  --load, --source, --dirty, --setting KEY=VALUE ...   what run_bench.sh recorded before measuring
Output CSV: section,subject,variant,metric,value,unit - one figure per row, so the parts need no common
columns. Standard library only (python3 is the only requirement beyond the build).
"""
import argparse
import csv
import datetime
import os
import sys

import micro


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown CPU"


def unit_of(metric):
    """The unit a peer_benchmark column name ends in (time_median_ms -> ms, cost_m -> m)."""
    for suffix, unit in (("_ms", "ms"), ("_m", "m")):
        if metric.endswith(suffix):
            return unit
    return ""


def peer_rows(path):
    """peer_benchmark.csv, one figure per row: section planner (ours) or ompl."""
    with open(path, newline="") as f:
        for rec in csv.DictReader(f):
            scenario, planner = rec.pop("scenario"), rec.pop("planner")
            section = "planner" if planner == "lattice" else "ompl"
            for metric, value in rec.items():
                if value != "":
                    yield [section, scenario, planner, metric, value, unit_of(metric)]


def factory_rows(path):
    with open(path, newline="") as f:
        for rec in csv.DictReader(f):
            yield ["factory", "library build", rec["workers"], rec["measure"], rec["value"], rec["unit"]]


def quick_run_note(settings):
    """Names the settings below the issue's minimums, so that a quick try is never quoted as a result."""
    minimums = {"G2T_BENCH_REPS": 20, "G2T_OMPL_RUNS": 10, "G2T_OMPL_TIME_LIMIT": 10}
    low = [f"{k}={settings[k]} (issue minimum {m})" for k, m in minimums.items()
           if k in settings and float(settings[k]) < m]
    config = settings.get("G2T_FACTORY_CONFIG", "")
    if config and os.path.basename(config) != "paper.yaml":
        low.append(f"G2T_FACTORY_CONFIG={config} (not the paper library)")
    if not low:
        return ""
    return "**Quick run, not a result to quote:** " + "; ".join(low) + ".\n\n"


def header(args, settings):
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    knobs = " ".join(f"{k}={v}" for k, v in sorted(settings.items()))
    lines = [
        "# g2t benchmark: lattice planner, OMPL peer, factory, micro-benchmarks\n",
        "| | |",
        "| --- | --- |",
        f"| machine | {cpu_model()}, {os.cpu_count()} cores online (shared) |",
        f"| load average at start (1, 5, 15 min) | {args.load} |",
        f"| source | `{args.source}`" + (f"; uncommitted changes in: {args.dirty}" if args.dirty else "") + " |",
        f"| date | {now} |",
        f"| command | `scripts/run_bench.sh` with {knobs} |",
        "",
        "Wall-clock times on a shared machine: compare the ratios measured side by side in this run, not "
        "absolute times across runs.\n",
    ]
    return "\n".join(lines) + "\n" + quick_run_note(settings)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--peer-dir", required=True)
    ap.add_argument("--factory-md", required=True)
    ap.add_argument("--factory-csv", required=True)
    ap.add_argument("--micro-json", action="append", default=[])
    ap.add_argument("--load", default="unknown")
    ap.add_argument("--source", default="unknown", help="git describe --always --dirty")
    ap.add_argument("--dirty", default="", help="paths of measured code with uncommitted changes")
    ap.add_argument("--setting", action="append", default=[], help="KEY=VALUE as run")
    ap.add_argument("--extra-md", action="append", default=[], help="markdown files appended as they are")
    ap.add_argument("--out-dir", required=True)
    args = ap.parse_args()
    settings = dict(s.split("=", 1) for s in args.setting)

    runs, debug_library = micro.load(args.micro_json)
    with open(os.path.join(args.peer_dir, "benchmark.md")) as f:
        peer_md = f.read()
    with open(args.factory_md) as f:
        factory_md = f.read()
    md = header(args, settings) + peer_md + "\n" + factory_md + "\n" + micro.markdown(runs, debug_library)
    for path in args.extra_md:
        with open(path) as f:
            md += "\n" + f.read()

    rows = [["meta", "machine", "", "cpu", cpu_model(), ""],
            ["meta", "machine", "", "cores", str(os.cpu_count()), "count"],
            ["meta", "machine", "", "load_average_at_start", args.load, ""],
            ["meta", "source", "", "revision", args.source, ""],
            ["meta", "source", "", "uncommitted_changes", args.dirty, ""]]
    rows += [["meta", "setting", "", k, v, ""] for k, v in sorted(settings.items())]
    rows += list(peer_rows(os.path.join(args.peer_dir, "benchmark.csv")))
    rows += list(factory_rows(args.factory_csv))
    rows += micro.csv_rows(runs)

    os.makedirs(args.out_dir, exist_ok=True)
    with open(os.path.join(args.out_dir, "benchmark.md"), "w") as f:
        f.write(md)
    with open(os.path.join(args.out_dir, "benchmark.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["section", "subject", "variant", "metric", "value", "unit"])
        w.writerows(rows)
    sys.stdout.write(md)


if __name__ == "__main__":
    main()
