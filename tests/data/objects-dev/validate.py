#!/usr/bin/env python3
"""Validate the dev_objects set: tables.json and cases.jsonl (standard library only).

Usage: python3 validate.py [directory]   (default: the directory of this script)
Exits 1 and lists every problem when something is wrong; prints counts when clean.
"""
import json
import math
import os
import sys
from collections import Counter

TYPES = {"Book", "Cup", "Plate", "Glass", "Bowl", "Pen", "Laptop", "Apple", "Phone", "Vase"}
INTENTS = {"locate", "describe_object", "check", "edit", "region", "correct"}
TAGS = {"type_id", "side", "extreme", "landmark", "between", "ordinal", "plural", "pronoun",
        "ambiguous", "check", "region", "correction", "typo", "casual"}
# forms that must each be covered at least MIN_PER_TAG times
REQUIRED_TAGS = ["type_id", "side", "extreme", "landmark", "between", "ordinal", "plural",
                 "pronoun", "check", "region", "correction"]
MIN_PER_TAG = 10
MIN_ASK = 15
MIN_CASES = 150
MIN_TABLES = 8
EPS = 1e-6
Z_TOL = 0.003

# The demo tables (copied from the briefs: ids and geometry; their relations are not needed here).
DEMO = {
    "S1": {"objects": [
        {"id": "B", "types": {"Book": 1.0}, "position": [-0.15, 0.40, 0.02], "size": [0.15, 0.22, 0.04]},
        {"id": "D", "types": {"Book": 0.8}, "position": [0.15, 0.42, 0.02], "size": [0.15, 0.22, 0.04]}]},
    "S2": {"objects": [
        {"id": "B", "types": {"Book": 0.7}, "position": [-0.30, 0.40, 0.02], "size": [0.15, 0.22, 0.04]},
        {"id": "C", "types": {"Cup": 0.6}, "position": [0.00, 0.38, 0.05], "size": [0.08, 0.08, 0.10]},
        {"id": "D", "types": {"Book": 1.0}, "position": [0.30, 0.42, 0.02], "size": [0.15, 0.22, 0.04]}]},
    "S3": {"objects": [
        {"id": "B", "types": {"Book": 0.8}, "position": [-0.30, 0.40, 0.02], "size": [0.15, 0.22, 0.04]},
        {"id": "D", "types": {"Book": 1.0}, "position": [0.00, 0.45, 0.02], "size": [0.15, 0.22, 0.04]},
        {"id": "C", "types": {"Cup": 0.7}, "position": [0.30, 0.35, 0.05], "size": [0.08, 0.08, 0.10]}]},
}

errors = []


def err(msg):
    errors.append(msg)


