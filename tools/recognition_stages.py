#!/usr/bin/env python3
"""Which stage of the recognition pipeline loses each object type (docs/table-1.md).

Reads the folder written by
  fovea eval-recognition --graph graphs/behaviours/recognize_trace.json --dump DIR ...
(per run: <name>.truth.jsonl, <name>.blobs.jsonl, <name>.objects.jsonl) and, per object type,
counts the objects in view by the furthest stage one of their frames reached:

  0 no blob   no blob of the object's colour has its centroid in the object's box (blobs cut by
              the image border are already dropped by blob.extract's edge_margin)
  1 model     a blob of its colour is there, but it fails its own model (the features that fail
              are counted: "fill>" = above the bound, "realsize<" = below, ...)
  2 other     a blob fits its own model, but also another one (ambiguous) or the classifier
              did not name it
  3 found     classified with its type and colour at least once

and lists the false classifications with the objects near them. The model check mirrors
classify.objects (operators/classify/model_base.cpp) at the benchmark's tilt; the counts of stage
3 and of false classifications come from the graph's own output.

usage: tools/recognition_stages.py DIR [--models graphs/models/objects.json] [--tilt -0.52]
"""
import argparse
import collections
import glob
import json
import math
import os


def bounds(rows, tilt):
    if tilt <= rows[0]["tilt"]:
        return rows[0]["min"], rows[0]["max"]
    if tilt >= rows[-1]["tilt"]:
        return rows[-1]["min"], rows[-1]["max"]
    for a, b in zip(rows, rows[1:]):
        if a["tilt"] <= tilt <= b["tilt"]:
            f = (tilt - a["tilt"]) / (b["tilt"] - a["tilt"])
            return a["min"] + f * (b["min"] - a["min"]), a["max"] + f * (b["max"] - a["max"])


def feature(blob, name):
    x, y, w, h = blob["bbox"]
    return {"aspect": h / w if w else None, "width": w, "height": h}.get(name, blob.get(name))


def failures(blob, model, tilt):
    out = []
    if blob["color"] not in model["colors"] and "nocolor" not in model["colors"]:
        out.append("color")
    for name, rows in model["features"].items():
        v, (lo, hi) = feature(blob, name), bounds(rows, tilt)
        if v is None:
            out.append(name + ":none")
        elif name == "theta":
            if lo + math.fmod(math.fmod(v - lo, math.pi) + math.pi, math.pi) > hi:
                out.append("theta")
        elif v < lo:
            out.append(name + "<")
        elif v > hi:
            out.append(name + ">")
    return out


def packets(path):
    by_seq = {}
    if os.path.exists(path):
        for line in open(path):
            p = json.loads(line)
            if "value" in p and p.get("source") == "cam":
                by_seq[p["seq"]] = p["value"]
    return by_seq


def inside(truth, point, grow=12):  # the benchmark's rule (tools/eval_recognition.cpp)
    x, y, w, h = truth["box"]
    return x - grow <= point[0] <= x + w + grow and y - grow <= point[1] <= y + h + grow


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir")
    ap.add_argument("--models", default=os.path.join(os.path.dirname(__file__), "..", "graphs", "models", "objects.json"))
    ap.add_argument("--tilt", type=float, default=-0.52)
    a = ap.parse_args()
    models = json.load(open(a.models))["types"]
    stages = collections.defaultdict(collections.Counter)
    failing = collections.defaultdict(collections.Counter)
    false = collections.Counter()
    for truth_file in sorted(glob.glob(os.path.join(a.dir, "*.truth.jsonl"))):
        stem = truth_file[: -len(".truth.jsonl")]
        speed = os.path.basename(stem).split("-")[1]
        blobs, objects = packets(stem + ".blobs.jsonl"), packets(stem + ".objects.jsonl")
        best = {}  # object index -> (stage, type, failing features)
        for line in open(truth_file):
            frame = json.loads(line)
            seq, seen = frame["seq"], frame["objects"]
            for t in seen:
                stage, why = 0, ()
                for b in blobs.get(seq, []):
                    if b["color"] != t["color"] or not inside(t, b["centroid"]):
                        continue
                    f = tuple(failures(b, models[t["type"]], a.tilt)) if t["type"] in models else ("no model",)
                    s = 1 if f else 2
                    if s > stage or (s == stage == 1 and len(f) < len(why)):
                        stage, why = s, f
                if any(o["type"] == t["type"] and o["color"] == t["color"] and inside(t, o["centroid"])
                       for o in objects.get(seq, [])):
                    stage = 3
                k = t["index"]
                if k not in best or stage > best[k][0]:
                    best[k] = (stage, t["type"], why)
            for o in objects.get(seq, []):
                if not any(o["type"] == t["type"] and o["color"] == t["color"] and inside(t, o["centroid"]) for t in seen):
                    near = tuple(t["type"] + "/" + t["color"] for t in seen if inside(t, o["centroid"], 30))
                    false[(speed, o["type"] + "/" + o["color"], near)] += 1
        for stage, type_, why in best.values():
            stages[type_][stage] += 1
            if stage == 1:
                failing[type_][" ".join(why)] += 1
    names = ["no blob", "model", "other", "found"]
    print("objects in view by the furthest stage reached (0 no blob, 1 fails its model, 2 fits but not named, 3 found)")
    for type_ in sorted(stages):
        c = stages[type_]
        print(f"  {type_:9s} " + "  ".join(f"{names[s]} {c[s]}" for s in range(4)))
        for why, n in failing[type_].most_common(4):
            print(f"            fails {why}: {n}")
    print("false classifications (speed, classified as, objects near it): frames")
    for (speed, what, near), n in false.most_common(20):
        print(f"  {speed} {what} near {', '.join(near) or 'nothing'}: {n}")


if __name__ == "__main__":
    main()
