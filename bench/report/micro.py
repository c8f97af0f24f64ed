"""Google Benchmark JSON (aggregates only) -> the "Micro-benchmarks" section and CSV rows of the report.

Medians over --benchmark_repetitions; the coefficient of variation of the real time says how much the
shared machine disturbed a benchmark. "One A* expansion" has no benchmark of its own: it is derived from
an A* search benchmark's median time divided by its `expanded` counter (states expanded per search).
"""
import json
import os

# Benchmark name -> the hot path it measures (names not listed are reported under their own name).
HOT_PATHS = {
    "BM_MotionCollisionCheck": "one primitive's collision check",
    "BM_LookupHeuristic": "one HLUT look-up",
    "BM_AStarLookupTable": "one A* search (HLUT heuristic)",
    "BM_AStarEuclidean": "one A* search (Euclidean heuristic)",
    "BM_SweptFootprintBuild": "swept-footprint table (once per map resolution, not per plan)",
    "BM_PaperMotionFree": "one primitive's collision check, paper library",
    "BM_PaperFootprintBuild": "swept-footprint table, paper library, {} threads (0: all cores)",
    "BM_Straight8m": "one OCP solve: straight 8 m",
    "BM_Turn90To20x20": "one OCP solve: 90-degree turn to (20, 20) m",
    "BM_LaneChange2mIn30m": "one OCP solve: lane change 2 m in 30 m",
    "BM_EquilibriumChange0ToA": "one OCP solve: change of equilibrium",
    "BM_InfeasibleLaneChange2mIn20m": "one OCP solve: infeasible target (until the iteration cap)",
}
# A* benchmarks whose time / `expanded` counter is reported as "one A* expansion".
EXPANSION_SOURCES = ("BM_AStarLookupTable", "BM_AStarEuclidean")
_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
_STANDARD = {"name", "family_index", "per_family_instance_index", "run_name", "run_type", "repetitions",
             "repetition_index", "threads", "aggregate_name", "aggregate_unit", "iterations", "real_time",
             "cpu_time", "time_unit", "error_occurred", "error_message"}


def load(paths):
    """One dict per benchmark: program, name, repetitions, median real/cpu ns, cv, median counters; and
    the programs whose Google Benchmark library reports itself as a debug build."""
    runs, debug = {}, []
    for path in paths:
        with open(path) as f:
            data = json.load(f)
        program = os.path.basename(data.get("context", {}).get("executable", path))
        if data.get("context", {}).get("library_build_type") == "debug":
            debug.append(program)
        for b in data.get("benchmarks", []):
            if b.get("run_type") != "aggregate":
                continue
            key = (program, b["run_name"])
            r = runs.setdefault(key, {"program": program, "name": b["run_name"], "repetitions": b["repetitions"]})
            scale = _NS[b.get("time_unit", "ns")]
            if b["aggregate_name"] == "median":
                r["real_ns"] = b["real_time"] * scale
                r["cpu_ns"] = b["cpu_time"] * scale
                r["counters"] = {k: v for k, v in b.items() if k not in _STANDARD}
            elif b["aggregate_name"] == "cv":
                r["cv"] = b["real_time"]
    return [r for r in runs.values() if "real_ns" in r], debug


def hot_path(name):
    """The label of a benchmark; a family's instances (NAME/arg/repeats:5) get the family's label and
    the arguments (in place of {} if the label has one), without Google Benchmark's run options
    (repeats:, iterations:, min_time:, ...)."""
    if name in HOT_PATHS:
        return HOT_PATHS[name]
    family, *parts = name.split("/")
    args = "/".join(p for p in parts if ":" not in p and p != "real_time")
    if family not in HOT_PATHS:
        return name
    label = HOT_PATHS[family]
    if "{}" in label:  # the label says where its argument goes
        return label.format(args)
    return f"{label} ({args})" if args else label


