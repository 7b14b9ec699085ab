#!/usr/bin/env python3
"""Validate the held-out object-naming set (tables.json + cases.jsonl).

Standard library only.  Run from anywhere:  python3 validate.py
Exits 0 when everything is clean, 1 on any error (all errors are listed).
"""
import json
import math
import os
import sys
from collections import Counter

HERE = os.path.dirname(os.path.abspath(__file__))

# The three demo tables (objects copied from the briefs; relations are not needed here).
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

TYPES = {"Book", "Cup", "Plate", "Glass", "Bowl", "Pen", "Laptop", "Apple"}
INTENTS = {"locate", "describe_object", "check", "edit", "region", "correct"}
FORM_TAGS = {"type_id", "side", "extreme", "landmark", "between", "ordinal", "plural",
             "pronoun", "ambiguous", "check", "region", "correction"}
EXTRA_TAGS = {"typo", "casual", "type"}
MINIMUM = {"type_id": 8, "side": 8, "extreme": 8, "landmark": 8, "between": 8, "ordinal": 8,
           "plural": 8, "pronoun": 8, "ambiguous": 12, "check": 8, "region": 8, "correction": 12}
MIN_CASES = 130
MIN_TABLES = 8
CASE_KEYS = {"table", "before", "text", "intent", "expect", "tags"}
REQUIRED_KEYS = {"table", "text", "intent", "expect", "tags"}

errors = []


def err(where, msg):
    errors.append("%s: %s" % (where, msg))


