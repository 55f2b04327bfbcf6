# Plots of the experiments (docs/learners.md, docs/variants.md): run by
# `rover-mdp experiment learners|variants --plot DIR` as
#   /usr/bin/python3 experiment_plot.py learners|variants JSON PNG
# JSON is the experiment's --format json document (the command saves it as
# DIR/<experiment>.json); PNG is written.
#   learners: the learning curves, mean return over the seeds and its 95%
#     t interval against the learning episodes (log scale), one line and one
#     colour per learner (solid: the macro actions, dashed: the primitive
#     ones), and the solver's bounds of each action set in the experiment as
#     horizontal lines (upper bound dashed, its policy's simulated value
#     dotted). The interval is clipped to what the mean can be: returns are
#     never negative, and no policy of an action set beats its solver upper
#     bound; a note in the plot says so, and that a few seeds make it wide.
#   variants: per K x difficulty cell, each policy's mean with its 95%
#     interval (1.96 se) and the solver's bracket [lower, upper] where it
#     has one; beside it, the value of choice and the value of information
#     with their bounds.
# Members the script does not know are ignored, so that the documents can
# grow. Needs python3-matplotlib.
import json
import os
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ACTION_STYLE = {"macro": "-", "primitive": "--"}
BOUND_COLOR = {"macro": "0.35", "primitive": "0.0"}


def learner_colours(n):
    """n distinct colours: matplotlib's ten, then Dark2's eight, then
    tab20's lighter shades, cycling only past 38 learners."""
    cmaps = [plt.get_cmap("tab10"), plt.get_cmap("Dark2")]
    pool = [c(i) for c in cmaps for i in range(c.N)]
    light = plt.get_cmap("tab20")
    pool += [light(i) for i in range(1, 20, 2)]
    return [pool[i % len(pool)] for i in range(n)]


def upper_bound(doc, actions):
    """The solver's upper bound on the mean return of a policy over
    `actions`, if the document has one: a primitive policy is bounded by the
    primitive bound only, a macro one by either (the macro actions are some
    of the primitive policies)."""
    opt = doc.get("optimum", {})
    known = {a: opt[a]["upper"] for a in ("macro", "primitive")
             if isinstance(opt.get(a), dict) and isinstance(opt[a].get("upper"), (int, float))}
    if actions == "macro" and known:
        return min(known.values())
    return known.get("primitive")


def clipped_interval(mean, half, upper):
    """The 95% interval [mean - half, mean + half] clipped to the attainable
    range [0, upper] (upper None: no upper limit known)."""
    lo = max(0.0, mean - half)
    hi = mean + half if upper is None else min(upper, mean + half)
    return lo, max(lo, hi)


