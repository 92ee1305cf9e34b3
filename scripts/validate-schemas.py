#!/usr/bin/env python3
"""Validates Formica's files against the JSON Schemas in docs/schema/ (`formica schema`).

    scripts/validate-schemas.py                 # every shipped file, the broken ones, self-test
    scripts/validate-schemas.py FILE...         # only these; exit 1 if one does not validate

With no FILE it checks that:
  - the three schemas are valid draft 2020-12 schemas (check_schema);
  - every shipped diagram, scenario and case file validates (diagrams/, tests/data/ but its
    bad-input corpora and the sub-diagrams named bad_*);
  - each file of BROKEN, whose mistake is one a schema can see, is rejected, with an error
    at the place the loader reports it;
  - copies of a good file, each broken in one way in a temporary folder, are rejected.
Run by ctest (tests/CMakeLists.txt: schema_validates_shipped_files) with the source folder
as the working directory. Needs Debian's python3-jsonschema.
"""
import copy
import glob
import json
import os
import sys
import tempfile

from jsonschema import Draft202012Validator

SCHEMAS = {
    "formica-diagram/1": "docs/schema/formica-diagram-1.schema.json",
    "formica-scenario/1": "docs/schema/formica-scenario-1.schema.json",
    "formica-cases/1": "docs/schema/formica-cases-1.schema.json",
}

# Broken files and the JSON pointer (as a list) where the schema must find the mistake:
# the place the loader reports it, or its nearest parent object.
BROKEN = {
    "tests/data/bad/E003-missing-format.diagram.json": [],
    "tests/data/bad/E003-wrong-format-version.diagram.json": ["format"],
    "tests/data/bad/E008-blocks-not-a-list.diagram.json": ["blocks"],
    "tests/data/bad/E009-unknown-key.diagram.json": ["blocks", 0],
    "tests/data/bad/E011-missing-block-id.diagram.json": ["blocks", 0],
    "tests/data/bad/E013-invalid-block-id.diagram.json": ["blocks", 0, "id"],
    "tests/data/bad/E014-missing-block-type.diagram.json": ["blocks", 0],
    "tests/data/bad/E023-malformed-wire-end.diagram.json": ["wires", 0, "from"],
    "tests/data/bad/E023-field-on-the-to-end.diagram.json": ["wires", 1, "to"],
    "tests/data/bad/E030-unknown-parameter.diagram.json": ["blocks", 0, "params"],
    "tests/data/bad/E031-wrong-parameter-type.diagram.json": ["blocks", 0, "params", "period"],
    "tests/data/bad/E032-parameter-out-of-range.diagram.json": ["blocks", 0, "params", "period"],
    "tests/data/bad/E033-missing-required-parameter.diagram.json": ["blocks", 1],
    "tests/data/bad/E035-parameter-without-default.diagram.json": ["params", "period"],
    "tests/data/bad/E037-unknown-type.diagram.json": ["params", "period", "type"],
    "tests/data/bad/E071-variable-without-initial.diagram.json": ["variables", "count"],
    "tests/data/bad-scenarios/E003-wrong-format.scenario.json": ["format"],
    "tests/data/bad-scenarios/E009-unknown-key.scenario.json": [],
    "tests/data/bad-scenarios/E100-unknown-model.scenario.json": ["robots", 0, "model"],
    "tests/data/bad-scenarios/E104-negative-duration.scenario.json": ["duration"],
    "tests/data/bad-scenarios/E104-negative-step.scenario.json": ["world", "step"],
    "tests/data/bad-scenarios/E105-unknown-event.scenario.json": ["events", 0, "do"],
    "tests/data/bad-scenarios/E008-reach-without-within.scenario.json": ["expect", "reach", 0],
    "tests/data/bad-scenarios/E008-text-that-is-not-text.scenario.json": ["world", "obstacles", 0,
                                                                        "shape"],
    "tests/data/bad/E009-unknown-key-in-a-case.cases.json": ["cases", 0, "steps", 0],
    "tests/data/bad/E008-case-step-at-a-string.cases.json": ["cases", 0, "steps", 0, "at"],
    "tests/data/bad/E104-case-step-after-1e6-seconds.cases.json": ["cases", 0, "steps", 0, "at"],
    "tests/data/bad-scenarios/E104-step-past-the-nanosecond-clock.scenario.json": ["world", "step"],
    "tests/data/bad-scenarios/E104-event-after-1e6-seconds.scenario.json": ["events", 0, "at"],
}

