#!/usr/bin/env python3
"""One full MADDPG update of the paper's fleet in PyTorch: the anchor that
bench/run_anchors.sh compares learning_bench's BM_MaddpgFullUpdate30Agents*
with (bench/RESULTS.md, Anchors).

Sizes as MaddpgLearner (policies/src/learning_maddpg.cpp, docs/learning.md):
30 agents; per agent an actor 37 -> 64 -> 64 -> 5 and a centralised critic
(30*37 + 30*5) -> 64 -> 64 -> 1, ReLU, a target copy of each; batch 1024;
Adam (lr 0.01 both); gamma 0.95; gradients clipped by global norm 0.5; soft
updates tau 0.01; actor loss -mean Q + 1e-3 mean(logits^2) with a
Gumbel-softmax (temperature 1) sample of agent i's own action.

One full update = for each of the 30 agents: sample a batch of its
transitions from a joint store of 4096 snapshots (indices o -> o'), the TD
target y = r + gamma (1 - done) Q'_i(x', a') with a'_i a Gumbel-softmax
sample of the target actor and a'_j (j != i) the stored actions (as ours:
the other AGVs are mid-move), one critic and one actor step, both gradients
taken at the critic's weights before its step (as ours), soft updates.

Two variants, both printed:
- "plain": what a straightforward PyTorch port does: the actor's critic
  pass runs the whole critic again on the joint input with a_i replaced;
- "shared_first_layer": our algebra: the critic's first-layer product over
  the joint input is computed once and the actor pass only adds
  W0[:, a_i] (sample - a_i) (W0 is linear in the input).
Neither deduplicates repeated snapshots within a batch (ours does); compare
with learning_bench's large-store case for like-for-like work.

CPU, float32, torch.set_num_threads(1) and one inter-op thread: agvsim's
learner runs on one thread (Eigen without OpenMP, no threading in the
update). Prints one JSON line: ms per full update, median of --repeats.
"""

import argparse
import json
import statistics
import time

import torch
import torch.nn as nn

AGENTS = 30
OBS = 37
ACT = 5
HIDDEN = 64
BATCH = 1024
SNAPSHOTS = 4096
GAMMA = 0.95
TAU = 0.01
LR = 0.01
CLIP = 0.5
LOGIT_PENALTY = 1e-3
JOINT = AGENTS * (OBS + ACT)


def mlp(inputs, outputs):
    return nn.Sequential(nn.Linear(inputs, HIDDEN), nn.ReLU(), nn.Linear(HIDDEN, HIDDEN), nn.ReLU(),
                         nn.Linear(HIDDEN, outputs))


def gumbel_softmax(logits, temperature=1.0):
    u = torch.rand_like(logits).clamp_(min=torch.finfo(torch.float32).tiny)
    return torch.softmax((logits - torch.log(-torch.log(u))) / temperature, dim=1)


class Agent:
    def __init__(self):
        self.actor = mlp(OBS, ACT)
        self.critic = mlp(JOINT, 1)
        self.target_actor = mlp(OBS, ACT)
        self.target_critic = mlp(JOINT, 1)
        self.target_actor.load_state_dict(self.actor.state_dict())
        self.target_critic.load_state_dict(self.critic.state_dict())
        for p in list(self.target_actor.parameters()) + list(self.target_critic.parameters()):
            p.requires_grad_(False)
        self.actor_opt = torch.optim.Adam(self.actor.parameters(), lr=LR)
        self.critic_opt = torch.optim.Adam(self.critic.parameters(), lr=LR)


def first_layer(critic, x, a):
    """Pre-activation of the critic's first layer over [x; a] without concatenating."""
    w, b = critic[0].weight, critic[0].bias
    return torch.addmm(b, x, w[:, :AGENTS * OBS].t()) + a @ w[:, AGENTS * OBS:].t()


def rest(critic, z0):
    return critic[4](torch.relu(critic[2](torch.relu(z0)))).squeeze(1)


def soft_update(target, source):
    with torch.no_grad():
        # target = (1 - tau) target + tau source, fused over the list (torch 1.13 lacks _foreach_lerp_).
        targets = list(target.parameters())
        torch._foreach_mul_(targets, 1.0 - TAU)
        torch._foreach_add_(targets, list(source.parameters()), alpha=TAU)


