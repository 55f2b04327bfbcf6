#!/usr/bin/env python3
"""A compact PPO (clipped surrogate, GAE) on RoverVectorEnv, scored by the
benchmark protocol (docs/benchmark.md).

One actor-critic MLP (two hidden layers of 64, tanh) over the full
observation divided by its upper bounds, trained on ``--num-envs`` rover days
stepped by one library call per step. The vector env's next-step autoreset
makes the step after a day's end a reset that ignores its action: those
steps are masked out of the loss. Training seeds are 1 + i (sub-environment
i), far from the benchmark's reserved seeds. At the end the greedy policy
(the most probable action) is run by ``rover_mdp.benchmark`` on the reserved
episodes, and the learning curve (mean return of the days finished in each
update) is saved as a PNG beside a JSON of the results.

Needs torch (Debian: python3-torch); without it the example says so and
exits with status 77, which the test reads as "skipped".

    PYTHONPATH=bindings/python /usr/bin/python3 examples/python/ppo.py --actions both --out-dir OUT
    ... --quick   (a tiny run: the test runs this; it measures nothing)
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from typing import Any, Dict, List

import numpy as np

import rover_mdp as rm

SKIP = 77


def build_agent(torch: Any, n_obs: int, n_actions: int) -> Any:
    nn = torch.nn

    def layer(i: int, o: int, std: float = 2**0.5) -> Any:
        lin = nn.Linear(i, o)
        nn.init.orthogonal_(lin.weight, std)
        nn.init.constant_(lin.bias, 0.0)
        return lin

    class Agent(nn.Module):  # type: ignore[misc,name-defined]
        def __init__(self) -> None:
            super().__init__()
            self.actor = nn.Sequential(layer(n_obs, 64), nn.Tanh(), layer(64, 64), nn.Tanh(), layer(64, n_actions, 0.01))
            self.critic = nn.Sequential(layer(n_obs, 64), nn.Tanh(), layer(64, 64), nn.Tanh(), layer(64, 1, 1.0))

    return Agent()


def train(torch: Any, actions: str, args: argparse.Namespace) -> Dict[str, Any]:
    """PPO on one action set; returns the curve and the agent."""
    torch.manual_seed(args.seed)
    env = rm.RoverVectorEnv(args.num_envs, actions=actions)
    scale = torch.tensor(np.maximum(env.single_observation_space.high, 1.0), dtype=torch.float32)
    n_act = int(env.single_action_space.n)
    agent = build_agent(torch, scale.numel(), n_act)
    opt = torch.optim.Adam(agent.parameters(), lr=args.lr, eps=1e-5)
    T, N = args.num_steps, args.num_envs
    obs_b = torch.zeros((T, N, scale.numel()))
    act_b = torch.zeros((T, N), dtype=torch.long)
    logp_b, rew_b, done_b, val_b, valid_b = (torch.zeros((T, N)) for _ in range(5))
    obs_np, _ = env.reset(seed=args.seed)
    obs = torch.tensor(obs_np, dtype=torch.float32) / scale
    restarting = torch.zeros(N)  # 1 where this step only resets (next-step autoreset)
    updates = max(1, args.total_steps // (T * N))
    curve: List[List[float]] = []
    started = time.perf_counter()
    for update in range(updates):
        for g in opt.param_groups:
            g["lr"] = args.lr * (1.0 - update / updates)
        finished: List[float] = []
        for t in range(T):
            with torch.no_grad():
                logits = agent.actor(obs)
                dist = torch.distributions.Categorical(logits=logits)
                a = dist.sample()
                val_b[t] = agent.critic(obs).squeeze(-1)
            obs_b[t], act_b[t], logp_b[t], valid_b[t] = obs, a, dist.log_prob(a), 1.0 - restarting
            obs_np, r, term, _, info = env.step(a.numpy())
            rew_b[t] = torch.tensor(r, dtype=torch.float32) * args.reward_scale
            done_b[t] = torch.tensor(term, dtype=torch.float32)
            restarting = done_b[t].clone()
            obs = torch.tensor(obs_np, dtype=torch.float32) / scale
            if "episode_return" in info:
                finished.extend(info["episode_return"][info["_episode_return"]].tolist())
        with torch.no_grad():
            next_val = agent.critic(obs).squeeze(-1)
            adv = torch.zeros((T, N))
            last = torch.zeros(N)
            for t in reversed(range(T)):
                nv = next_val if t == T - 1 else val_b[t + 1]
                keep = 1.0 - done_b[t]
                delta = rew_b[t] + args.gamma * nv * keep - val_b[t]
                last = delta + args.gamma * args.gae_lambda * keep * last
                adv[t] = last
            ret = adv + val_b
        idx = torch.nonzero(valid_b.reshape(-1)).squeeze(-1)
        flat = lambda x: x.reshape((T * N,) + x.shape[2:])[idx]  # noqa: E731
        o, ac, lp, ad, rt = flat(obs_b), flat(act_b), flat(logp_b), flat(adv), flat(ret)
        for _ in range(args.epochs):
            size = max(2, len(idx) // args.minibatches)
            perm = torch.randperm(len(idx))[: len(idx) // size * size]  # equal minibatches
            for mb in perm.view(-1, size):
                d = torch.distributions.Categorical(logits=agent.actor(o[mb]))
                ratio = (d.log_prob(ac[mb]) - lp[mb]).exp()
                a_mb = (ad[mb] - ad[mb].mean()) / (ad[mb].std() + 1e-8)
                pg = torch.max(-a_mb * ratio, -a_mb * ratio.clamp(1 - args.clip, 1 + args.clip)).mean()
                v = ((agent.critic(o[mb]).squeeze(-1) - rt[mb]) ** 2).mean()
                loss = pg + 0.5 * v - args.ent_coef * d.entropy().mean()
                opt.zero_grad()
                loss.backward()
                torch.nn.utils.clip_grad_norm_(agent.parameters(), 0.5)
                opt.step()
        steps = (update + 1) * T * N
        if finished:
            curve.append([steps, float(np.mean(finished))])
        if not args.quiet and (update % 10 == 0 or update == updates - 1):
            rate = steps / (time.perf_counter() - started)
            mean = curve[-1][1] if curve else float("nan")
            print(f"{actions}: {steps} steps, mean return {mean:.2f}, {rate:.0f} steps/s", flush=True)
    env.close()
    return {"agent": agent, "scale": scale, "curve": curve, "steps": updates * T * N,
            "seconds": time.perf_counter() - started}


def greedy(torch: Any, agent: Any, scale: Any) -> Any:
    """The greedy policy as the callable rover_mdp.benchmark steps."""

    def act(obs: np.ndarray) -> np.ndarray:
        with torch.no_grad():
            return agent.actor(torch.tensor(obs, dtype=torch.float32) / scale).argmax(-1).numpy()

    return act


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--actions", choices=["macro", "primitive", "both"], default="both")
    p.add_argument("--total-steps", type=int, default=500_000, help="environment steps per action set")
    p.add_argument("--num-envs", type=int, default=16)
    p.add_argument("--num-steps", type=int, default=64, help="steps per env per update")
    p.add_argument("--lr", type=float, default=3e-4)
    p.add_argument("--gamma", type=float, default=0.999)
    p.add_argument("--gae-lambda", type=float, default=0.95)
    p.add_argument("--epochs", type=int, default=10)
    p.add_argument("--minibatches", type=int, default=4)
    p.add_argument("--clip", type=float, default=0.2)
    p.add_argument("--ent-coef", type=float, default=0.01)
    p.add_argument("--reward-scale", type=float, default=0.1)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--eval-episodes", type=int, default=100_000, help="benchmark episodes (a multiple of 100)")
    p.add_argument("--threads", type=int, default=1, help="torch threads")
    p.add_argument("--out-dir", default="ppo-out")
    p.add_argument("--quick", action="store_true", help="a tiny run (the test runs this; it measures nothing)")
    p.add_argument("--quiet", action="store_true")
    p.add_argument("--plot-only", nargs="+", metavar="JSON", help="draw the curves of these ppo.json files into --out-dir")
    args = p.parse_args()
    if args.plot_only:
        os.makedirs(args.out_dir, exist_ok=True)
        return plot([json.load(open(f)) for f in args.plot_only], os.path.join(args.out_dir, "ppo-learning-curve.png"))
    try:
        import torch
    except ImportError:
        print("ppo.py: torch is not importable (Debian: apt-get install python3-torch); skipping")
        return SKIP
    if args.quick:
        args.total_steps, args.num_envs, args.num_steps, args.eval_episodes = 2048, 8, 64, 200
    if rm.benchmarking.seed_is_reserved(args.seed) or rm.benchmarking.seed_is_reserved(args.seed + args.num_envs - 1):
        p.error("--seed: the benchmark's seeds are reserved for evaluation")
    torch.set_num_threads(args.threads)
    os.makedirs(args.out_dir, exist_ok=True)
    results: Dict[str, Any] = {"settings": {k: v for k, v in vars(args).items() if k != "quiet"}, "runs": {}}
    sets = ["macro", "primitive"] if args.actions == "both" else [args.actions]
    for actions in sets:
        run = train(torch, actions, args)
        b = rm.benchmark(greedy(torch, run["agent"], run["scale"]), actions=actions, episodes=args.eval_episodes)
        results["runs"][actions] = {
            "train_steps": run["steps"], "train_seconds": run["seconds"], "curve": run["curve"],
            "benchmark": {"episodes": b.episodes, "mean": b.mean, "se": b.se, "ci95": list(b.ci95),
                          "score": list(b.score) if b.score else None},
        }
        score = f", score {b.score[0]:.1f} to {b.score[1]:.1f}" if b.score else ""
        print(f"{actions}: greedy policy {b.mean:.3f} (se {b.se:.3f}, {b.episodes} benchmark episodes){score}", flush=True)
    with open(os.path.join(args.out_dir, "ppo.json"), "w") as f:
        json.dump(results, f, indent=1)
    print(f"wrote {args.out_dir}/ppo.json")
    return plot([results], os.path.join(args.out_dir, "ppo-learning-curve.png"))


def plot(all_results: List[Dict[str, Any]], path: str) -> int:
    """The learning curves of one or several ppo.json documents in one PNG."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not importable: no learning-curve PNG")
        return 0
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for results in all_results:
        st = results["settings"]
        for actions, run in results["runs"].items():
            c = np.array(run["curve"]) if run["curve"] else np.zeros((0, 2))
            b = run["benchmark"]
            ax.plot(c[:, 0], c[:, 1], label=f"{actions} actions ({st['num_envs']} envs, seed {st['seed']}); "
                    f"greedy {b['mean']:.1f}")
    ref = rm.benchmarking.benchmark_reference()
    ax.axhline(ref["zero"]["mean"], color="grey", ls=":", label=f"best threshold ({ref['zero']['policy']})")
    for actions, style in (("macro", "--"), ("primitive", "-.")):
        ax.axhline(ref["optimum"][actions]["lower"], color="black", ls=style, lw=0.8,
                   label=f"solver's policy, {actions}")
    ax.set_xlabel("environment steps")
    ax.set_ylabel("mean return of the days ended in training")
    ax.set_title("PPO on RoverVectorEnv (examples/python/ppo.py)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
