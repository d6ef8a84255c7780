"""PyTorch reference of one tool-tip control solve (run by `bench` in the learning bench's venv).

The same loop as tbnpb_control's optimiser: a 9-300x5-3 tanh network, u 7-D, p 2-D; 10
iterations of L = ||h(u, p) - x_ref|| + 0.3 ||u - u_ref||, dL/du by autograd, 30 line-search
candidates in one batched forward pass, keep the best. Two threads. Prints one JSON object.
"""
import json
import sys
import time

import torch

torch.set_num_threads(2)
torch.manual_seed(1)
SOLVES = int(sys.argv[1]) if len(sys.argv) > 1 else 300
layers, width = [], 9
for _ in range(5):
    layers += [torch.nn.Linear(width, 300), torch.nn.Tanh()]
    width = 300
layers.append(torch.nn.Linear(width, 3))
net = torch.nn.Sequential(*layers)
for prm in net.parameters():
    prm.requires_grad_(False)
p = torch.zeros(2)
gammas = torch.linspace(0, 0.5, 30).unsqueeze(1)


def loss_of(u, x_ref, u_ref):
    return torch.linalg.norm(net(torch.cat([u, p.expand(u.shape[0], 2)], dim=1)) - x_ref, dim=1) + \
        0.3 * torch.linalg.norm(u - u_ref, dim=1)


ms = []
for i in range(SOLVES):
    u_ref = torch.randn(1, 7) * 0.5
    x_ref = torch.randn(1, 3) * 0.3
    t = time.perf_counter()
    u = u_ref.clone()
    for _ in range(10):
        u.requires_grad_(True)
        L = loss_of(u, x_ref, u_ref).sum()
        g, = torch.autograd.grad(L, u)
        with torch.no_grad():
            cand = u - gammas * g
            best = torch.argmin(loss_of(cand, x_ref, u_ref))
            u = cand[best:best + 1].clone()
    ms.append(1e3 * (time.perf_counter() - t))
ms.sort()
p99 = ms[min(len(ms) - 1, int(0.99 * (len(ms) - 1) + 0.5))]
print(json.dumps({'solve_p50_ms': ms[len(ms) // 2], 'solve_p99_ms': p99, 'torch': torch.__version__,
                  'threads': torch.get_num_threads()}))
