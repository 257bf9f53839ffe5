"""The agent's DQN training step in PyTorch (Debian python3-torch), for the
ratio against tests/bench/dqn_compare.cpp on the same transitions file.

usage: dqn_pytorch.py FILE [STEPS] [WARMUP]

A step: the greedy masked action for one state (batch 1, no grad), then one
minibatch update: batch 32, Huber loss, additive masking of the target's
next-state values, target synchronised every 500 steps; network state ->
hidden -> hidden -> actions with ReLU, as in models/trainer/dqn_blas.cpp. The
sizes, gamma, Adam's learning rate and the reward scale come from the file's
header (dqn_compare's SHAPE). One thread, like the C++ run.
"""
import sys
import time

import numpy as np
import torch

torch.set_num_threads(1)
path = sys.argv[1]
steps = int(sys.argv[2]) if len(sys.argv) > 2 else 2000
warmup = int(sys.argv[3]) if len(sys.argv) > 3 else 50
with open(path, "rb") as f:
    count, sd, na, hidden = (int(x) for x in np.frombuffer(f.read(16), dtype="<i4"))
    gamma, lr, scale = (float(x) for x in np.frombuffer(f.read(12), dtype="<f4"))
    rec = np.dtype([("s", "<f4", (sd,)), ("s2", "<f4", (sd,)), ("m", "u1", (na,)),
                    ("a", "<i4"), ("r", "<f4"), ("t", "u1")])
    data = np.frombuffer(f.read(), dtype=rec, count=count)
S = torch.from_numpy(data["s"].copy())
S2 = torch.from_numpy(data["s2"].copy())
M2 = torch.from_numpy(data["m"].astype(np.float32))
A = torch.from_numpy(data["a"].astype(np.int64))
R = torch.from_numpy(data["r"].copy()) * scale
T = torch.from_numpy(data["t"].astype(np.float32))


def net():
    return torch.nn.Sequential(torch.nn.Linear(sd, hidden), torch.nn.ReLU(),
                               torch.nn.Linear(hidden, hidden), torch.nn.ReLU(),
                               torch.nn.Linear(hidden, na))


torch.manual_seed(1)
online, target = net(), net()
target.load_state_dict(online.state_dict())
opt = torch.optim.Adam(online.parameters(), lr=lr)
rng = np.random.default_rng(2)


def step(i):
    j = i % count
    with torch.no_grad():
        q = online(S[j:j + 1])[0]
        q = q.masked_fill(M2[j] == 0, float("-inf"))
        int(torch.argmax(q))
    idx = torch.from_numpy(rng.integers(0, count, 32))
    with torch.no_grad():
        q2 = target(S2[idx]).masked_fill(M2[idx] == 0, float("-inf")).max(1).values
        q2 = torch.where(T[idx] > 0, torch.zeros_like(q2), q2)
        y = R[idx] + gamma * q2
    q = online(S[idx]).gather(1, A[idx].unsqueeze(1)).squeeze(1)
    loss = torch.nn.functional.smooth_l1_loss(q, y)
    opt.zero_grad()
    loss.backward()
    opt.step()
    if (i + 1) % 500 == 0:
        target.load_state_dict(online.state_dict())


for i in range(warmup):
    step(i)
t0 = time.perf_counter()
for i in range(steps):
    step(i)
secs = time.perf_counter() - t0
print(f"PyTorch {torch.__version__} (python3-torch): {steps} steps in {secs:.2f} s = "
      f"{steps / secs:.1f} steps/s")