def save_atomic(fig, path):
    """The project's save rule (docs/hardening.md): a new temporary beside
    path (O_EXCL, never a planted symlink), fsync, then a rename over it; a
    FIFO, device or directory at path is refused."""
    if os.path.lexists(path) and not os.path.isfile(path):
        raise SystemExit(f"{path} exists and is not a regular file; a save replaces only a regular file")
    folder, base = os.path.split(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".rover-tmp." + str(os.getpid()) + ".", suffix="." + base[:120], dir=folder)
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.fchmod(fd, 0o666 & ~umask)  # mkstemp's 0600 would hide the plot from the group
        with os.fdopen(fd, "wb") as f:
            fig.savefig(f, format="png", dpi=100)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def plot_learners(doc, png):
    fig, ax = plt.subplots(figsize=(9, 6))
    learners = [x for x in doc.get("learners", []) if x.get("curve")]
    colours = learner_colours(len(learners))
    clipped = False
    for learner, color in zip(learners, colours):
        curve = learner["curve"]
        xs = [p["episodes"] for p in curve]
        means = [p["mean"] for p in curve]
        upper = upper_bound(doc, learner.get("actions"))
        bands = [clipped_interval(p["mean"], p.get("ci95", 0.0), upper) for p in curve]
        clipped |= any(lo > p["mean"] - p.get("ci95", 0.0) or hi < p["mean"] + p.get("ci95", 0.0)
                       for (lo, hi), p in zip(bands, curve))
        style = ACTION_STYLE.get(learner.get("actions"), "-")
        ax.plot(xs, means, style, marker="o", markersize=3, color=color, label=learner.get("name"))
        ax.fill_between(xs, [b[0] for b in bands], [b[1] for b in bands], color=color, alpha=0.15, linewidth=0)
    opt = doc.get("optimum", {})
    for actions in ("macro", "primitive"):
        bound = opt.get(actions)
        if not isinstance(bound, dict):
            continue
        color = BOUND_COLOR[actions]
        if isinstance(bound.get("upper"), (int, float)):
            ax.axhline(bound["upper"], color=color, linestyle=(0, (6, 3)), linewidth=1,
                       label=f"solver upper bound ({actions})")
        lower = bound.get("lower")
        if isinstance(lower, dict) and isinstance(lower.get("mean"), (int, float)):
            ax.axhline(lower["mean"], color=color, linestyle=":", linewidth=1,
                       label=f"solver policy, simulated ({actions})")
    ax.set_xscale("log")
    ax.set_xlabel("learning episodes")
    ax.set_ylabel("mean return of the greedy policy (over seeds, 95% interval)")
    title = "experiment learners"
    seeds = doc.get("seeds")
    if seeds is not None:
        title += f": {seeds} seeds, {doc.get('eval_episodes', '?')} evaluation episodes per checkpoint"
    ax.set_title(title, fontsize="medium")
    ax.text(0.99, 0.02, interval_note(seeds, clipped), transform=ax.transAxes, ha="right", va="bottom",
            fontsize="x-small", color="0.25", bbox=dict(boxstyle="round", facecolor="white", alpha=0.8, linewidth=0))
    ax.grid(True, which="both", alpha=0.3)
    # Below the axes: eight learners and four bounds would cover the curves.
    ax.legend(fontsize="small", loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=4)
    fig.tight_layout()
    save_atomic(fig, png)
    plt.close(fig)


def interval_note(seeds, clipped):
    """The plot's note on what the shading is."""
    if not isinstance(seeds, int) or seeds < 2:
        return "one seed: no interval (run --seeds 2 or more)"
    note = f"shaded: 95% t interval of the mean over the {seeds} seeds"
    if clipped:
        note += ",\nclipped to [0, the solver's upper bound of the action set]"
    if seeds < 5:
        note += f"\n(with {seeds} seeds the t quantile makes it wide: run more --seeds)"
    return note


def is_summary(v):
    return isinstance(v, dict) and isinstance(v.get("mean"), (int, float)) and isinstance(v.get("se"), (int, float))


def cell_label(c):
    return f"K={c.get('candidate_sites')}\n{c.get('difficulty')}"


