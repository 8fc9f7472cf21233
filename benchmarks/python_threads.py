#!/usr/bin/env python3
"""The GIL released: a ThreadPoolExecutor sweep from Python on 1 and on 2 threads, in one run.

    PYTHONPATH=build/release/python python3 benchmarks/python_threads.py [--repetitions 5] [--json out.json]

The work is a batch of independent closed loops (tubempc.run of the Section 4 IS-MPC scenario
under eq. 18 pushes of different amplitudes, and of the Section 3 LQR tube), the same batch at
each thread count; the wall time of each repetition is measured and the median reported, with
the speed-up median(1 thread) / median(k threads). On a machine with k free cores and the GIL
released, the speed-up approaches k. This is a benchmark, not a test: it asserts nothing.
"""
import argparse
import concurrent.futures
import json
import os
import pathlib
import platform
import statistics
import time

import tubempc

ROOT = pathlib.Path(__file__).resolve().parents[1]


def batch(cells):
    return [(s, w) for s in cells for w in (0.02, 0.05, 0.08, 0.11, 0.14, 0.17, 0.2, 0.23)]


def one(item):
    s, w = item
    return tubempc.run(s.with_push("eq18", "adversarial", w)).summary["min_polygon_margin"]


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--repetitions", type=int, default=5)
    p.add_argument("--threads", type=int, nargs="*", default=[1, 2])
    p.add_argument("--json", help="write the measurements here")
    a = p.parse_args()
    scenarios = ROOT / "datasets" / "scenarios"
    cells = batch([tubempc.load_scenario(scenarios / "section4_is_mpc.yaml"), tubempc.load_scenario(scenarios / "section3_lqr_tube.yaml")])
    reference = [one(c) for c in cells]  # warm-up, and the answer every thread count must give
    times = {}
    for k in a.threads:
        times[k] = []
        for _ in range(a.repetitions):
            start = time.perf_counter()
            with concurrent.futures.ThreadPoolExecutor(max_workers=k) as pool:
                answer = list(pool.map(one, cells))
            times[k].append(time.perf_counter() - start)
            if answer != reference:
                raise SystemExit("a threaded sweep gave other numbers than the serial one")
    base = statistics.median(times[a.threads[0]])
    print(f"{len(cells)} closed loops per sweep, {a.repetitions} repetitions, {os.cpu_count()} cores, {platform.processor() or platform.machine()}")
    print("threads | median wall [s] | min [s] | speed-up vs 1 thread")
    print("---|---|---|---")
    result = {"cells": len(cells), "repetitions": a.repetitions, "cores": os.cpu_count(), "threads": {}}
    for k in a.threads:
        med = statistics.median(times[k])
        print(f"{k} | {med:.3f} | {min(times[k]):.3f} | {base / med:.2f}")
        result["threads"][str(k)] = {"median_s": med, "min_s": min(times[k]), "speedup": base / med, "times_s": times[k]}
    if a.json:
        pathlib.Path(a.json).write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
