#!/usr/bin/env python3
"""Where a model bound of graphs/models/objects.json lies against the classifications of tuning runs,
and what moving it costs (docs/object-models.md, docs/table-1.md).

Reads folders written by
  fovea eval-recognition --seed 2 ... --dump DIR
(per run: <name>.truth.jsonl and <name>.objects.jsonl; any recognition graph will do, the features
come from the classified objects). A classification is right when an object of its type and colour
in view has the classified centroid inside its box + 12 px (as eval-recognition counts).

  quantiles TYPE DIR...      per feature, the quantiles of the right classifications of TYPE and
                             the range of the false ones
  cost TYPE FEATURE LO HI DIR...
                             what bounding FEATURE of TYPE to [LO, HI] removes: false frames, right
                             frames, and the objects no longer named in any frame of their run.
                             Only removal is seen: a blob that then fits another model, or a cut
                             part the classifier then reads, needs a run with the changed base.
  loosen TYPE FEATURE LO HI DIR... [--tilt -0.52]
                             what widening a bound of TYPE to take FEATURE in [LO, HI) admits: the
                             blobs of TYPE's colours that fail TYPE by that feature alone, with it
                             in [LO, HI): right and false frames, the objects then named that no
                             classification named, and the false frames per run. Needs the blobs
                             (dumps of graphs/behaviours/recognize_trace.json). An estimate too: a
                             whole blob then named keeps the classifier from reading its cut parts.
"""
import argparse
import glob
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from recognition_stages import failures, feature as value, inside, packets  # noqa: E402  (the same dump rules)

FEATURES = ("size", "realsize", "eccentricity", "fill", "notch", "solidity", "side_cover", "aspect")


def runs(dirs):
    """Per run: (its dump's path without the suffix, {seq: truth objects in view}, [(seq, classified object)])."""
    for d in dirs:
        for tf in sorted(glob.glob(os.path.join(d, "*.truth.jsonl"))):
            stem = tf[: -len(".truth.jsonl")]
            truth = {}
            with open(tf) as f:
                for line in f:
                    frame = json.loads(line)
                    truth[frame["seq"]] = [t for t in frame["objects"] if t["visible"] >= 4]
            named = [(seq, o) for seq, objs in sorted(packets(stem + ".objects.jsonl").items()) for o in objs]
            yield stem, truth, named


def matches(obj, seen):
    return [t["index"] for t in seen if t["type"] == obj["type"] and t["color"] == obj["color"] and inside(t, obj["centroid"])]


def quantiles(args):
    right, false = {f: [] for f in FEATURES}, {f: [] for f in FEATURES}
    for _, truth, named in runs(args.dirs):
        for seq, o in named:
            if o["type"] != args.type:
                continue
            into = right if matches(o, truth.get(seq, [])) else false
            for f in FEATURES:
                v = value(o, f)
                if v is not None:
                    into[f].append(v)

    def q(v, p):
        return v[min(len(v) - 1, int(p * len(v)))]

    for f in FEATURES:
        r = sorted(right[f])
        if not r:
            continue
        line = f"{f:12s} right n={len(r)} min {r[0]:.3f} 0.1% {q(r, .001):.3f} 1% {q(r, .01):.3f} " \
               f"50% {q(r, .5):.3f} 99% {q(r, .99):.3f} 99.9% {q(r, .999):.3f} max {r[-1]:.3f}"
        if false[f]:
            line += f" | false n={len(false[f])} {min(false[f]):.3f}..{max(false[f]):.3f}"
        print(line)


def cost(args):
    false_removed = right_removed = 0
    lost = []
    for stem, truth, named in runs(args.dirs):
        before, after = set(), set()
        for seq, o in named:
            v = value(o, args.feature) if o["type"] == args.type else None
            keep = o["type"] != args.type or (v is not None and args.lo <= v <= args.hi)
            hits = matches(o, truth.get(seq, []))
            if hits:
                before.update(hits)
                if keep:
                    after.update(hits)
                else:
                    right_removed += 1
            elif not keep:
                false_removed += 1
        lost.extend(f"{os.path.basename(stem)}#{i}" for i in sorted(before - after))
    print(f"{args.type} {args.feature} in [{args.lo}, {args.hi}]: false frames removed {false_removed}, "
          f"right frames removed {right_removed}, objects lost {len(lost)}" + (": " + " ".join(lost) if lost else ""))


def loosen(args):
    model = json.load(open(args.models))["types"][args.type]
    right = false = 0
    gained, false_runs = [], {}
    for stem, truth, named in runs(args.dirs):
        name = os.path.basename(stem)
        blobs = packets(stem + ".blobs.jsonl")
        if not blobs:
            sys.exit(f"{stem}.blobs.jsonl: no blobs (dump graphs/behaviours/recognize_trace.json)")
        before = {i for seq, o in named for i in matches(o, truth.get(seq, []))}
        after = set()
        for seq, bs in sorted(blobs.items()):
            for b in bs:
                f = failures(b, model, args.tilt)
                v = value(b, args.feature)
                if f not in ([args.feature + "<"], [args.feature + ">"]) or v is None or not args.lo <= v < args.hi:
                    continue
                hits = matches(dict(b, type=args.type), truth.get(seq, []))
                if hits:
                    right += 1
                    after.update(hits)
                else:
                    false += 1
                    false_runs[name] = false_runs.get(name, 0) + 1
        gained.extend(f"{name}#{i}" for i in sorted(after - before))
    print(f"{args.type} {args.feature} in [{args.lo}, {args.hi}) admits: right frames {right}, false frames {false}, "
          f"objects gained {len(gained)}" + (": " + " ".join(gained) if gained else ""))
    for name, n in sorted(false_runs.items()):
        print(f"  false: {name} {n} frames")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="command", required=True)
    a = sub.add_parser("quantiles", help="feature quantiles of a type's right and false classifications")
    a.add_argument("type")
    a.add_argument("dirs", nargs="+", metavar="DIR")
    a.set_defaults(run=quantiles)
    def bound_parser(name, help_, run):  # TYPE FEATURE LO HI DIR...
        p = sub.add_parser(name, help=help_)
        p.add_argument("type")
        p.add_argument("feature", choices=FEATURES)
        p.add_argument("lo", type=float)
        p.add_argument("hi", type=float)
        p.add_argument("dirs", nargs="+", metavar="DIR")
        p.set_defaults(run=run)
        return p

    bound_parser("cost", "what a tighter bound removes", cost)
    c = bound_parser("loosen", "what a wider bound admits (needs the trace graph's blobs)", loosen)
    c.add_argument("--tilt", type=float, default=-0.52, help="the benchmark's tilt (rad)")
    c.add_argument("--models", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "graphs",
                                                    "models", "objects.json"))
    args = ap.parse_args()
    for d in args.dirs:
        if not os.path.isdir(d):
            ap.error(f"{d}: not a folder (write one with fovea eval-recognition --dump)")
    args.run(args)


if __name__ == "__main__":
    main()
