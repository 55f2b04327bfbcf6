#!/usr/bin/python3
"""Figures of the paper's experiments, computed with the current model.

Writes three PNG files into OUTDIR:

  threshold_curve.png   mean return of the threshold policies 0..9 with 95 %
                        confidence intervals, beside the paper's Table 2;
  learned_policy.png    the policy learned by first-visit Monte Carlo control
                        (paper settings: 6 time bins x 10 importance values,
                        alpha 0.01, epsilon 0.3, 1,000,000 episodes) as a map
                        over time bin x importance, coloured by
                        Q(investigate) - Q(leave);
  learning_curve.png    mean return of the greedy policy during learning
                        (periodic evaluations through the progress callback).

    PYTHONPATH=bindings/python /usr/bin/python3 examples/python/plots.py docs/img

Nothing here hard-codes model parameters: every number comes from the library
with its current defaults (or from --params FILE). The paper's values are drawn
for reference only.
"""

import argparse
import math
import os
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import TwoSlopeNorm  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

import rover_mdp as rm  # noqa: E402

# Bernstein et al. (2001), Table 2: threshold -> (mean, standard deviation), 500 episodes each.
PAPER_TABLE2 = {
    0: (132.8, 31.8),
    1: (138.5, 27.1),
    2: (143.3, 29.0),
    3: (144.8, 29.1),
    4: (144.5, 26.2),
    5: (141.7, 27.2),
    6: (130.4, 27.3),
    7: (116.0, 27.3),
    8: (99.8, 29.1),
    9: (63.7, 33.4),
}
PAPER_EPISODES = 500
PAPER_LEARNED = (148.4, 27.3)  # learned policy, 500 evaluation episodes
Z95 = 1.959963984540054


def _legend_below(ax, handles=None, offset=-0.15):
    kw = dict(loc="upper center", bbox_to_anchor=(0.5, offset), ncol=2, fontsize=8, frameon=False)
    if handles is not None:
        kw["handles"] = handles
    ax.legend(**kw)


def learn_with_curve(learner, model, seed, total, eval_episodes):
    """Learn ``total`` episodes, reporting often at first and less later (the
    x axis of the curve is logarithmic); returns the Progress reports, with
    the untrained greedy policy's value as the first point."""
    first = rm.evaluate(model, learner.policy(), eval_episodes, seed=seed + 1, threads=1)
    reports = [rm.Progress(0, total, math.nan, first.mean, 0)]
    done = 0
    for end, every in ((min(total, 10_000), 1_000), (min(total, 100_000), 10_000), (total, 25_000)):
        if end > done:
            reports += learner.run(end - done, every=every, eval_episodes=eval_episodes)
            done = end
    return reports


def threshold_results(model, episodes, seed):
    return {t: rm.evaluate(model, rm.ThresholdPolicy(t), episodes, seed=seed + t, returns=False) for t in range(10)}


def plot_threshold_curve(results, learned, path, episodes):
    fig, ax = plt.subplots(figsize=(7.5, 4.6), dpi=130)
    ts = np.arange(10)
    means = np.array([results[t].mean for t in ts])
    cis = np.array([results[t].ci(0.95) for t in ts])
    yerr = np.vstack([means - cis[:, 0], cis[:, 1] - means])
    ax.errorbar(ts, means, yerr=yerr, fmt="o-", color="tab:blue", capsize=4, lw=1.8, ms=5,
                label=f"this library, {episodes:,} episodes each (95 % CI)")
    pm = np.array([PAPER_TABLE2[t][0] for t in ts])
    pe = np.array([Z95 * PAPER_TABLE2[t][1] / math.sqrt(PAPER_EPISODES) for t in ts])
    ax.errorbar(ts + 0.08, pm, yerr=pe, fmt="s--", color="tab:gray", capsize=4, lw=1.2, ms=5, mfc="white",
                label=f"paper, Table 2 ({PAPER_EPISODES} episodes, 95 % CI from its sd)")
    best = int(np.argmax(means))
    ax.annotate(f"best: {best}", (best, means[best]), textcoords="offset points", xytext=(0, 12),
                ha="center", color="tab:blue", fontsize=9)
    if learned is not None:
        lo, hi = learned.ci(0.95)
        ax.axhspan(lo, hi, color="tab:green", alpha=0.15, lw=0)
        ax.axhline(learned.mean, color="tab:green", lw=1.2, label=f"learned policy (this library): {learned.mean:.1f}")
    ax.axhline(PAPER_LEARNED[0], color="tab:gray", lw=1, ls=":", label=f"learned policy (paper): {PAPER_LEARNED[0]}")
    ax.set_xticks(ts)
    ax.set_xlabel("threshold (investigate sites of importance >= threshold)")
    ax.set_ylabel("mean total reward per day")
    ax.set_title("Threshold policies")
    ax.grid(alpha=0.3)
    _legend_below(ax)
    fig.tight_layout()
    fig.savefig(path, bbox_inches="tight")
    plt.close(fig)