def plot_variants(doc, png):
    cells = doc.get("cells", [])
    policies = []
    for c in cells:
        for key, v in c.items():
            if key != "solver" and is_summary(v) and key not in policies:
                policies.append(key)
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(13, 5.5), gridspec_kw={"width_ratios": [3, 2]})
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    slots = len(policies) + 1  # the last slot: the solver's bracket
    width = 0.8 / slots
    # A cell without the solver's bracket may still have the solver's upper
    # bound of the same K with the difficulty observed: hiding it cannot
    # raise the optimum (docs/variants.md).
    observed_upper = {}
    for c in cells:
        s = c.get("solver")
        if isinstance(s, dict) and isinstance(s.get("upper"), (int, float)):
            observed_upper[c.get("candidate_sites")] = s["upper"]
    for i, c in enumerate(cells):
        for j, key in enumerate(policies):
            v = c.get(key)
            if not is_summary(v):
                continue
            x = i - 0.4 + width * (j + 0.5)
            ax.errorbar([x], [v["mean"]], yerr=[1.96 * v["se"]], fmt="o", color=colors[j % len(colors)],
                        capsize=3, label=None if key.replace("_", " ") in ax_labels(ax) else key.replace("_", " "))
        x = i - 0.4 + width * (slots - 0.5)
        s = c.get("solver")
        if isinstance(s, dict) and is_summary(s.get("lower")):
            lo, up = s["lower"]["mean"], s["upper"]
            ax.plot([x, x], [lo, up], color="k", linewidth=2,
                    label="solver bracket [lower, upper]" if "solver bracket [lower, upper]" not in ax_labels(ax) else None)
            ax.plot([x - width / 3, x + width / 3], [lo, lo], color="k", linewidth=2)
            ax.plot([x - width / 3, x + width / 3], [up, up], color="k", linewidth=2)
        elif c.get("candidate_sites") in observed_upper:
            up = observed_upper[c["candidate_sites"]]
            lab = "upper bound (observed difficulty)"
            ax.plot([x - width, x + width], [up, up], color="k", linewidth=2, linestyle=":",
                    label=lab if lab not in ax_labels(ax) else None)
    ax.set_xticks(range(len(cells)))
    ax.set_xticklabels([cell_label(c) for c in cells])
    ax.set_ylabel("mean total reward (95% interval)")
    ax.set_title("policies per candidate sites K x difficulty", fontsize="medium")
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize="small", loc="best")

    diffs = []
    for d in doc.get("value_of_choice", []):
        diffs.append((f"choice\nK={d.get('candidate_sites')} vs {d.get('against')}\n{d.get('difficulty')}", d))
    for d in doc.get("value_of_information", []):
        diffs.append((f"information\nK={d.get('candidate_sites')}", d))
    for i, (_, d) in enumerate(diffs):
        if not isinstance(d.get("difference"), (int, float)):
            continue
        bx.errorbar([i], [d["difference"]], yerr=[1.96 * d.get("se", 0.0)], fmt="o", color=colors[0], capsize=3,
                    label="best found (95% interval)" if i == 0 else None)
        lo, up = d.get("lower_bound"), d.get("upper_bound")
        if isinstance(lo, (int, float)):
            top = up if isinstance(up, (int, float)) else None
            lab = "bounds [lower, upper]"
            if top is None:
                bx.annotate("", xy=(i + 0.2, lo), xytext=(0, 40), textcoords="offset points",
                            arrowprops=dict(arrowstyle="<-", color="k", linewidth=2))
                bx.plot([i + 0.1, i + 0.3], [lo, lo], color="k", linewidth=2)
            else:
                bx.plot([i + 0.2, i + 0.2], [lo, top], color="k", linewidth=2,
                        label=lab if lab not in ax_labels(bx) else None)
                bx.plot([i + 0.1, i + 0.3], [lo, lo], color="k", linewidth=2)
                bx.plot([i + 0.1, i + 0.3], [top, top], color="k", linewidth=2)
    bx.axhline(0.0, color="0.5", linewidth=0.8)
    bx.set_xticks(range(len(diffs)))
    bx.set_xticklabels([name for name, _ in diffs], fontsize="x-small")
    bx.set_ylabel("difference of mean total reward")
    bx.set_title("value of choice and of information\n(arrow: no upper bound known)", fontsize="medium")
    bx.grid(True, axis="y", alpha=0.3)
    if diffs:
        bx.legend(fontsize="small", loc="best")
    fig.tight_layout()
    save_atomic(fig, png)
    plt.close(fig)


def ax_labels(ax):
    return ax.get_legend_handles_labels()[1]


def main(argv):
    if len(argv) != 4 or argv[1] not in ("learners", "variants"):
        print("usage: experiment_plot.py learners|variants JSON PNG", file=sys.stderr)
        return 2
    with open(argv[2], encoding="utf-8") as f:
        doc = json.load(f)
    if argv[1] == "learners":
        plot_learners(doc, argv[3])
    else:
        plot_variants(doc, argv[3])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