def is_num(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def box(o):
    (x, y, z), (dx, dy, dz) = o["position"], o["size"]
    return [(x - dx / 2, x + dx / 2), (y - dy / 2, y + dy / 2), (z - dz / 2, z + dz / 2)]


def check_table(tid, frame):
    where = "tables.json %s" % tid
    if not isinstance(frame, dict):
        err("%s: frame must be an object" % where)
        return False
    if "relations" in frame:
        err("%s: must not have a 'relations' key" % where)
    extra = set(frame) - {"objects"}
    if extra:
        err("%s: unexpected keys %s" % (where, sorted(extra)))
    objs = frame.get("objects")
    if not isinstance(objs, list) or not 2 <= len(objs) <= 7:
        err("%s: 'objects' must be a list of 2-7 objects" % where)
        return False
    ids = set()
    ok = True
    for o in objs:
        if not isinstance(o, dict):
            err("%s: object is not a JSON object" % where)
            ok = False
            continue
        oid = o.get("id")
        w = "%s object %r" % (where, oid)
        if set(o) - {"id", "types", "position", "size"}:
            err("%s: unexpected keys %s" % (w, sorted(set(o) - {"id", "types", "position", "size"})))
        if not isinstance(oid, str) or not oid:
            err("%s: id must be a non-empty string" % w)
            ok = False
        elif oid in ids:
            err("%s: duplicate id" % w)
        ids.add(oid)
        t = o.get("types")
        if not isinstance(t, dict) or not t:
            err("%s: types must be a non-empty object" % w)
        else:
            for k, v in t.items():
                if k not in TYPES:
                    err("%s: type %r not in %s" % (w, k, sorted(TYPES)))
                if not is_num(v) or not 0 <= v <= 1:
                    err("%s: degree of %r must be a number in [0, 1]" % (w, k))
        for key in ("position", "size"):
            v = o.get(key)
            if not (isinstance(v, list) and len(v) == 3 and all(is_num(a) for a in v)):
                err("%s: %s must be three finite numbers (size is required in these tables)" % (w, key))
                ok = False
        if not ok:
            continue
        x, y, z = o["position"]
        dx, dy, dz = o["size"]
        if min(dx, dy, dz) <= 0:
            err("%s: sizes must be positive" % w)
        if not -0.6 <= x <= 0.6:
            err("%s: x=%.3f outside -0.6..0.6" % (w, x))
        if not 0.2 <= y <= 0.9:
            err("%s: y=%.3f outside 0.2..0.9" % (w, y))
        if max(dx, dy) > 0.5 or dz > 0.5:
            err("%s: implausible size %s" % (w, o["size"]))
    if not ok:
        return False
    # support: each object rests on the table (z = half height) or on top of another object
    for o in objs:
        bottom = o["position"][2] - o["size"][2] / 2
        if abs(bottom) <= Z_TOL:
            continue
        x, y = o["position"][0], o["position"][1]
        supported = False
        for p in objs:
            if p is o:
                continue
            (x0, x1), (y0, y1), (_, ztop) = box(p)
            if x0 <= x <= x1 and y0 <= y <= y1 and abs(ztop - bottom) <= Z_TOL:
                supported = True
        if not supported:
            err("%s object %r: z=%.3f is neither half its height nor resting on another object"
                % (where, o["id"], o["position"][2]))
    # no overlaps (touching is allowed)
    for i in range(len(objs)):
        for j in range(i + 1, len(objs)):
            a, b = box(objs[i]), box(objs[j])
            if all(a[k][0] < b[k][1] - EPS and b[k][0] < a[k][1] - EPS for k in range(3)):
                err("%s: objects %r and %r overlap" % (where, objs[i]["id"], objs[j]["id"]))
    return True


def check_ids(where, ids, table_ids, minimum):
    if not isinstance(ids, list) or len(ids) < minimum:
        err("%s: expected a list of at least %d ids" % (where, minimum))
        return
    if len(set(ids)) != len(ids):
        err("%s: repeated id in %s" % (where, ids))
    for i in ids:
        if i not in table_ids:
            err("%s: id %r not in the table (has %s)" % (where, i, sorted(table_ids)))


def main():
    base = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    try:
        with open(os.path.join(base, "tables.json"), encoding="utf-8") as f:
            own = json.load(f)
    except (OSError, ValueError) as e:
        print("ERROR tables.json: %s" % e)
        return 1
    if not isinstance(own, dict):
        print("ERROR tables.json: top level must be an object {\"D1\": frame, ...}")
        return 1
    if len(own) < MIN_TABLES:
        err("tables.json: %d tables, need at least %d" % (len(own), MIN_TABLES))
    tables = {}
    for tid, frame in own.items():
        if not tid.startswith("D"):
            err("tables.json: table id %r must start with D" % tid)
        if check_table(tid, frame):
            tables[tid] = {o["id"] for o in frame["objects"]}
    for tid, frame in DEMO.items():
        tables[tid] = {o["id"] for o in frame["objects"]}

    tag_count, intent_count, table_count = Counter(), Counter(), Counter()
    n_ask = n = 0
    seen = set()
    with open(os.path.join(base, "cases.jsonl"), encoding="utf-8") as f:
        lines = f.read().split("\n")
    for ln, line in enumerate(lines, 1):
        if not line.strip():
            continue
        where = "cases.jsonl line %d" % ln
        try:
            c = json.loads(line)
        except ValueError as e:
            err("%s: bad JSON (%s)" % (where, e))
            continue
        if not isinstance(c, dict):
            err("%s: not an object" % where)
            continue
        n += 1
        missing = {"table", "text", "intent", "expect", "tags"} - set(c)
        if missing:
            err("%s: missing keys %s" % (where, sorted(missing)))
            continue
        extra = set(c) - {"table", "before", "text", "intent", "expect", "tags"}
        if extra:
            err("%s: unexpected keys %s" % (where, sorted(extra)))
        tid, text, intent, exp, tags = c["table"], c["text"], c["intent"], c["expect"], c["tags"]
        before = c.get("before", [])
        if tid not in tables:
            err("%s: unknown table %r" % (where, tid))
            continue
        ids = tables[tid]
        table_count[tid] += 1
        if not isinstance(text, str) or not text.strip():
            err("%s: text must be a non-empty string" % where)
            continue
        if not (isinstance(before, list) and all(isinstance(b, str) and b.strip() for b in before)):
            err("%s: before must be a list of non-empty strings" % where)
            before = []
        key = (tid, tuple(before), text.strip().lower())
        if key in seen:
            err("%s: duplicate case %r" % (where, text))
        seen.add(key)
        if intent not in INTENTS:
            err("%s: intent %r not in %s" % (where, intent, sorted(INTENTS)))
        intent_count[intent] += 1
        if not isinstance(tags, list) or not all(isinstance(t, str) for t in tags):
            err("%s: tags must be a list of strings" % where)
            tags = []
        for t in tags:
            if t not in TAGS:
                err("%s: unknown tag %r" % (where, t))
        if len(set(tags)) != len(tags):
            err("%s: repeated tag" % where)
        tag_count.update(set(tags))
        if not isinstance(exp, dict) or not exp:
            err("%s: expect must be a non-empty object" % where)
            continue
        if intent == "correct":
            forms = [k for k in ("scenes", "asks", "degree_given") if k in exp]
            if len(forms) != 1 or set(exp) != set(forms):
                err("%s: correct expects exactly one of scenes / asks / degree_given" % where)
            elif forms[0] == "scenes":
                s = exp["scenes"]
                if not (isinstance(s, list) and s and all(isinstance(a, str) and a.strip() for a in s)):
                    err("%s: scenes must be a non-empty list of strings" % where)
            elif exp[forms[0]] is not True:
                err("%s: %s must be true" % (where, forms[0]))
            if not before:
                err("%s: a correction needs the earlier utterance in before" % where)
            if "correction" not in tags:
                err("%s: intent correct needs tag correction" % where)
            continue
        if "correction" in tags:
            err("%s: tag correction only with intent correct" % where)
        if "ask" in exp:
            if exp.get("ask") is not True or set(exp) != {"ask", "among"}:
                err("%s: an ask case is {\"ask\": true, \"among\": [ids]}" % where)
            check_ids(where + " among", exp.get("among"), ids, 2)
            n_ask += 1
            if "ambiguous" not in tags:
                err("%s: ask case needs tag ambiguous" % where)
        elif "objects" in exp:
            allowed = {"objects", "answer"} if intent == "check" else {"objects"}
            if set(exp) - allowed:
                err("%s: unexpected expect keys %s" % (where, sorted(set(exp) - allowed)))
            objs = exp["objects"]
            empty_ok = intent == "region" or (intent == "check" and exp.get("answer") == "no")
            check_ids(where + " objects", objs, ids, 0 if empty_ok else 1)
            if intent == "check" and exp.get("answer") not in ("yes", "no"):
                err("%s: a check needs answer yes or no" % where)
            if "ambiguous" in tags:
                err("%s: tag ambiguous only on ask cases" % where)
        else:
            err("%s: expect needs objects or ask/among" % where)
        if (intent == "check") != ("check" in tags):
            err("%s: tag check and intent check must go together" % where)
        if (intent == "region") != ("region" in tags):
            err("%s: tag region and intent region must go together" % where)

    if n < MIN_CASES:
        err("cases.jsonl: %d cases, need at least %d" % (n, MIN_CASES))
    if n_ask < MIN_ASK:
        err("cases.jsonl: %d ask cases, need at least %d" % (n_ask, MIN_ASK))
    for t in REQUIRED_TAGS:
        if tag_count[t] < MIN_PER_TAG:
            err("cases.jsonl: tag %s used %d times, need at least %d" % (t, tag_count[t], MIN_PER_TAG))
    if tag_count["ambiguous"] < MIN_ASK:
        err("cases.jsonl: tag ambiguous used %d times, need at least %d" % (tag_count["ambiguous"], MIN_ASK))

    print("tables: %d own (%s) + %d demo" % (len(own), ", ".join(own), len(DEMO)))
    print("cases: %d   ask cases: %d" % (n, n_ask))
    print("per intent: " + ", ".join("%s %d" % kv for kv in sorted(intent_count.items())))
    print("per tag:    " + ", ".join("%s %d" % (t, tag_count[t]) for t in sorted(TAGS)))
    print("per table:  " + ", ".join("%s %d" % kv for kv in sorted(table_count.items())))
    if errors:
        for e in errors:
            print("ERROR " + e)
        print("%d error(s)" % len(errors))
        return 1
    print("OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
