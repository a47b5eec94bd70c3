#!/usr/bin/env python3
"""Medians and engine/baseline ratios from Google Benchmark JSON output (tests/bench/).

usage: tests/bench/summarize.py build/release/bench-results/bench_framework.json [more.json ...]

Reads the `median` aggregates (the binaries run 5 repetitions by default) and prints Markdown
tables: per-hop cost of the Fovea runtime beside raw oneTBB (bench_framework) and per-frame cost of
the threshold + morphology graph beside the OpenCV loop (bench_threshold_morph). Ratios are taken
between rows of the same file, i.e. of the same run. "cpu" columns scale the real-time figure by
process CPU time / real time: the share of the work that was computation rather than waiting for
a core on a loaded machine.
"""
import json
import re
import sys


def medians(path):
    with open(path) as f:
        data = json.load(f)
    rows = {}
    for b in data.get("benchmarks", []):
        if b.get("aggregate_name") != "median" or b.get("error_occurred"):
            continue
        name = re.sub(r"/process_time|/real_time", "", b["run_name"])
        parts = name.split("/")
        args = dict(p.split(":", 1) for p in parts[1:] if ":" in p)
        cpu_share = b["cpu_time"] / b["real_time"] if b["real_time"] else float("nan")
        rows[(parts[0], tuple(sorted(args.items())))] = (b, cpu_share)
    return data.get("context", {}), rows


def get(rows, family, **args):
    key = (family, tuple(sorted((k, str(v)) for k, v in args.items())))
    return rows.get(key)


def fmt(x, digits=0):
    return "—" if x is None else f"{x:.{digits}f}"


def ratio(a, b):
    return None if a is None or b is None or b == 0 else a / b


def counter(row, name, scale, cpu=False):
    if row is None:
        return None
    b, share = row
    return b[name] * scale * (share if cpu else 1)


def framework(rows):
    nodes = sorted({int(dict(k[1])["nodes"]) for k in rows if k[0] == "BM_Fovea" and "nodes" in dict(k[1])})
    if not nodes:
        return
    print("### bench_framework: ns per node hop (medians; ratio = Fovea / raw oneTBB try_put)\n")
    for threads in (1, 2):
        print(f"threads = {threads}\n")
        print("| N | Fovea | raw TBB try_put | raw TBB bounded | ratio | ratio to bounded "
              "| Fovea cpu | TBB try_put cpu | Fovea ns/frame |")
        print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
        for n in nodes:
            f = get(rows, "BM_Fovea", nodes=n, threads=threads)
            p = get(rows, "BM_RawTbbPut", nodes=n, threads=threads)
            q = get(rows, "BM_RawTbbBounded", nodes=n, threads=threads)
            fh, ph, qh = (counter(r, "ns_per_hop", 1e9) for r in (f, p, q))
            print(f"| {n} | {fmt(fh)} | {fmt(ph)} | {fmt(qh)} | {fmt(ratio(fh, ph), 2)} | {fmt(ratio(fh, qh), 2)} "
                  f"| {fmt(counter(f, 'ns_per_hop', 1e9, True))} | {fmt(counter(p, 'ns_per_hop', 1e9, True))} "
                  f"| {fmt(counter(f, 'ns_per_frame', 1e9))} |")
        print()


def threshold_morph(rows):
    if not any(k[0] == "BM_OpenCvLoop" for k in rows):
        return
    print("### bench_threshold_morph: ms per 640×480 frame (medians)\n")
    print("| run | real | cpu (process) |")
    print("|---|---:|---:|")
    labelled = []
    for key in sorted(k for k in rows if k[0] in ("BM_Fovea", "BM_OpenCvLoop")):
        label = key[0] + " " + " ".join(f"{k}={v}" for k, v in key[1])
        r = rows[key]
        labelled.append(label)
        print(f"| {label} | {fmt(counter(r, 'ms_per_frame', 1e3), 3)} | {fmt(counter(r, 'ms_per_frame', 1e3, True), 3)} |")
    print()
    print("| ratio | real | cpu |")
    print("|---|---:|---:|")
    pairs = [
        ("graph threads=1 / loop reuse, cv_threads=1", dict(threads=1, cv_threads=1), dict(fresh=0, cv_threads=1)),
        ("graph threads=1 / loop fresh, cv_threads=1", dict(threads=1, cv_threads=1), dict(fresh=1, cv_threads=1)),
        ("graph threads=2 / loop reuse, cv_threads=1", dict(threads=2, cv_threads=1), dict(fresh=0, cv_threads=1)),
        ("graph threads=1 / loop reuse, cv_threads=2", dict(threads=1, cv_threads=2), dict(fresh=0, cv_threads=2)),
    ]
    for label, fa, la in pairs:
        f, lp = get(rows, "BM_Fovea", **fa), get(rows, "BM_OpenCvLoop", **la)
        real = ratio(counter(f, "ms_per_frame", 1), counter(lp, "ms_per_frame", 1))
        cpu = ratio(counter(f, "ms_per_frame", 1, True), counter(lp, "ms_per_frame", 1, True))
        print(f"| {label} | {fmt(real, 3)} | {fmt(cpu, 3)} |")
    print()


def main(paths):
    if not paths:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    for path in paths:
        context, rows = medians(path)
        print(f"<!-- {path}: {context.get('date', '?')}, {context.get('num_cpus', '?')} CPUs, "
              f"load average {context.get('load_avg', '?')} -->\n")
        framework(rows)
        threshold_morph(rows)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
