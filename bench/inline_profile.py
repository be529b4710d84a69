#!/usr/bin/env python3
"""Instructions per step of each function of the normal (inlined) build, through its inlining.

Reads two `valgrind --tool=callgrind --dump-instr=yes` outputs of the same binary (a run of
K steps and a run of 0 steps of the same warmed-up world), takes the difference per
instruction address, and charges each address to every function of its inline chain
(`addr2line -i`), so a stage inlined into `Character::step` still gets its own inclusive
figure. With `--under NAME`, the addresses inside NAME are charged to the function NAME
calls directly (`[self]`: NAME's own lines), which splits one function into its parts.
Usage: inline_profile.py BINARY RUN0.out RUNK.out K [--under NAME] [--min N]
"""
import argparse
import collections
import re
import subprocess


def self_costs(path, binary_name):
    """Self instructions per address of `binary_name`'s code in one callgrind output."""
    cost = collections.Counter()
    names = {}
    ob = None
    addr = 0
    after_calls = False
    for raw in open(path):
        raw = raw.rstrip("\n")
        if not raw or raw[0] == "#":
            continue
        if raw.startswith(("ob=", "cob=")):
            m = re.match(r"\((\d+)\)(?: (.*))?", raw.split("=", 1)[1])
            if m.group(2):
                names[m.group(1)] = m.group(2)
            if raw.startswith("ob="):
                ob = names[m.group(1)]
            continue
        if raw.startswith("calls="):
            # The next cost line is the call's inclusive cost, not the caller's own.
            after_calls = True
            continue
        if raw[0] in "0123456789+-*":
            parts = raw.split()
            p = parts[0]
            if p.startswith("0x"):
                addr = int(p, 16)
            elif p[0] in "+-":
                step = int(p[1:], 16) if p[1:].startswith("0x") else int(p[1:])
                addr += step if p[0] == "+" else -step
            if after_calls:
                after_calls = False
                continue
            if ob and ob.endswith(binary_name) and len(parts) >= 3:
                cost[addr] += int(parts[2])
    return cost


def short(name):
    name = re.sub(r"::h[0-9a-f]{16}$", "", name)
    return re.sub(r"<impl [^>]*>", "<impl>", name)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("run0")
    ap.add_argument("runk")
    ap.add_argument("k", type=float)
    ap.add_argument("--under")
    ap.add_argument("--min", type=float, default=10.0)
    a = ap.parse_args()
    base = a.binary.rsplit("/", 1)[-1]
    c0, ck = self_costs(a.run0, base), self_costs(a.runk, base)
    diff = {x: ck[x] - c0.get(x, 0) for x in ck if ck[x] != c0.get(x, 0)}
    addrs = sorted(diff)
    out = subprocess.run(
        ["addr2line", "-i", "-f", "-C", "-a", "-e", a.binary],
        input="".join(f"{x:#x}\n" for x in addrs),
        capture_output=True,
        text=True,
        check=True,
    ).stdout.splitlines()
    inclusive = collections.Counter()
    i = 0
    while i < len(out):
        addr = int(out[i], 16)
        i += 1
        chain = []  # innermost first
        while i < len(out) and not out[i].startswith("0x"):
            chain.append(short(out[i]))
            i += 2
        if a.under:
            at = [j for j, n in enumerate(chain) if n.endswith(a.under)]
            if not at:
                continue
            j = at[-1]
            charged = [chain[j - 1] if j > 0 else "[self]"]
        else:
            charged = list(dict.fromkeys(chain))
        for n in charged:
            inclusive[n] += diff[addr]
    total = sum(diff.values()) / a.k
    print(f"instructions per step, inclusive through inlining ({total:.0f} in all)")
    for n, v in sorted(inclusive.items(), key=lambda kv: -kv[1]):
        if v / a.k >= a.min:
            print(f"{v / a.k:8.0f}  {n}")


if __name__ == "__main__":
    main()