def is_num(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def check_frame(name, frame, own):
    where = "tables.json %s" % name if own else "demo %s" % name
    if not isinstance(frame, dict):
        err(where, "frame must be an object")
        return set()
    if own and "relations" in frame:
        err(where, "own tables must not have a 'relations' key")
    extra = set(frame) - {"objects", "relations"}
    if extra:
        err(where, "unknown keys %s" % sorted(extra))
    objs = frame.get("objects")
    if not isinstance(objs, list):
        err(where, "'objects' must be a list")
        return set()
    if own and not (2 <= len(objs) <= 7):
        err(where, "needs 2-7 objects, has %d" % len(objs))
    ids = set()
    boxes = []
    for i, o in enumerate(objs):
        w = "%s object %d" % (where, i)
        if not isinstance(o, dict):
            err(w, "must be an object")
            continue
        if set(o) - {"id", "types", "position", "size"}:
            err(w, "unknown keys %s" % sorted(set(o) - {"id", "types", "position", "size"}))
        oid = o.get("id")
        if not isinstance(oid, str) or not oid:
            err(w, "'id' must be a non-empty string")
            continue
        if oid in ids:
            err(w, "duplicate id %r" % oid)
        ids.add(oid)
        w = "%s object %s" % (where, oid)
        types = o.get("types")
        if not isinstance(types, dict) or not types:
            err(w, "'types' must be a non-empty object")
        else:
            for t, d in types.items():
                if t not in TYPES:
                    err(w, "type %r not in %s" % (t, sorted(TYPES)))
                if not is_num(d) or not (0.0 <= d <= 1.0):
                    err(w, "type degree %r must be a number in [0, 1]" % (d,))
        pos, size = o.get("position"), o.get("size")
        if not (isinstance(pos, list) and len(pos) == 3 and all(is_num(v) for v in pos)):
            err(w, "'position' must be 3 finite numbers")
            continue
        if own and not (isinstance(size, list) and len(size) == 3 and all(is_num(v) and v > 0 for v in size)):
            err(w, "'size' must be 3 positive numbers")
            continue
        if own:
            x, y, z = pos
            if not (-0.6 <= x <= 0.6):
                err(w, "x=%.3f outside [-0.6, 0.6]" % x)
            if not (0.2 <= y <= 0.9):
                err(w, "y=%.3f outside [0.2, 0.9]" % y)
            if z <= 0:
                err(w, "z=%.3f must be above the table" % z)
        boxes.append((oid, pos, size))
    # no two objects may overlap (touching is fine); z must be half height on the table,
    # or stacked exactly on the object below.
    eps = 1e-6
    for a in range(len(boxes)):
        ida, pa, sa = boxes[a]
        for b in range(a + 1, len(boxes)):
            idb, pb, sb = boxes[b]
            if all(abs(pa[k] - pb[k]) < (sa[k] + sb[k]) / 2 - eps for k in range(3)):
                err(where, "objects %s and %s overlap" % (ida, idb))
    if own:
        for oid, p, s in boxes:
            bottom = p[2] - s[2] / 2
            if abs(bottom) < 1e-6:
                continue
            supported = False
            for oid2, p2, s2 in boxes:
                if oid2 == oid:
                    continue
                top2 = p2[2] + s2[2] / 2
                footprint = all(abs(p[k] - p2[k]) < (s[k] + s2[k]) / 2 for k in range(2))
                if footprint and abs(top2 - bottom) < 1e-6:
                    supported = True
            if not supported:
                err("%s object %s" % (where, oid),
                    "z=%.3f is neither half its height nor resting on another object" % p[2])
    return ids


def load_tables():
    path = os.path.join(HERE, "tables.json")
    try:
        with open(path) as f:
            own = json.load(f)
    except (OSError, ValueError) as e:
        err("tables.json", "cannot read: %s" % e)
        return {}, {}
    if not isinstance(own, dict):
        err("tables.json", "must be an object of frames")
        return {}, {}
    if len(own) < MIN_TABLES:
        err("tables.json", "needs at least %d tables, has %d" % (MIN_TABLES, len(own)))
    frames, ids = {}, {}
    for name, frame in DEMO.items():
        ids[name] = check_frame(name, frame, own=False)
        frames[name] = frame
    for name, frame in own.items():
        if name in DEMO:
            err("tables.json", "table name %s clashes with a demo table" % name)
            continue
        ids[name] = check_frame(name, frame, own=True)
        frames[name] = frame
    return frames, ids


def check_ids(where, lst, table_ids, allow_empty=False):
    if not isinstance(lst, list) or not all(isinstance(v, str) for v in lst):
        err(where, "must be a list of id strings")
        return
    if not lst and not allow_empty:
        err(where, "must not be empty")
    if len(set(lst)) != len(lst):
        err(where, "duplicate ids %s" % lst)
    for v in lst:
        if v not in table_ids:
            err(where, "id %r does not exist in the table (has %s)" % (v, sorted(table_ids)))


def xpos(frames, table, oid):
    for o in frames[table]["objects"]:
        if o["id"] == oid:
            return o["position"]
    return None


def main():
    frames, ids = load_tables()
    path = os.path.join(HERE, "cases.jsonl")
    try:
        with open(path) as f:
            raw = f.read().split("\n")
    except OSError as e:
        err("cases.jsonl", "cannot read: %s" % e)
        raw = []
    if raw and raw[-1] == "":
        raw = raw[:-1]
    tag_count, intent_count, table_count = Counter(), Counter(), Counter()
    seen = set()
    n = 0
    for ln, line in enumerate(raw, 1):
        where = "cases.jsonl line %d" % ln
        if not line.strip():
            err(where, "blank line")
            continue
        try:
            c = json.loads(line)
        except ValueError as e:
            err(where, "bad JSON: %s" % e)
            continue
        n += 1
        if not isinstance(c, dict):
            err(where, "must be a JSON object")
            continue
        missing = REQUIRED_KEYS - set(c)
        if missing:
            err(where, "missing keys %s" % sorted(missing))
            continue
        if set(c) - CASE_KEYS:
            err(where, "unknown keys %s" % sorted(set(c) - CASE_KEYS))
        table, text, intent, expect, tags = c["table"], c["text"], c["intent"], c["expect"], c["tags"]
        before = c.get("before", [])
        if not isinstance(text, str) or not text.strip():
            err(where, "'text' must be a non-empty string")
            continue
        if not isinstance(before, list) or not all(isinstance(b, str) and b.strip() for b in before):
            err(where, "'before' must be a list of non-empty strings")
        key = (table, tuple(before) if isinstance(before, list) else (), text.strip().lower())
        if key in seen:
            err(where, "duplicate case (same table, before and text)")
        seen.add(key)
        if table not in ids:
            err(where, "unknown table %r" % (table,))
            continue
        table_count[table] += 1
        if intent not in INTENTS:
            err(where, "intent %r not in %s" % (intent, sorted(INTENTS)))
        intent_count[intent] += 1
        if not isinstance(tags, list) or not tags or not all(isinstance(t, str) for t in tags):
            err(where, "'tags' must be a non-empty list of strings")
            tags = []
        for t in tags:
            if t not in FORM_TAGS | EXTRA_TAGS:
                err(where, "unknown tag %r" % t)
        if len(set(tags)) != len(tags):
            err(where, "duplicate tags")
        for t in set(tags):
            tag_count[t] += 1
        if not isinstance(expect, dict):
            err(where, "'expect' must be an object")
            continue
        tid = ids[table]
        ew = where + " expect"
        if intent == "correct":
            if "correction" not in tags:
                err(where, "intent correct needs tag 'correction'")
            forms = [k for k in ("scenes", "asks", "degree_given") if k in expect]
            if len(forms) != 1 or set(expect) != set(forms):
                err(ew, "correct needs exactly one of scenes / asks / degree_given")
            elif forms[0] == "scenes":
                s = expect["scenes"]
                if not isinstance(s, list) or not s or not all(isinstance(v, str) and v.strip() for v in s):
                    err(ew, "'scenes' must be a non-empty list of names")
                elif not before:
                    err(where, "a scene-name correction needs the teaching turn in 'before'")
            else:
                if expect[forms[0]] is not True:
                    err(ew, "%s must be true" % forms[0])
                if not before:
                    err(where, "needs the earlier turns in 'before'")
            continue
        if "correction" in tags:
            err(where, "tag 'correction' only with intent correct")
        if "ask" in expect:
            if "ambiguous" not in tags:
                err(where, "expect.ask needs tag 'ambiguous'")
            if expect.get("ask") is not True:
                err(ew, "'ask' must be true")
            if set(expect) - {"ask", "among"}:
                err(ew, "ask cases have only 'ask' and 'among'")
            check_ids(ew + ".among", expect.get("among"), tid)
            if isinstance(expect.get("among"), list) and len(expect["among"]) < 2:
                err(ew, "'among' needs at least 2 candidates")
            if intent == "check":
                err(where, "keep ambiguous cases out of check (no single answer)")
            continue
        if "ambiguous" in tags:
            err(where, "tag 'ambiguous' needs expect.ask")
        if "objects" not in expect:
            err(ew, "needs 'objects'")
            continue
        allowed = {"objects", "answer"} if intent == "check" else {"objects"}
        if set(expect) - allowed:
            err(ew, "unexpected keys %s" % sorted(set(expect) - allowed))
        check_ids(ew + ".objects", expect["objects"], tid, allow_empty=(intent == "region"))
        if intent == "check":
            if expect.get("answer") not in ("yes", "no"):
                err(ew, "check needs answer 'yes' or 'no'")
            if "check" not in tags:
                err(where, "intent check needs tag 'check'")
        elif "check" in tags:
            err(where, "tag 'check' only with intent check")
        if intent == "region":
            if "region" not in tags:
                err(where, "intent region needs tag 'region'")
            # sanity cross-check of hand-written answers: left/right regions
            low = text.lower()
            side = None
            if "left" in low:
                side = -1
            elif "right" in low or "rigth" in low:
                side = 1
            if side is not None and isinstance(expect["objects"], list):
                for oid in expect["objects"]:
                    p = xpos(frames, table, oid)
                    if p is not None and p[0] * side < 0.1:
                        err(ew, "%s (x=%.2f) is not clearly on that side" % (oid, p[0]))
        elif "region" in tags:
            err(where, "tag 'region' only with intent region")
        if "plural" in tags and intent != "check" and isinstance(expect["objects"], list) \
                and len(expect["objects"]) < 2:
            err(where, "tag 'plural' but fewer than 2 objects expected")
    if n < MIN_CASES:
        err("cases.jsonl", "needs at least %d cases, has %d" % (MIN_CASES, n))
    for t, m in MINIMUM.items():
        if tag_count[t] < m:
            err("cases.jsonl", "tag %r used %d times, needs %d" % (t, tag_count[t], m))
    for i in INTENTS:
        if intent_count[i] == 0:
            err("cases.jsonl", "no case with intent %r" % i)
    for t in ids:
        if table_count[t] == 0:
            err("cases.jsonl", "table %s is never used" % t)

    print("cases: %d   tables: %d (own %d)" % (n, len(ids), len(ids) - len(DEMO)))
    print("intents: " + ", ".join("%s %d" % kv for kv in sorted(intent_count.items())))
    print("tags: " + ", ".join("%s %d" % kv for kv in sorted(tag_count.items())))
    print("per table: " + ", ".join("%s %d" % kv for kv in sorted(table_count.items())))
    if errors:
        print("\n%d error(s):" % len(errors), file=sys.stderr)
        for e in errors:
            print("  " + e, file=sys.stderr)
        return 1
    print("OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
