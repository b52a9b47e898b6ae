"""stable-baselines3 DDPG on Pendulum-v1 with the thesis's settings, for comparison with
`cargo run -p ddpg-burn --release --example pendulum`.

Settings: actor and critic 150/300 ReLU, batch 64, gamma 0.99, tau 0.001, Adam lr 1e-4
(actor) / 1e-3 (critic), buffer 100 000, 100 warm-up steps, one gradient step per env step,
OU noise mu 0, theta 0.6, sigma 0.3 with dt = 1 (the thesis's discrete form), added in the
[-1, 1] action space (SB3 rescales Pendulum's [-2, 2]). SB3 has no noise decay; over
20 000 steps the thesis's decay (200 000 steps) keeps the scale above 0.9 anyway.

Prints `seed,env_steps,eval_mean_return,wall_s` lines (10 deterministic evaluation episodes
every EVAL_EVERY steps), then one summary row per seed. Usage:
    python sb3_pendulum.py [steps] [seeds] [eval_every]
"""

import sys
import time

import gymnasium as gym
import numpy as np
import torch
from stable_baselines3 import DDPG
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.noise import OrnsteinUhlenbeckActionNoise


def evaluate(model, episodes=10, seed=1_000_000):
    env = gym.make("Pendulum-v1")
    returns = []
    for k in range(episodes):
        obs, _ = env.reset(seed=seed + k)
        done, ret = False, 0.0
        while not done:
            action, _ = model.predict(obs, deterministic=True)
            obs, r, term, trunc, _ = env.step(action)
            ret += r
            done = term or trunc
        returns.append(ret)
    return float(np.mean(returns))


class ThesisDDPG(DDPG):
    """SB3 gives actor and critic one learning rate; the thesis uses 1e-4 and 1e-3."""

    def _update_learning_rate(self, optimizers):
        for group in self.actor.optimizer.param_groups:
            group["lr"] = 1e-4
        for group in self.critic.optimizer.param_groups:
            group["lr"] = 1e-3


class Curve(BaseCallback):
    def __init__(self, seed, every, start):
        super().__init__()
        self.seed, self.every, self.start, self.train_time = seed, every, start, 0.0
        self.t0 = time.perf_counter()

    def _on_step(self):
        if self.num_timesteps % self.every == 0:
            self.train_time += time.perf_counter() - self.t0
            ret = evaluate(self.model)
            print(f"{self.seed},{self.num_timesteps},{ret:.1f},{time.perf_counter() - self.start:.2f}",
                  flush=True)
            self.t0 = time.perf_counter()
        return True


def main():
    args = [int(a) for a in sys.argv[1:]]
    steps = args[0] if len(args) > 0 else 20_000
    seeds = args[1] if len(args) > 1 else 3
    every = args[2] if len(args) > 2 else 2_000
    torch.set_num_threads(1)
    print("seed,env_steps,eval_mean_return,wall_s")
    finals = []
    for seed in range(seeds):
        env = gym.make("Pendulum-v1")
        noise = OrnsteinUhlenbeckActionNoise(
            mean=np.zeros(1), sigma=0.3 * np.ones(1), theta=0.6, dt=1.0)
        model = ThesisDDPG(
            "MlpPolicy", env, learning_rate=1e-3, buffer_size=100_000, learning_starts=100,
            batch_size=64, tau=0.001, gamma=0.99, train_freq=1, gradient_steps=1,
            action_noise=noise, seed=seed, device="cpu",
            policy_kwargs=dict(net_arch=dict(pi=[150, 300], qf=[150, 300])),
        )
        start = time.perf_counter()
        curve = Curve(seed, every, start)
        model.learn(total_timesteps=steps, callback=curve)
        curve.train_time += time.perf_counter() - curve.t0
        finals.append((seed, evaluate(model), curve.train_time))
    print("\nseed | final eval return (10 episodes) | training wall time (s)")
    for seed, ret, secs in finals:
        print(f"{seed} | {ret:.1f} | {secs:.1f}")
    print(f"mean | {np.mean([f[1] for f in finals]):.1f} |")


if __name__ == "__main__":
    main()
