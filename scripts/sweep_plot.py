# Plots of a sweep (docs/sweep.md): run by `rover-mdp sweep --plot DIR` as
#   /usr/bin/python3 sweep_plot.py DIR
# Reads DIR/summary.csv and DIR/spec.json and writes DIR/plot-<parameter>.png
# for each swept parameter (one with two or more values): the mean over the
# seeds and its 95% interval against that parameter, one line per policy,
# the other parameters at their first value, named in the plot ("held
# fixed: ..."); a solve policy's certified upper bound as a dashed line of
# its colour. Needs python3-matplotlib.
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


# The save rule of both plotting scripts, which are installed side by side.
from experiment_plot import save_atomic  # noqa: E402


def main(argv):
    if len(argv) != 2:
        print("usage: sweep_plot.py DIR", file=sys.stderr)
        return 2
    folder = argv[1]
    with open(os.path.join(folder, "spec.json"), encoding="utf-8") as f:
        spec = json.load(f)
    params = spec.get("params", {})
    with open(os.path.join(folder, "summary.csv"), encoding="utf-8", newline="") as f:
        rows = list(csv.DictReader(f))
    swept = [name for name, values in params.items() if len(values) >= 2]
    if not swept:
        print("sweep_plot.py: no parameter with two or more values: nothing to plot", file=sys.stderr)
        return 0
    first = {name: float(values[0]) for name, values in params.items()}
    shown_first = {name: json.dumps(values[0]) for name, values in params.items()}
    for name in swept:
        fig, ax = plt.subplots(figsize=(6, 4))
        policies = []
        for r in rows:
            if r["policy"] not in policies:
                policies.append(r["policy"])
        for pol in policies:
            pts = []
            for r in rows:
                if r["policy"] != pol:
                    continue
                if any(float(r[o]) != first[o] for o in params if o != name):
                    continue
                x, m = float(r[name]), float(r["mean"])
                lo = float(r["ci95_low"]) if r["ci95_low"] else math.nan
                hi = float(r["ci95_high"]) if r["ci95_high"] else math.nan
                up = float(r["upper"]) if r.get("upper") else math.nan
                pts.append((x, m, lo, hi, up))
            if not pts:
                continue
            pts.sort()
            xs = [p[0] for p in pts]
            line, = ax.plot(xs, [p[1] for p in pts], marker="o", label=pol)
            if not any(math.isnan(p[2]) for p in pts):
                ax.fill_between(xs, [p[2] for p in pts], [p[3] for p in pts], alpha=0.2, color=line.get_color())
            if not any(math.isnan(p[4]) for p in pts):
                ax.plot(xs, [p[4] for p in pts], linestyle="--", color=line.get_color(),
                        label=pol + " (upper bound)")
        ax.set_xlabel(name)
        ax.set_ylabel("mean total reward (over seeds, 95% interval)")
        ax.set_title(spec.get("name", "sweep"), fontsize="medium", wrap=True)
        fixed = [f"{o} = {shown_first[o]}" for o in params if o != name]
        if fixed:
            # In the plot itself, so that a copied figure still says it.
            ax.text(0.01, 0.01, "held fixed: " + ", ".join(fixed), transform=ax.transAxes, fontsize="small",
                    va="bottom", ha="left", bbox={"facecolor": "white", "alpha": 0.8, "edgecolor": "none"})
        ax.legend(fontsize="small")
        fig.tight_layout()
        out = os.path.join(folder, f"plot-{name}.png")
        save_atomic(fig, out)
        plt.close(fig)
        print(out + (" (held fixed: " + ", ".join(fixed) + ")" if fixed else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