def plot_policy(model, learner, path, learn_episodes):
    policy = learner.policy()
    bins = policy.abstraction.bins
    time_bins = bins[0]
    q = learner.q.reshape(time_bins, -1, 2)[:, :10, :]  # other bins are 1 with the paper's abstraction
    visits = learner.visits.reshape(time_bins, -1, 2)[:, :10, :]
    table = policy.table.reshape(time_bins, -1)[:, :10]
    diff = (q[:, :, 1] - q[:, :, 0]).T  # importance x time
    unvisited = (visits.sum(axis=2) == 0).T

    fig, ax = plt.subplots(figsize=(7.5, 5.0), dpi=130)
    lim = max(float(np.nanmax(np.abs(diff))), 1e-9)
    masked = np.ma.masked_where(unvisited, diff)
    cmap = plt.get_cmap("RdBu").copy()
    cmap.set_bad("0.85")
    im = ax.imshow(masked, origin="lower", aspect="auto", cmap=cmap, norm=TwoSlopeNorm(0.0, -lim, lim))
    for t in range(time_bins):
        for i in range(10):
            if unvisited[i, t]:
                txt, color = "–", "0.4"
            else:
                txt = "I" if table[t, i] == rm.Choice.INVESTIGATE else "L"
                color = "white" if abs(diff[i, t]) > 0.6 * lim else "black"
            ax.text(t, i, txt, ha="center", va="center", fontsize=9, color=color, fontweight="bold")
    # the threshold of each time bin as a staircase
    th = policy.thresholds()
    xs, ys = [], []
    for t, v in enumerate(th):
        xs += [t - 0.5, t + 0.5]
        ys += [v - 0.5, v - 0.5]
    ax.plot(xs, ys, color="black", lw=2)
    hours = model.day_length / time_bins
    ax.set_xticks(range(time_bins))
    ax.set_xticklabels([f"{t * hours:g}–{(t + 1) * hours:g} h" for t in range(time_bins)], fontsize=8)
    ax.set_yticks(range(10))
    ax.set_xlabel("time bin (hours since the start of the day)")
    ax.set_ylabel("site importance")
    ax.set_title(f"Learned policy after {learn_episodes:,} episodes (I investigate, L leave)")
    cb = fig.colorbar(im, ax=ax)
    cb.set_label("Q(investigate) − Q(leave)")
    handles = [plt.Line2D([], [], color="black", lw=2, label="threshold per time bin")]
    if unvisited.any():
        handles.append(Patch(color="0.85", label="never visited"))
    _legend_below(ax, handles=handles, offset=-0.13)
    fig.tight_layout()
    fig.savefig(path, bbox_inches="tight")
    plt.close(fig)


