#!/usr/bin/env python3
"""Sweeps the disturbance amplitude for every registered formulation and plots the balance margin:
the minimum signed distance of the true ZMP to the true support polygon over the walk (> 0: inside
at every sample), with the runs that are not balanced (tubempc's one definition: polygon, QPs, DCM)
marked, and no point where the formulation's restriction is empty (it does not exist there).
The closed loops run on a thread pool: tubempc releases the GIL, so every core works.

    PYTHONPATH=build/release/python python3 examples/python/margin_sweep.py -o out/
    PYTHONPATH=build/release/python python3 examples/python/margin_sweep.py --push eq19 --generator constant+ \\
        --scenario datasets/scenarios/section3_lqr_tube.yaml
"""
import argparse
import concurrent.futures
import csv
import os
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import tubempc  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


def cell(scenario, key, push, generator, wbar):
    s = scenario.with_push(push, generator, wbar)
    s.formulation = key
    try:
        r = tubempc.run(s)
    except tubempc.DegenerateSetError:
        return key, wbar, None, False
    return key, wbar, r.summary["min_polygon_margin"], r.balanced


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--scenario", default=str(ROOT / "datasets" / "scenarios" / "section4_is_mpc.yaml"))
    p.add_argument("--push", default="eq18", choices=["eq17", "eq18", "eq19"])
    p.add_argument("--generator", default="adversarial")
    p.add_argument("--max-wbar", type=float, default=0.5)
    p.add_argument("--points", type=int, default=26)
    p.add_argument("--threads", type=int, default=os.cpu_count())
    p.add_argument("-o", "--out", default=".", help="output folder (margin_sweep.png, .pdf, .csv)")
    a = p.parse_args()

    scenario = tubempc.load_scenario(a.scenario)
    keys = [f.key for f in tubempc.formulations()]
    amplitudes = np.linspace(0.0, a.max_wbar, a.points)
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.threads) as pool:
        results = list(pool.map(lambda kw: cell(scenario, kw[0], a.push, a.generator, float(kw[1])),
                                [(k, w) for k in keys for w in amplitudes]))
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "margin_sweep.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["formulation", "wbar", "built", "min_polygon_margin", "balanced"])
        for key, wbar, margin, balanced in results:
            w.writerow([key, repr(wbar), int(margin is not None), "" if margin is None else repr(margin), int(balanced)])

    fig, ax = plt.subplots(figsize=(9, 5.5))
    markers = "osD^v<>"
    for i, key in enumerate(keys):
        rows = [r for r in results if r[0] == key and r[2] is not None]
        if not rows:
            continue
        wb = np.array([r[1] for r in rows])
        m = np.array([r[2] for r in rows]) * 100
        ok = np.array([r[3] for r in rows])
        line, = ax.plot(wb, m, lw=1.2, marker=markers[i % len(markers)], ms=3.5, label=tubempc.formulation(key).label)
        ax.plot(wb[~ok], m[~ok], ls="none", marker="x", ms=8, mew=1.5, color=line.get_color())
    ax.axhline(0.0, color="black", lw=0.8)
    ax.plot([], [], ls="none", marker="x", color="black", label="not balanced")
    ax.set_xlabel(r"push amplitude $\bar w$ (" + a.push + ", " + a.generator + ")")
    ax.set_ylabel("balance margin: min ZMP distance inside the true polygon [cm]")
    ax.set_title(f"{pathlib.Path(a.scenario).name}: every registered formulation (no point: restriction empty)", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "margin_sweep.png", dpi=120)
    fig.savefig(out / "margin_sweep.pdf")
    print(f"{len(results)} closed loops on {a.threads} threads; wrote {out / 'margin_sweep.png'}, .pdf, .csv")


if __name__ == "__main__":
    main()
