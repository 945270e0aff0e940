#!/usr/bin/env python3
"""Steps per second of opapack.Env with random candidate actions, resets included (issue 21's
bar: 1,000 on one core, no physics). Prints one JSON line with the seed, host, commit and units.

    PYTHONPATH=build/python taskset -c 0 python3 scripts/python_env_rate.py [--seconds 20] [--seed 1] [--subset all]
"""

import argparse
import json
import os
import platform
import time

import opapack  # first: it finds Debian's numpy for an interpreter without one

import numpy as np  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=20)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--subset", default="all")
    parser.add_argument("--physics", default="none")
    args = parser.parse_args()
    env = opapack.Env(subset=args.subset, seed=args.seed, physics=args.physics)
    rng = np.random.default_rng(args.seed)
    obs, info = env.reset()
    steps = episodes = 0
    start = time.perf_counter()
    while time.perf_counter() - start < args.seconds:
        obs, reward, terminated, truncated, info = env.step(int(rng.integers(len(info["candidates"]["slot"]))))
        steps += 1
        if terminated:
            obs, info = env.reset()
            episodes += 1
    elapsed = time.perf_counter() - start
    print(json.dumps({"steps_per_s": round(steps / elapsed, 1), "steps": steps, "episodes": episodes, "elapsed_s": round(elapsed, 2),
                      "subset": args.subset, "physics": args.physics, "seed": args.seed, "host": platform.node(),
                      "cpus_allowed": len(os.sched_getaffinity(0)), "commit": opapack.commit, "version": opapack.__version__}))


if __name__ == "__main__":
    main()