# Row order of the table: the four hot paths first, then everything else as the programs ran it.
_ORDER = ("one primitive's collision check", "one A* expansion", "one A* search", "one HLUT look-up",
          "one OCP solve")


def _rank(label):
    return next((i for i, prefix in enumerate(_ORDER) if label.startswith(prefix)), len(_ORDER))


def fmt_time(ns):
    for unit, scale in (("s", 1e9), ("ms", 1e6), ("us", 1e3)):
        if ns >= scale:
            return f"{ns / scale:.3g} {unit}"
    return f"{ns:.3g} ns"


def _counters_text(counters):
    # per_expansion is the same derivation as the "one A* expansion" row, on CPU time; not repeated.
    return ", ".join(f"{k} {v:.4g}" for k, v in sorted(counters.items()) if k != "per_expansion")


def _expansions(runs):
    for r in runs:
        n = r["counters"].get("expanded", 0)
        if r["name"] in EXPANSION_SOURCES and n > 0:
            yield r, n


def markdown(runs, debug_library=()):
    if not runs:
        return "## Micro-benchmarks\n\nNo Google Benchmark results.\n"
    out = ["## Micro-benchmarks (Google Benchmark, medians over repetitions)\n",
           "bench_runtime's BM_Paper* benchmarks use the planner's library (G2T_LIBRARY) on the paper maps, "
           "its others the synthetic test library (tests/runtime, 40 m x 40 m map with two walls); bench_ocp "
           "solves on the paper rig (N = 40, Ipopt). CV: coefficient of variation of the real time over the "
           "repetitions (the shared machine's noise).\n",
           "| hot path | benchmark | repetitions | median real time | median CPU time | CV | counters (median) |",
           "| --- | --- | ---: | ---: | ---: | ---: | --- |"]
    rows = []
    for r in runs:
        cv = f"{100 * r['cv']:.1f} %" if "cv" in r else "-"
        label = hot_path(r["name"])
        rows.append((label, f"| {label} | {r['program']} {r['name']} | {r['repetitions']} | {fmt_time(r['real_ns'])} "
                            f"| {fmt_time(r['cpu_ns'])} | {cv} | {_counters_text(r['counters'])} |"))
    for r, n in _expansions(runs):
        label = f"one A* expansion (derived: {r['name']} time / expanded {n:.0f})"
        rows.append((label, f"| {label} | {r['program']} {r['name']} | {r['repetitions']} "
                            f"| {fmt_time(r['real_ns'] / n)} | {fmt_time(r['cpu_ns'] / n)} | - | |"))
    out += [text for _, text in sorted(rows, key=lambda row: _rank(row[0]))]
    if debug_library:
        out.append(f"\nGoogle Benchmark's own library is a debug build ({', '.join(debug_library)}; Debian's "
                   "libbenchmark): that affects its set-up and reporting only; the timed loop is inlined from its "
                   "header into the benchmark programs, built in Release with the measured code.")
    return "\n".join(out) + "\n"


def csv_rows(runs):
    rows = []
    for r in runs:
        base = ["micro", r["name"], r["program"]]
        rows.append(base + ["real_time_median", f"{r['real_ns']:.6g}", "ns"])
        rows.append(base + ["cpu_time_median", f"{r['cpu_ns']:.6g}", "ns"])
        rows.append(base + ["repetitions", str(r["repetitions"]), "count"])
        if "cv" in r:
            rows.append(base + ["real_time_cv", f"{r['cv']:.4g}", "fraction"])
        rows += [base + [f"counter_{k}", f"{v:.6g}", "s" if k == "per_expansion" else ""]
                 for k, v in sorted(r["counters"].items())]
    for r, n in _expansions(runs):
        base = ["micro", "astar_expansion_derived", f"{r['program']} {r['name']}"]
        rows.append(base + ["real_time_median", f"{r['real_ns'] / n:.6g}", "ns"])
        rows.append(base + ["cpu_time_median", f"{r['cpu_ns'] / n:.6g}", "ns"])
    return rows