def update(agent, i, store, shared_first_layer):
    observations, actions, transitions = store
    picks = torch.randint(0, transitions["from"].numel(), (BATCH,))
    src, dst = transitions["from"][picks], transitions["to"][picks]
    reward, done = transitions["reward"][picks], transitions["done"][picks]
    x, a = observations[src], actions[src]
    x_next, a_next = observations[dst], actions[dst]
    own_obs = slice(i * OBS, (i + 1) * OBS)
    own_act = slice(i * ACT, (i + 1) * ACT)
    own_w = AGENTS * OBS + i * ACT

    with torch.no_grad():
        next_sample = gumbel_softmax(agent.target_actor(x_next[:, own_obs]))
        a_next = a_next.clone()
        a_next[:, own_act] = next_sample
        y = reward + GAMMA * (1.0 - done) * rest(agent.target_critic, first_layer(agent.target_critic, x_next, a_next))

    z0 = first_layer(agent.critic, x, a)
    critic_loss = (rest(agent.critic, z0) - y).pow(2).mean()
    agent.critic_opt.zero_grad(set_to_none=True)
    critic_loss.backward()

    logits = agent.actor(x[:, own_obs])
    sample = gumbel_softmax(logits)
    if shared_first_layer:
        w_own = agent.critic[0].weight[:, own_w:own_w + ACT].detach()
        z0_actor = z0.detach() + (sample - a[:, own_act]) @ w_own.t()
        q = rest(agent.critic, z0_actor)
    else:
        a_actor = torch.cat([a[:, :i * ACT], sample, a[:, (i + 1) * ACT:]], dim=1)
        q = agent.critic(torch.cat([x, a_actor], dim=1)).squeeze(1)
    actor_loss = -q.mean() + LOGIT_PENALTY * logits.pow(2).mean()
    actor_params = list(agent.actor.parameters())
    # Only the actor's gradient: the critic's .grad already holds its own loss's.
    grads = torch.autograd.grad(actor_loss, actor_params)
    for p, g in zip(actor_params, grads):
        p.grad = g

    nn.utils.clip_grad_norm_(agent.critic.parameters(), CLIP)
    agent.critic_opt.step()
    nn.utils.clip_grad_norm_(actor_params, CLIP)
    agent.actor_opt.step()
    soft_update(agent.target_critic, agent.critic)
    soft_update(agent.target_actor, agent.actor)


def make_store(agent_stride):
    """Snapshots as learning_bench builds them: agent j decides every agent_stride-th snapshot."""
    observations = torch.randn(SNAPSHOTS, AGENTS * OBS)
    actions = torch.zeros(SNAPSHOTS, AGENTS * ACT)
    s = torch.arange(SNAPSHOTS).unsqueeze(1)
    j = torch.arange(AGENTS).unsqueeze(0)
    actions.scatter_(1, j * ACT + (s + j) % ACT, 1.0)  # agent j's one-hot action (s + j) mod 5
    per_agent = []
    for j in range(AGENTS):
        decisions = [s for s in range(SNAPSHOTS) if (s + j) % agent_stride == 0]
        src = torch.tensor(decisions[:-1])
        dst = torch.tensor(decisions[1:])
        per_agent.append({"from": src, "to": dst, "reward": torch.randn(src.numel()),
                          "done": torch.zeros(src.numel())})
    return observations, actions, per_agent


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeats", type=int, default=5, help="timed full updates (after one warm-up)")
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--agent-stride", type=int, default=2,
                        help="30: learning_bench's small store (136 transitions per agent), "
                             "2: its large store (2048)")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    torch.set_num_interop_threads(1)
    torch.manual_seed(9)

    observations, actions, per_agent = make_store(args.agent_stride)
    result = {"side": "pytorch", "torch": torch.__version__, "threads": torch.get_num_threads(),
              "agents": AGENTS, "batch": BATCH, "agent_stride": args.agent_stride, "repeats": args.repeats}
    for variant in ("plain", "shared_first_layer"):
        agents = [Agent() for _ in range(AGENTS)]
        times, cpu_times = [], []
        for r in range(args.repeats + 1):
            start, cpu_start = time.perf_counter(), time.process_time()
            for i, agent in enumerate(agents):
                update(agent, i, (observations, actions, per_agent[i]), variant == "shared_first_layer")
            if r > 0:  # the first one pays for allocations and lazy initialisation
                times.append((time.perf_counter() - start) * 1e3)
                cpu_times.append((time.process_time() - cpu_start) * 1e3)
        result[f"ms_per_full_update_{variant}"] = round(statistics.median(times), 2)
        # CPU time too: on a shared machine wall time includes the waits for a core.
        result[f"cpu_ms_per_full_update_{variant}"] = round(statistics.median(cpu_times), 2)
    print(json.dumps(result))


if __name__ == "__main__":
    main()
