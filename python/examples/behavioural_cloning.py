"""Behavioural cloning of OFMPC over NavEnv, in plain NumPy.

    PYTHONPATH=build/python /usr/bin/python3 python/examples/behavioural_cloning.py \
        --scenario scenarios/s1.yaml --train-episodes 20 --test-episodes 20

1. Drive NavEnv with OFMPC's own command (info["base_command"]) and record (features, command).
2. Fit a 15-32-2 tanh network to the commands by full-batch Adam on the mean squared error.
3. Drive held-out episodes (other run seeds) with the network and report how they end, beside
   OFMPC itself on the same episodes.
"""

import argparse

import numpy as np

import ofnav


def collect(env, seeds):
    x, y = [], []
    for seed in seeds:
        obs, info = env.reset(options={"run_seed": int(seed)})
        while True:
            command = np.array(info["base_command"])
            x.append(obs)
            y.append(command)
            obs, _, terminated, truncated, info = env.step(command)
            if terminated or truncated:
                break
    return np.array(x, dtype=np.float64), np.array(y)


class Mlp:
    def __init__(self, rng, inputs=15, hidden=32, outputs=2):
        self.params = [rng.normal(0, 1 / np.sqrt(inputs), (inputs, hidden)), np.zeros(hidden),
                       rng.normal(0, 1 / np.sqrt(hidden), (hidden, outputs)), np.zeros(outputs)]

    def forward(self, x):
        w1, b1, w2, b2 = self.params
        h = np.tanh(x @ w1 + b1)
        return h @ w2 + b2, h

    def fit(self, x, y, iterations, lr=1e-2):
        m = [np.zeros_like(p) for p in self.params]
        v = [np.zeros_like(p) for p in self.params]
        for t in range(1, iterations + 1):
            out, h = self.forward(x)
            err = (out - y) / len(x)  # d(0.5 * mean squared error)/d(out)
            w1, _, w2, _ = self.params
            dh = (err @ w2.T) * (1 - h**2)
            grads = [x.T @ dh, dh.sum(0), h.T @ err, err.sum(0)]
            for i, g in enumerate(grads):  # Adam
                m[i] = 0.9 * m[i] + 0.1 * g
                v[i] = 0.999 * v[i] + 0.001 * g * g
                self.params[i] -= lr * (m[i] / (1 - 0.9**t)) / (np.sqrt(v[i] / (1 - 0.999**t)) + 1e-8)
        return float(np.mean((self.forward(x)[0] - y) ** 2))


def drive(env, seeds, policy):
    outcomes = []
    for seed in seeds:
        obs, info = env.reset(options={"run_seed": int(seed)})
        while True:
            action = policy(obs, info)
            obs, _, terminated, truncated, info = env.step(action)
            if terminated or truncated:
                outcomes.append(info["outcome"].label)
                break
    return outcomes


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="scenarios/s1.yaml")
    parser.add_argument("--train-episodes", type=int, default=20)
    parser.add_argument("--test-episodes", type=int, default=20)
    parser.add_argument("--iterations", type=int, default=2000)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    env = ofnav.NavEnv(args.scenario)
    train = [ofnav.run_seed(args.seed, i) for i in range(args.train_episodes)]
    test = [ofnav.run_seed(args.seed + 1, i) for i in range(args.test_episodes)]
    x, y = collect(env, train)
    net = Mlp(np.random.default_rng(args.seed))
    mse = net.fit(x, y, args.iterations)
    print(f"{len(x)} samples from {len(train)} episodes; training MSE {mse:.5f}")

    cloned = drive(env, test, lambda obs, info: net.forward(obs.astype(np.float64))[0])
    expert = drive(env, test, lambda obs, info: np.array(info["base_command"]))
    for name, outcomes in (("cloned policy", cloned), ("OFMPC", expert)):
        counts = {o: outcomes.count(o) for o in sorted(set(outcomes))}
        print(f"{name:14s} on {len(test)} held-out episodes: {counts}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
