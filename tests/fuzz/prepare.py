#!/usr/bin/env python3
"""Seeds and dictionaries for the fuzz targets (scripts/fuzz.sh; docs/reliability.md).

  prepare.py dict TARGET OUT    write TARGET's libFuzzer dictionary to OUT
  prepare.py seeds TARGET DIR   copy (or, for expr_fuzz, extract) TARGET's seeds into DIR

The JSON formats' dictionaries are made from the shipped schemas (docs/schema: every key,
every enum and const string, so every block type) and from the ports wired in the shipped
diagrams, so that they follow the formats as they change. The seeds are the shipped files
and the bad-input files of tests/data; the expression seeds are every expression and
condition written in them, each behind a byte that picks what `value` is.
"""
import glob
import json
import os
import shutil
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
SCHEMA = {
    "diagram_fuzz": "formica-diagram-1.schema.json",
    "scenario_fuzz": "formica-scenario-1.schema.json",
    "case_fuzz": "formica-cases-1.schema.json",
}
SEEDS = {
    "diagram_fuzz": ["diagrams/*.diagram.json", "diagrams/*/*.diagram.json",
                     "diagrams/*/*/*.diagram.json", "tests/data/bad/*.diagram.json",
                     "tests/data/sub/*.json", "tests/data/good/*.json",
                     "tests/data/fuzz/diagram_fuzz/*"],
    "scenario_fuzz": ["diagrams/scenarios/*.json", "diagrams/*/*.scenario.json",
                      "diagrams/*/*/*.scenario.json", "tests/data/bad-scenarios/*",
                      "tests/data/fuzz/scenario_fuzz/*"],
    "case_fuzz": ["tests/data/rules/*.cases.json", "tests/data/rules-selftest/*.json",
                  "tests/data/bad/*.cases.json", "diagrams/*/*.cases.json",
                  "diagrams/*/*/*.cases.json", "tests/data/fuzz/case_fuzz/*"],
    "vpl_fuzz": ["tests/fuzz/seeds/vpl/*", "tests/data/bad-vpl/*", "tests/data/fuzz/vpl_fuzz/*"],
}
EXPRESSION_KEYS = ("expression", "condition")
JSON_TOKENS = ["{", "}", "[", "]", ":", ",", "true", "false", "null", "0", "-1", "1e308",
               "0.5", "\"\"", "\"\\u0000\"", "\"\\ud800\""]


def quoted(text):
    """A dictionary entry: the text in double quotes, escaped as libFuzzer reads it."""
    out = []
    for ch in text.encode("utf-8"):
        c = chr(ch)
        if c in "\\\"":
            out.append("\\" + c)
        elif 32 <= ch < 127:
            out.append(c)
        else:
            out.append("\\x%02x" % ch)
    return "\"" + "".join(out) + "\""


def schema_words(node, keys, strings):
    if isinstance(node, dict):
        for k, v in node.items():
            if k == "properties" and isinstance(v, dict):
                keys.update(v.keys())
            elif k == "enum" and isinstance(v, list):
                strings.update(x for x in v if isinstance(x, str))
            elif k == "const" and isinstance(v, str):
                strings.add(v)
            schema_words(v, keys, strings)
    elif isinstance(node, list):
        for x in node:
            schema_words(x, keys, strings)


def shipped_json():
    for pattern in ("diagrams/*.json", "diagrams/*/*.json", "diagrams/*/*/*.json",
                    "tests/data/rules/*.json"):
        for path in sorted(glob.glob(os.path.join(ROOT, pattern))):
            try:
                with open(path, encoding="utf-8") as f:
                    yield json.load(f)
            except (OSError, ValueError):
                continue


def walk(node):
    yield node
    if isinstance(node, dict):
        for v in node.values():
            yield from walk(v)
    elif isinstance(node, list):
        for v in node:
            yield from walk(v)


def ports():
    """Port names wired in the shipped diagrams: "tick" of "tick.tick", "pose.heading"."""
    names = set()
    for doc in shipped_json():
        for node in walk(doc):
            if isinstance(node, dict) and isinstance(node.get("from"), str):
                for end in (node.get("from"), node.get("to")):
                    if isinstance(end, str) and "." in end:
                        names.add(end.split(".", 1)[1])
    return names


def expressions():
    found = []
    for doc in shipped_json():
        for node in walk(doc):
            if isinstance(node, dict):
                for key in EXPRESSION_KEYS:
                    if isinstance(node.get(key), str) and node[key] not in found:
                        found.append(node[key])
    return found


def write_dict(target, out):
    lines = ["# " + target + ": made by tests/fuzz/prepare.py; do not edit"]
    if target == "expr_fuzz":
        shutil.copyfile(os.path.join(ROOT, "tests/fuzz/expr.dict"), out)
        return
    if target == "vpl_fuzz":
        shutil.copyfile(os.path.join(ROOT, "tests/fuzz/vpl.dict"), out)
        return
    with open(os.path.join(ROOT, "docs/schema", SCHEMA[target]), encoding="utf-8") as f:
        schema = json.load(f)
    keys, strings = set(), set()
    schema_words(schema, keys, strings)
    words = set()
    for k in keys:
        words.add("\"" + k + "\":")
    for s in strings:
        words.add("\"" + s + "\"")
    for p in ports():
        words.add("." + p + "\"")
    words.update(JSON_TOKENS)
    lines += [quoted(w) for w in sorted(words)]
    with open(out, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")


def write_seeds(target, folder):
    os.makedirs(folder, exist_ok=True)
    if target == "expr_fuzz":
        for i, text in enumerate(expressions()):
            with open(os.path.join(folder, "expr-%04d" % i), "wb") as f:
                f.write(bytes([i % 7]) + text.encode("utf-8"))
        for path in sorted(glob.glob(os.path.join(ROOT, "tests/data/fuzz/expr_fuzz/*"))):
            shutil.copy(path, folder)
        return
    n = 0
    for pattern in SEEDS[target]:
        for path in sorted(glob.glob(os.path.join(ROOT, pattern))):
            if os.path.isfile(path):
                shutil.copyfile(path, os.path.join(folder, "%04d-%s" % (n, os.path.basename(path))))
                n += 1


def main(argv):
    if len(argv) != 4 or argv[1] not in ("dict", "seeds") or argv[2] not in (
            "diagram_fuzz", "scenario_fuzz", "case_fuzz", "expr_fuzz", "vpl_fuzz"):
        sys.stderr.write(__doc__)
        return 2
    if argv[1] == "dict":
        write_dict(argv[2], argv[3])
    else:
        write_seeds(argv[2], argv[3])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
