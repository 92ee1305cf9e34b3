#!/usr/bin/env python3
"""Blocks and wires of diagrams, each with the parts it uses (every part file counted once,
however often it is used; comments are not blocks).

    scripts/count-blocks.py diagrams/leader.diagram.json diagrams/follower.diagram.json
"""
import json
import os
import sys


def part_file(block_type, here):
    if block_type.endswith(".diagram.json"):
        path = os.path.join(here, block_type)
    else:
        path = os.path.join(here, block_type + ".diagram.json")
    return os.path.normpath(path) if os.path.isfile(path) else None


def count(path, seen):
    if path in seen:
        return 0, 0
    seen.add(path)
    with open(path, encoding="utf-8") as f:
        diagram = json.load(f)
    blocks = [b for b in diagram.get("blocks", []) if b.get("type") != "flow.comment"]
    n_blocks, n_wires = len(blocks), len(diagram.get("wires", []))
    for b in blocks:
        sub = part_file(b.get("type", ""), os.path.dirname(path))
        if sub:
            sb, sw = count(sub, seen)
            n_blocks += sb
            n_wires += sw
    return n_blocks, n_wires


def main():
    for path in sys.argv[1:]:
        own_blocks, own_wires = count(os.path.normpath(path), set())
        print(f"{path}: {own_blocks} blocks, {own_wires} wires (with its parts)")


if __name__ == "__main__":
    main()
