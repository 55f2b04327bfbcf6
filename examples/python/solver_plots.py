#!/usr/bin/python3
"""Figures of the solver (docs/solver.md), computed with the current model.

Writes two PNG files into OUTDIR:

  solver_value.png    the certified upper bound W(T, B) on the value of
                      arriving at a site, over time remaining x battery, one
                      panel per free storage level (macro action set);
  solver_policy.png   the macro solver's greedy choice on arrival
                      (investigate or leave) over time remaining x battery,
                      one panel per importance (medium difficulty, full
                      storage): the learned policy's "threshold that varies
                      with the time remaining" is the boundary of the regions.

    PYTHONPATH=bindings/python /usr/bin/python3 examples/python/solver_plots.py docs/img

--quick uses a coarse grid (for the test suite).
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402

import rover_mdp as rm  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("outdir")
    ap.add_argument("--params", help="model parameter file (default: the built-in defaults)")
    ap.add_argument("--quick", action="store_true", help="coarse grid")
    args = ap.parse_args(argv)
    os.makedirs(args.outdir, exist_ok=True)
    model = rm.Model.from_file(args.params) if args.params else rm.Model()
    h, a = (0.1, 0.5) if args.quick else (0.03125, 0.1)
    s = rm.Solver(model, actions="macro", time_step=h, battery_step=a)
    s.run()
    V = s.value()
    P = s.policy_table()
    nt, nb, ns, _ = s.grid
    day = model["day_length"]
    cap = model["battery_capacity"]
    extent = [0.0, day, 0.0, cap]  # column k is time cell k; the x axis is inverted below

    fig, axes = plt.subplots(1, ns, figsize=(3.2 * ns, 3.2), sharey=True, constrained_layout=True)
    vmax = V.max()
    for st in range(ns):
        ax = axes[st]
        im = ax.imshow(V[:, :, st].T[::-1], extent=extent, aspect="auto", vmin=0, vmax=vmax, cmap="viridis")
        ax.set_title(f"{st} free storage unit{'s' if st != 1 else ''}")
        ax.set_xlim(day, 0.0)  # time remaining falls to the right, as the day goes
        ax.set_xlabel("time remaining (h)")
        for edge in (day / 3, 2 * day / 3):
            ax.axvline(edge, color="white", lw=0.8, ls=":")
    axes[0].set_ylabel("battery (Ah)")
    fig.colorbar(im, ax=axes, label="upper bound on the value at arrival")
    fig.suptitle(f"Solver (macro), grid {h:g} h x {a:g} Ah: value at arrival W(T, B); dotted: the solar window")
    fig.savefig(os.path.join(args.outdir, "solver_value.png"), dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(2, 5, figsize=(16, 6.4), sharex=True, sharey=True, constrained_layout=True)
    cmap = ListedColormap(["#d9d9d9", "#2c7fb8"])
    medium, full = 1, ns - 1
    for i in range(10):
        ax = axes[i // 5][i % 5]
        ax.imshow(P[:, :, full, medium, i].T[::-1], extent=extent, aspect="auto", cmap=cmap, vmin=0, vmax=1,
                  interpolation="nearest")
        ax.set_title(f"importance {i}")
        ax.set_xlim(day, 0.0)
        for edge in (day / 3, 2 * day / 3):
            ax.axvline(edge, color="black", lw=0.6, ls=":")
        if i // 5 == 1:
            ax.set_xlabel("time remaining (h)")
        if i % 5 == 0:
            ax.set_ylabel("battery (Ah)")
    fig.suptitle("Solver (macro): blue = investigate, grey = leave, on arrival at a medium site with full storage")
    fig.savefig(os.path.join(args.outdir, "solver_policy.png"), dpi=110)
    plt.close(fig)
    print(f"upper bound {s.upper:.3f}; wrote solver_value.png and solver_policy.png to {args.outdir}")


if __name__ == "__main__":
    main()
