#!/usr/bin/env python3
"""A Figure 5-style plot from a gait scenario: the ZMP of the scenario's formulation (the tube) and
of its nominal counterpart under the scenario's disturbance, per axis, against the ZMP box of the
plan, with the CoM; each run judged by tubempc's one definition of balance.

    PYTHONPATH=build/release/python python3 examples/python/figure5_zmp.py -o out/
    PYTHONPATH=build/release/python python3 examples/python/figure5_zmp.py \\
        --scenario datasets/scenarios/section4_is_mpc.yaml --push eq18 --generator adversarial --wbar 0.1

--push replaces the scenario's disturbance by a push of amplitude --wbar (what `tubempc margins`
applies): eq17 on xddot_c, eq18 on xdot_z, eq19 on xdot_c; the tube's W is then the push's box.
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import tubempc  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--scenario", default=str(ROOT / "datasets" / "scenarios" / "section3_lqr_tube.yaml"))
    p.add_argument("--push", choices=["eq17", "eq18", "eq19"], help="replace the disturbance by this push")
    p.add_argument("--generator", default="constant+", help="the push's generator (constant+, constant-, flip, random, adversarial)")
    p.add_argument("--wbar", type=float, default=0.12, help="the push's amplitude")
    p.add_argument("-o", "--out", default=".", help="output folder (figure5.png, figure5.pdf)")
    a = p.parse_args()

    scenario = tubempc.load_scenario(a.scenario)
    title = f"{pathlib.Path(a.scenario).name}: the scenario's disturbance"
    if a.push:
        scenario = scenario.with_push(a.push, a.generator, a.wbar)
        title = f"{pathlib.Path(a.scenario).name}: {a.push} push, {a.generator}, |w| <= {a.wbar:g}"
    tube_key = scenario.formulation
    nominal = scenario.nominal()
    runs = {}
    for label, s in [(tubempc.formulation(tube_key).label, scenario), (tubempc.formulation(nominal.formulation).label, nominal)]:
        try:
            runs[label] = tubempc.run(s)
        except tubempc.DegenerateSetError as e:  # the restriction is empty: the tube does not exist here
            print(f"{label}: not built: {e}")
    fig, axes = plt.subplots(2, 1, figsize=(10, 6.5), sharex=True)
    colours = ["#2ca02c", "#d62728"]
    widths = [2.6, 1.0]  # the tube drawn wider, so that it shows where the two runs coincide
    both = list(runs.values())
    identical = len(both) == 2 and np.array_equal(both[0].state, both[1].state)
    for axis, ax in enumerate(axes):
        any_run = next(iter(runs.values()))
        ax.fill_between(any_run.t, any_run.box_lower[:, axis], any_run.box_upper[:, axis], step="post", color="0.88",
                        label="ZMP box (plan)")
        for (label, r), c, lw in zip(runs.items(), colours, widths):
            verdict = "balanced" if r.balanced else "NOT balanced: " + r.balance_failure.split(";")[0]
            ax.plot(r.t, r.zmp[:, axis], color=c, lw=lw, label=f"ZMP, {label} ({verdict})")
            ax.plot(r.t, r.state[:, axis, 0], color=c, lw=lw * 0.7, ls="--", label=f"CoM, {label}")
        ax.set_ylabel(f"{'xy'[axis]} [m]")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("t [s]")
    note = " (the two runs are identical: the restriction never binds)" if identical else ""
    fig.suptitle(f"Figure 5 style: {title}{note}", fontsize=10)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=2, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.02 + 0.03 * ((len(labels) + 1) // 2), 1, 1))
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    fig.savefig(out / "figure5.png", dpi=120)
    fig.savefig(out / "figure5.pdf")
    for label, r in runs.items():
        print(f"{label}: min polygon margin {r.summary['min_polygon_margin']:.4f} m, "
              f"{'balanced' if r.balanced else 'NOT balanced: ' + r.balance_failure}")
    if identical:
        print("the two runs are identical, sample for sample: the restriction never binds here")
    print(f"wrote {out / 'figure5.png'} and figure5.pdf")


if __name__ == "__main__":
    main()
