#!/usr/bin/env python3
"""Writes the binary (format version 2) seeds of the model fuzz targets.

fuzz/corpus/model_payload/*_v2: the policy byte (0 qlearning, 1 maddpg) and a
payload for the tests' two-AGV layout (tests/data/train/tiny);
fuzz/corpus/model_file/*_v2.model: whole files. The networks have one unit
per hidden layer (the shipped learners have 64), so each seed stays a few KB:
the reader walks the text line, the section header and the block count, then
refuses the first layer widths, and the fuzzer mutates from there. The
layout follows docs/learning.md ("Model files") and is written here by hand,
independently of agvsim's writer. Run from the repository root.
"""
import pathlib
import struct

MASK = (1 << 64) - 1
P1, P2, P3, P4, P5 = (0x9E3779B185EBCA87, 0xC2B2AE3D27D4EB4F, 0x165667B19E3779F9,
                      0x85EBCA77C2B2AE63, 0x27D4EB2F165667C5)


def rotl(x, r):
    return ((x << r) | (x >> (64 - r))) & MASK


def xxh64(data):
    """XXH64 with seed 0 (Y. Collet's specification), as io/src/model_digest.cpp."""
    def rnd(acc, lane):
        return rotl((acc + lane * P2) & MASK, 31) * P1 & MASK
    n, p = len(data), 0
    if n >= 32:
        v = [(P1 + P2) & MASK, P2, 0, (-P1) & MASK]
        while p + 32 <= n:
            for i in range(4):
                v[i] = rnd(v[i], struct.unpack_from('<Q', data, p + 8 * i)[0])
            p += 32
        h = (rotl(v[0], 1) + rotl(v[1], 7) + rotl(v[2], 12) + rotl(v[3], 18)) & MASK
        for lane in v:
            h = ((h ^ rnd(0, lane)) * P1 + P4) & MASK
    else:
        h = P5
    h = (h + n) & MASK
    while p + 8 <= n:
        h = (rotl(h ^ rnd(0, struct.unpack_from('<Q', data, p)[0]), 27) * P1 + P4) & MASK
        p += 8
    if p + 4 <= n:
        h = (rotl(h ^ (struct.unpack_from('<I', data, p)[0] * P1 & MASK), 23) * P2 + P3) & MASK
        p += 4
    while p < n:
        h = rotl(h ^ (data[p] * P5 & MASK), 11) * P1 & MASK
        p += 1
    h ^= h >> 33
    h = h * P2 & MASK
    h ^= h >> 29
    h = h * P3 & MASK
    return h ^ (h >> 32)


FORMATS = {'u32 ': ('I', 4), 'u64 ': ('Q', 8), 'f32 ': ('f', 4), 'f64 ': ('d', 8)}


def block(tag, rows, cols, values):
    code, size = FORMATS[tag]
    assert len(values) == rows * cols
    return (tag.encode() + struct.pack('<IQQQ', size, rows, cols, rows * cols * size) +
            struct.pack('<%d%s' % (len(values), code), *values))


def section(blocks):
    return b'AGVB' + struct.pack('<IQ', 0x01020304, len(blocks)) + b''.join(blocks)


def mlp(dims):
    """An MLP's blocks: its layer widths, then W0, b0, W1, b1, ... (column-major)."""
    out = [block('u64 ', len(dims), 1, dims)]
    for fan_in, fan_out in zip(dims, dims[1:]):
        out.append(block('f32 ', fan_out, fan_in, [0.25 * ((i % 7) - 3) for i in range(fan_in * fan_out)]))
        out.append(block('f32 ', fan_out, 1, [0.0] * fan_out))
    return out


def maddpg(agents, obs, act, shared):
    identity = agents if shared else 0
    actor = [obs + identity, 1, 1, act]
    critic = [agents * (obs + act) + identity, 1, 1, 1]
    blocks = []
    for _ in range(1 if shared else agents):
        for dims in (actor, critic, actor, critic):
            blocks += mlp(dims)
    return b'agvsim-maddpg 2 %d %d %d %d\n' % (agents, obs, act, int(shared)) + section(blocks)


def model_file(policy, payload):
    return (b'agvsim-model 2\npolicy %s\nlayout_fingerprint 0000000000000000\nagents 0\npayload_bytes %d\n'
            b'payload_xxh64 %016x\n' % (policy.encode(), len(payload), xxh64(payload))) + payload


assert xxh64(b'') == 0xEF46DB3751D8E999 and xxh64(b'abc') == 0x44BC2CF5AD770999
assert xxh64(b'a' * 100) == 0x375041E8B1DECFB3

qtables = b'agvsim-qtables 2 2 0\n' + section([
    block('u64 ', 1, 2, [3, 17]), block('f64 ', 5, 2, [0.5, 0, 0, -1.25, 0, 0, 2, 0, 0, 0]),
    block('u64 ', 1, 0, []), block('f64 ', 5, 0, [])])
route_qtables = b'agvsim-route-qlearning 2 1 1 4\n' + section([
    block('u64 ', 1, 2, [5, 9]), block('f64 ', 7, 2, [0.25, 0, 0, 0, 0, 0, -1.5] + [0] * 7),
    block('u32 ', 7, 2, [3, 0, 0, 0, 0, 0, 2] + [1] * 7)])
# Paper actions: 42 observations and 5 actions per AGV, a network per AGV;
# route-level: 4 critic slots of 58 features and 7 actions, one shared network.
paper_maddpg = maddpg(2, 42, 5, False)
route_maddpg = b'agvsim-route-maddpg 2 1 1\n' + maddpg(4, 58, 7, True)

corpus = pathlib.Path('fuzz/corpus')
seeds = {
    'model_payload/qtables_v2': b'\0' + qtables,
    'model_payload/route_qtables_v2': b'\0' + route_qtables,
    'model_payload/maddpg_v2': b'\1' + paper_maddpg,
    'model_payload/route_maddpg_v2': b'\1' + route_maddpg,
    'model_file/qlearning_v2.model': model_file('qlearning', route_qtables),
    'model_file/maddpg_v2.model': model_file('maddpg', route_maddpg),
}
for name, data in seeds.items():
    assert len(data) < 64 * 1024, name
    (corpus / name).write_bytes(data)
    print('%-36s %6d bytes' % (name, len(data)))
