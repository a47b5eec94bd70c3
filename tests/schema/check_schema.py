#!/usr/bin/python3
"""ctest schema.graph_files: the JSON Schema that `fovea schema` prints is a valid Draft 2020-12
schema, accepts every graph file of graphs/, tests/golden/ and tests/cli/data/ (any *.json with a
top-level "fovea" key, placeholders included), and rejects the bad graphs of
tests/data/bad_graphs/ whose fault a schema can see, at the JSON pointer expected.json names.

Usage: check_schema.py FOVEA_BINARY REPO_ROOT

Prints one line per file and ends with "N passed, M failed"; exits 1 when anything failed.
Needs python3-jsonschema (4.x, for Draft202012Validator).
"""

import json
import pathlib
import subprocess
import sys

import jsonschema

# Graph folders whose files must all be accepted (include parts and behaviour files too).
GOOD_DIRS = ["graphs", "tests/golden", "tests/cli/data"]

# Bad graphs whose fault the schema catches: node types, parameter names, types, ranges, enums,
# and the top-level shape. The other faults (edges, cycles, sources, includes, placeholders,
# duplicate keys) need the graph, so only `fovea validate` finds them.
SCHEMA_REJECTS = [
    "unknown_type.json",
    "unknown_param.json",
    "wrong_param_type.json",
    "out_of_range.json",
    "not_one_of.json",
    "missing_version.json",
    "wrong_version.json",
    "unknown_top_key.json",
    "malformed_edge.json",
    "node_id_with_dot.json",
    "many_faults.json",
]


def pointer(path):
    """JSON pointer (RFC 6901) of a jsonschema error's absolute_path."""
    return "".join("/" + str(p).replace("~", "~0").replace("/", "~1") for p in path)


def parent(ptr):
    return ptr[: ptr.rfind("/")] if ptr else ""


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    fovea, root = sys.argv[1], pathlib.Path(sys.argv[2])
    out = subprocess.run([fovea, "schema"], check=True, capture_output=True, text=True).stdout
    schema = json.loads(out)
    passed = failed = 0

    def report(ok, name, why=""):
        nonlocal passed, failed
        if ok:
            passed += 1
        else:
            failed += 1
        print(("ok    " if ok else "FAIL  ") + name + (": " + why if why else ""))

    try:
        jsonschema.Draft202012Validator.check_schema(schema)
        report(True, "fovea schema is a valid Draft 2020-12 schema")
    except jsonschema.SchemaError as e:
        report(False, "fovea schema is a valid Draft 2020-12 schema", e.message)
        print(f"{passed} passed, {failed} failed")
        return 1
    validator = jsonschema.Draft202012Validator(schema)

    good = 0
    for d in GOOD_DIRS:
        for f in sorted((root / d).rglob("*.json")):
            rel = f.relative_to(root).as_posix()
            try:
                doc = json.loads(f.read_text())
            except ValueError as e:
                # Only graph files are checked; a broken JSON file with "fovea" in it is still one.
                if '"fovea"' in f.read_text():
                    report(False, rel, f"not JSON: {e}")
                continue
            if not isinstance(doc, dict) or "fovea" not in doc:
                continue  # case.json, expected outputs: not graph files
            good += 1
            errors = sorted(validator.iter_errors(doc), key=lambda e: list(e.absolute_path))
            report(not errors, rel,
                   "; ".join(f"{pointer(e.absolute_path) or '/'}: {e.message}" for e in errors[:5]))
    if good == 0:
        report(False, "graph files", "found none under " + ", ".join(GOOD_DIRS))

    bad_dir = root / "tests/data/bad_graphs"
    expected = json.loads((bad_dir / "expected.json").read_text())
    for name in SCHEMA_REJECTS:
        rel = (bad_dir / name).relative_to(root).as_posix()
        if name not in expected:
            report(False, rel, "not in expected.json")
            continue
        doc = json.loads((bad_dir / name).read_text())
        errors = list(validator.iter_errors(doc))
        if not errors:
            report(False, rel, "the schema accepts it")
            continue
        # The error must be where `fovea validate` reports the fault, or at the object holding the
        # offending key (additionalProperties and required report the object).
        want = [p.get("pointer", "") for p in expected[name]]
        at = sorted({pointer(e.absolute_path) for e in errors})
        hit = [w for w in want if any(a == w or a == parent(w) for a in at)]
        report(bool(hit), rel,
               f"rejected at {', '.join(a or '/' for a in at)}" if hit
               else f"rejected, but at {', '.join(a or '/' for a in at)} instead of {', '.join(want)}")

    # The other bad graphs are only informative: a schema that learns to catch more is fine.
    for f in sorted(bad_dir.glob("*.json")):
        if f.name in SCHEMA_REJECTS or f.name == "expected.json":
            continue
        rel = f.relative_to(root).as_posix()
        try:
            doc = json.loads(f.read_text())
        except ValueError:
            print(f"info  {rel}: not JSON, nothing for a schema to check")
            continue
        verdict = "rejected" if any(True for _ in validator.iter_errors(doc)) else "accepted"
        print(f"info  {rel}: {verdict} by the schema (fovea validate finds its fault)")

    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