NOT_SHIPPED_AS_GOOD = ("tests/data/bad/", "tests/data/bad-scenarios/E", "tests/data/sub/bad_",
                       "tests/data/fuzz/")


def load(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def validators():
    out = {}
    for fmt, path in SCHEMAS.items():
        schema = load(path)
        Draft202012Validator.check_schema(schema)
        out[fmt] = Draft202012Validator(schema)
    return out


def kind_of(path, doc):
    fmt = doc.get("format") if isinstance(doc, dict) else None
    if fmt in SCHEMAS:
        return fmt
    if path.endswith(".scenario.json"):
        return "formica-scenario/1"
    if path.endswith(".cases.json"):
        return "formica-cases/1"
    return "formica-diagram/1"


def errors(vals, path, doc=None):
    doc = load(path) if doc is None else doc
    return list(vals[kind_of(path, doc)].iter_errors(doc))


def where(error):
    return "/" + "/".join(str(p) for p in error.absolute_path)


# Formats without a schema of their own: a tutorial's changes file is checked by its test
# (TutorialStep.ChangesFileSaysWhatToChangeMeasureAndExpect, docs/tutorials.md).
NO_SCHEMA = ("formica-changes/1",)


def has_schema(path):
    doc = load(path)
    return not (isinstance(doc, dict) and doc.get("format") in NO_SCHEMA)


def shipped_files():
    files = glob.glob("diagrams/**/*.json", recursive=True)
    files += glob.glob("tests/data/**/*.json", recursive=True)
    return sorted(f for f in files if not f.startswith(NOT_SHIPPED_AS_GOOD) and has_schema(f))


def check_good(vals, files):
    failed = 0
    for f in files:
        for e in errors(vals, f):
            print(f"{f}:{where(e)}: {e.message}")
            failed += 1
    return failed


def check_broken(vals):
    failed = 0
    for f, at in BROKEN.items():
        found = errors(vals, f)
        # The schema reports the mistake at the place, or inside it (an if/then of a block
        # reports at its params).
        if not any(list(e.absolute_path)[: len(at)] == at for e in found):
            print(f"{f}: expected a schema error at /{'/'.join(map(str, at))}, got "
                  f"{[where(e) + ': ' + e.message for e in found] or 'none'}")
            failed += 1
    return failed


# Each makes one mistake in a copy of diagrams/examples/counter.diagram.json.
def mutations(good):
    def unknown_top_key(d):
        d["blokcs"] = []

    def wrong_param_type(d):
        d["blocks"][0]["params"] = {"period": "fast"}

    def misspelt_param(d):
        d["blocks"][0]["params"] = {"perod": 0.5}

    def bad_wire(d):
        d["wires"][0]["from"] = "tick"

    def misspelt_block_type(d):
        d["blocks"][0]["type"] = "flow.clokc"

    def view_not_a_pair(d):
        d["view"] = {"tick": [1]}

    for change in (unknown_top_key, wrong_param_type, misspelt_param, bad_wire,
                   misspelt_block_type, view_not_a_pair):
        d = copy.deepcopy(good)
        change(d)
        yield change.__name__, d


def self_test(vals):
    """The check fails when it should: broken copies of a good file, written to a temporary
    folder and validated from there, are rejected."""
    source = "diagrams/examples/counter.diagram.json"
    good = load(source)
    assert good["blocks"][0]["type"] == "flow.clock", "the self-test expects a clock first"
    failed = 0
    with tempfile.TemporaryDirectory() as tmp:
        for name, doc in mutations(good):
            path = os.path.join(tmp, name + ".diagram.json")
            with open(path, "w", encoding="utf-8") as f:
                json.dump(doc, f)
            if not errors(vals, path):
                print(f"self-test: a copy of {source} with {name} validates")
                failed += 1
    # A reference to a declared parameter is a value of any type.
    ref = copy.deepcopy(good)
    ref["blocks"][0]["params"] = {"period": "$period"}
    if errors(vals, source, ref):
        print("self-test: a \"$name\" parameter value is rejected")
        failed += 1
    return failed


def main(argv):
    vals = validators()
    if argv:
        failed = check_good(vals, argv)
        return 1 if failed else 0
    files = shipped_files()
    failed = check_good(vals, files) + check_broken(vals) + self_test(vals)
    print(f"{len(files)} shipped files validated, {len(BROKEN)} broken files rejected: "
          f"{'ok' if not failed else str(failed) + ' failures'}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
