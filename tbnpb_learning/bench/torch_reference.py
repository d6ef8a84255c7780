"""PyTorch reference of the tbnpb_learning benchmark workload (run by `bench` in its venv).

The same shapes as bench_core: 9000 samples, dim(u) 7, dim(p) 2, K 9, batch 300, a
9-300x5-3 tanh network, Adam on W and the PB table; the online update is 3 steps of momentum
SGD (lr 0.1, momentum 0.9) on p over 20 samples with W fixed; the estimate is one forward
pass. Two threads. Prints one JSON object.
"""
import json
import sys
import time

import torch

torch.set_num_threads(2)
torch.manual_seed(1)
N, DU, DP, K, B = 9000, 7, 2, 9, 300
EPOCHS = int(sys.argv[1]) if len(sys.argv) > 1 else 5
UPDATES = int(sys.argv[2]) if len(sys.argv) > 2 else 300
ESTIMATES = int(sys.argv[3]) if len(sys.argv) > 3 else 2000


def network():
    layers, width = [], DU + DP
    for _ in range(5):
        layers += [torch.nn.Linear(width, 300), torch.nn.Tanh()]
        width = 300
    layers.append(torch.nn.Linear(width, 3))
    return torch.nn.Sequential(*layers)


def percentile(v, q):
    v = sorted(v)
    return v[min(len(v) - 1, int(q * (len(v) - 1) + 0.5))]


net = network()
u = torch.randn(N, DU)
x = torch.randn(N, 3)
state = torch.arange(N) % K
pb = torch.nn.Parameter(torch.zeros(K, DP))
opt = torch.optim.Adam(list(net.parameters()) + [pb], lr=1e-3)
loss_fn = torch.nn.MSELoss()

epoch_s = []
for e in range(EPOCHS + 1):
    t = time.perf_counter()
    perm = torch.randperm(N)
    for i in range(0, N, B):
        idx = perm[i:i + B]
        inp = torch.cat([u[idx], pb[state[idx]]], dim=1)
        loss = loss_fn(net(inp), x[idx])
        opt.zero_grad()
        loss.backward()
        opt.step()
    if e > 0:
        epoch_s.append(time.perf_counter() - t)

for prm in net.parameters():
    prm.requires_grad_(False)
ub, xb = u[:20], x[:20]
p = torch.zeros(DP, requires_grad=True)
sgd = torch.optim.SGD([p], lr=0.1, momentum=0.9)
update_s = []
for _ in range(UPDATES):
    t = time.perf_counter()
    for _ in range(3):
        loss = loss_fn(net(torch.cat([ub, p.expand(20, DP)], dim=1)), xb)
        sgd.zero_grad()
        loss.backward()
        sgd.step()
    update_s.append(time.perf_counter() - t)

est_s = []
with torch.no_grad():
    pp = p.detach().unsqueeze(0)
    for i in range(ESTIMATES):
        t = time.perf_counter()
        net(torch.cat([u[i % N].unsqueeze(0), pp], dim=1))
        est_s.append(time.perf_counter() - t)

print(json.dumps({'train_epoch_s': percentile(epoch_s, 0.5), 'update_p50_ms': 1e3 * percentile(update_s, 0.5),
                  'update_p99_ms': 1e3 * percentile(update_s, 0.99), 'estimate_p50_us': 1e6 * percentile(est_s, 0.5),
                  'torch': torch.__version__, 'threads': torch.get_num_threads()}))