def plot_learning_curve(reports, best_threshold, best_result, eval_episodes, path):
    fig, ax = plt.subplots(figsize=(7.5, 4.6), dpi=130)
    x = np.array([p.episodes_done for p in reports])
    ev = np.array([p.eval_mean for p in reports])
    tr = np.array([p.mean_return for p in reports])
    ax.plot(x, ev, "-", color="tab:green", lw=1.6,
            label=f"greedy policy, {eval_episodes:,} evaluation episodes per point")
    ax.plot(x[1:], tr[1:], "-", color="tab:orange", lw=1.2, alpha=0.8,
            label="learning episodes (epsilon-greedy), mean since previous point")
    lo, hi = best_result.ci(0.95)
    ax.axhspan(lo, hi, color="tab:blue", alpha=0.15, lw=0)
    ax.axhline(best_result.mean, color="tab:blue", lw=1.2, label=f"best threshold policy ({best_threshold})")
    ax.axhline(PAPER_LEARNED[0], color="tab:gray", lw=1, ls=":", label=f"paper: learned {PAPER_LEARNED[0]}")
    ax.axhline(PAPER_TABLE2[3][0], color="tab:gray", lw=1, ls="--", label=f"paper: best threshold {PAPER_TABLE2[3][0]}")
    ax.set_xscale("symlog", linthresh=1000)
    ax.set_xlim(0, x.max() * 1.05)
    ax.xaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v / 1000:g}k" if v else "0"))
    ax.set_xlabel("learning episodes (linear up to 1k, logarithmic above)")
    ax.set_ylabel("mean total reward per day")
    ax.set_title("First-visit Monte Carlo control (alpha 0.01, epsilon 0.3)")
    ax.grid(alpha=0.3, which="both")
    _legend_below(ax)
    fig.tight_layout()
    fig.savefig(path, bbox_inches="tight")
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("outdir", help="directory for the PNG files (created if needed)")
    ap.add_argument("--params", help="JSON parameter file (default: the library's defaults)")
    ap.add_argument("--episodes", type=int, default=20_000, help="evaluation episodes per policy (default 20000)")
    ap.add_argument("--learn-episodes", type=int, default=1_000_000, help="learning episodes (paper: 1000000)")
    ap.add_argument("--eval-episodes", type=int, default=2_000, help="evaluation episodes per learning-curve point")
    ap.add_argument("--seed", type=int, default=2001)
    args = ap.parse_args(argv)

    os.makedirs(args.outdir, exist_ok=True)
    model = rm.Model.from_file(args.params) if args.params else rm.Model()
    t0 = time.perf_counter()

    learner = rm.Learner(model, rm.Abstraction(model, time_bins=6), seed=args.seed, alpha=0.01, epsilon=0.3)
    reports = learn_with_curve(learner, model, args.seed, args.learn_episodes, args.eval_episodes)
    policy = learner.policy()
    learned = rm.evaluate(model, policy, args.episodes, seed=args.seed + 100, returns=False)
    results = threshold_results(model, args.episodes, args.seed + 200)
    best = max(results, key=lambda t: results[t].mean)
    test = rm.ttest(learned, results[best])

    paths = [os.path.join(args.outdir, n) for n in ("threshold_curve.png", "learned_policy.png", "learning_curve.png")]
    plot_threshold_curve(results, learned, paths[0], args.episodes)
    plot_policy(model, learner, paths[1], args.learn_episodes)
    plot_learning_curve(reports, best, results[best], args.eval_episodes, paths[2])

    print(f"model fingerprint 0x{model.fingerprint:016x}")
    for t in range(10):
        r = results[t]
        print(f"threshold {t}: {r.mean:8.2f} +- {Z95 * r.se:.2f}   (paper {PAPER_TABLE2[t][0]})")
    print(f"learned policy: {learned.mean:8.2f} +- {Z95 * learned.se:.2f}   thresholds per time bin {policy.thresholds()}")
    print(f"learned - threshold {best}: {test.difference:+.2f}, t = {test.t:.2f}, p = {test.p_value:.3g}")
    for p in paths:
        print("wrote", p)
    print(f"{time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
