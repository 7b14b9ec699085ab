#!/usr/bin/env python3
"""Validate tables.json and cases.jsonl (standard library only).

Prints counts per intent / tag / table and "OK", or lists every error and exits 1.
"""
import json
import os
import re
import sys
from collections import Counter

HERE = os.path.dirname(os.path.abspath(__file__))

# The three demo tables, copied from the brief (with their given relations).
DEMO = {
    "S1": {"objects": [
        {"id": "B", "types": {"Book": 1.0}, "position": [-0.15, 0.40, 0.02], "size": [0.15, 0.22, 0.04]},
        {"id": "D", "types": {"Book": 0.8}, "position": [0.15, 0.42, 0.02], "size": [0.15, 0.22, 0.04]}],
        "relations": [{"relation": "right_of", "reference": "B", "target": "D", "degree": 0.9}]},
    "S2": {"objects": [
        {"id": "B", "types": {"Book": 0.7}, "position": [-0.30, 0.40, 0.02], "size": [0.15, 0.22, 0.04]},
        {"id": "C", "types": {"Cup": 0.6}, "position": [0.00, 0.38, 0.05], "size": [0.08, 0.08, 0.10]},
        {"id": "D", "types": {"Book": 1.0}, "position": [0.30, 0.42, 0.02], "size": [0.15, 0.22, 0.04]}],
        "relations": [{"relation": "right_of", "reference": "B", "target": "C", "degree": 0.5},
                      {"relation": "right_of", "reference": "C", "target": "D", "degree": 0.9},
                      {"relation": "right_of", "reference": "B", "target": "D", "degree": 0.3}]},
    "S3": {"objects": [
        {"id": "B", "types": {"Book": 0.8}, "position": [-0.30, 0.40, 0.02], "size": [0.15, 0.22, 0.04]},
        {"id": "D", "types": {"Book": 1.0}, "position": [0.00, 0.45, 0.02], "size": [0.15, 0.22, 0.04]},
        {"id": "C", "types": {"Cup": 0.7}, "position": [0.30, 0.35, 0.05], "size": [0.08, 0.08, 0.10]}],
        "relations": [{"relation": "right_of", "reference": "B", "target": "D", "degree": 1.0},
                      {"relation": "right_of", "reference": "B", "target": "C", "degree": 0.2},
                      {"relation": "right_of", "reference": "D", "target": "C", "degree": 0.5}]},
}

TYPES = {"Book", "Cup", "Glass", "Plate", "Bowl", "Laptop", "Pen", "Apple", "Phone", "Vase"}
INTENTS = {"locate", "describe_object", "edit", "check", "region", "correct"}
INTENT_MIN = {"edit": 45, "describe_object": 40, "locate": 35, "check": 30, "region": 20, "correct": 15}
TAGS = ["side", "extreme", "type_id", "landmark", "between", "ordinal", "plural", "pronoun",
        "region", "check", "correction", "ambiguous", "casual", "typo", "speech", "nonnative",
        "long", "terse"]
TAG_MIN = {t: 10 for t in TAGS}
TAG_MIN["ambiguous"] = 12
TAG_MIN["correction"] = 12
MIN_CASES = 200
EPS = 1e-6

errors = []


def err(msg):
    errors.append(msg)


def num(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and v == v and abs(v) != float("inf")


def check_table(name, frame, own):
    where = f"table {name}"
    if not isinstance(frame, dict) or "objects" not in frame:
        err(f"{where}: not an object with 'objects'")
        return set()
    if own and "relations" in frame:
        err(f"{where}: own tables must not carry 'relations'")
    extra = set(frame) - {"objects", "relations"}
    if extra:
        err(f"{where}: unexpected keys {sorted(extra)}")
    objs = frame["objects"]
    if not isinstance(objs, list) or not (2 <= len(objs) <= 7):
        err(f"{where}: needs 2-7 objects, has {len(objs) if isinstance(objs, list) else '?'}")
        return set()
    ids = []
    boxes = []
    for o in objs:
        oid = o.get("id")
        w = f"{where} object {oid}"
        if set(o) != {"id", "types", "position", "size"}:
            err(f"{w}: keys must be id, types, position, size; got {sorted(o)}")
        if not isinstance(oid, str) or not oid:
            err(f"{where}: bad id {oid!r}")
            continue
        if oid in ids:
            err(f"{where}: duplicate id {oid}")
        ids.append(oid)
        ty = o.get("types")
        if not isinstance(ty, dict) or not ty:
            err(f"{w}: types must be a non-empty object")
        else:
            for k, v in ty.items():
                if k not in TYPES:
                    err(f"{w}: unknown type {k}")
                if not num(v) or not (0 <= v <= 1):
                    err(f"{w}: degree of {k} not in [0,1]: {v}")
        pos, size = o.get("position"), o.get("size")
        if not (isinstance(pos, list) and len(pos) == 3 and all(num(v) for v in pos)):
            err(f"{w}: position must be 3 numbers")
            continue
        if not (isinstance(size, list) and len(size) == 3 and all(num(v) and v > 0 for v in size)):
            err(f"{w}: size must be 3 positive numbers")
            continue
        x, y, z = pos
        if not (-0.6 - EPS <= x <= 0.6 + EPS):
            err(f"{w}: x={x} outside [-0.6, 0.6]")
        if not (0.2 - EPS <= y <= 0.9 + EPS):
            err(f"{w}: y={y} outside [0.2, 0.9]")
        if own:
            if not (0.005 <= size[0] <= 0.5 and 0.005 <= size[1] <= 0.5 and 0.005 <= size[2] <= 0.4):
                err(f"{w}: unrealistic size {size}")
        lo = [pos[i] - size[i] / 2 for i in range(3)]
        hi = [pos[i] + size[i] / 2 for i in range(3)]
        boxes.append((oid, lo, hi))
    # no two boxes overlap (touching is fine)
    for i in range(len(boxes)):
        for j in range(i + 1, len(boxes)):
            a, b = boxes[i], boxes[j]
            if all(min(a[2][k], b[2][k]) - max(a[1][k], b[1][k]) > EPS for k in range(3)):
                err(f"{where}: boxes {a[0]} and {b[0]} overlap")
    # z rule: resting on the table (bottom at 0) or exactly on top of an object below
    for oid, lo, hi in boxes:
        if abs(lo[2]) <= EPS:
            continue
        support = [b for b in boxes if b[0] != oid and abs(b[2][2] - lo[2]) <= EPS
                   and all(min(hi[k], b[2][k]) - max(lo[k], b[1][k]) > EPS for k in range(2))]
        if not support:
            err(f"{where} object {oid}: z={lo[2] + (hi[2] - lo[2]) / 2:.4f} is neither half its height "
                f"nor resting on an object below")
    return set(ids)


def main():
    try:
        own = json.load(open(os.path.join(HERE, "tables.json")))
    except Exception as e:  # noqa: BLE001
        print(f"tables.json: cannot read: {e}")
        sys.exit(1)
    if not (10 <= len(own) <= 12):
        err(f"tables.json: needs 10-12 tables, has {len(own)}")
    table_ids = {}
    for name, frame in DEMO.items():
        table_ids[name] = check_table(name, frame, own=False)
    for name, frame in own.items():
        if not re.fullmatch(r"U\d+", name):
            err(f"tables.json: table name {name!r} should be U<n>")
        if name in DEMO:
            err(f"tables.json: {name} clashes with a demo table")
        table_ids[name] = check_table(name, frame, own=True)

    intents, tags, per_table = Counter(), Counter(), Counter()
    texts = Counter()
    n = 0
    with open(os.path.join(HERE, "cases.jsonl"), encoding="utf-8") as f:
        for ln, line in enumerate(f, 1):
            if not line.strip():
                continue
            w = f"cases.jsonl line {ln}"
            try:
                c = json.loads(line)
            except json.JSONDecodeError as e:
                err(f"{w}: bad JSON: {e}")
                continue
            n += 1
            allowed = {"table", "before", "text", "intent", "expect", "tags"}
            required = {"table", "text", "intent", "expect", "tags"}
            if set(c) - allowed:
                err(f"{w}: unknown keys {sorted(set(c) - allowed)}")
            if required - set(c):
                err(f"{w}: missing keys {sorted(required - set(c))}")
                continue
            tab, text, intent, exp, tg = c["table"], c["text"], c["intent"], c["expect"], c["tags"]
            before = c.get("before", [])
            if tab not in table_ids:
                err(f"{w}: unknown table {tab!r}")
                continue
            ids = table_ids[tab]
            per_table[tab] += 1
            if not isinstance(text, str) or not text.strip():
                err(f"{w}: empty text")
                continue
            texts[text.strip().lower()] += 1
            if not (isinstance(before, list) and all(isinstance(b, str) and b.strip() for b in before)):
                err(f"{w}: before must be a list of strings")
            if intent not in INTENTS:
                err(f"{w}: unknown intent {intent!r}")
                continue
            intents[intent] += 1
            if not (isinstance(tg, list) and all(isinstance(t, str) for t in tg)):
                err(f"{w}: tags must be a list of strings")
                continue
            for t in tg:
                if t not in TAGS:
                    err(f"{w}: unknown tag {t!r}")
            if len(set(tg)) != len(tg):
                err(f"{w}: repeated tag")
            tags.update(set(tg))
            if not isinstance(exp, dict):
                err(f"{w}: expect must be an object")
                continue

            def id_list(key, allow_empty=False, minimum=1):
                v = exp.get(key)
                if not isinstance(v, list) or not all(isinstance(i, str) for i in v):
                    err(f"{w}: expect.{key} must be a list of ids")
                    return
                if len(v) < (0 if allow_empty else minimum):
                    err(f"{w}: expect.{key} needs at least {minimum} ids")
                if len(set(v)) != len(v):
                    err(f"{w}: expect.{key} repeats an id")
                for i in v:
                    if i not in ids:
                        err(f"{w}: id {i!r} not in table {tab}")

            if intent in ("locate", "describe_object", "edit"):
                if "ask" in exp:
                    if set(exp) != {"ask", "among"} or exp["ask"] is not True:
                        err(f"{w}: ambiguous expect must be exactly {{ask: true, among: [...]}}")
                    id_list("among", minimum=2)
                    if "ambiguous" not in tg:
                        err(f"{w}: ask case without tag 'ambiguous'")
                else:
                    if set(exp) != {"objects"}:
                        err(f"{w}: expect must be exactly {{objects: [...]}}")
                    id_list("objects")
                    if "ambiguous" in tg:
                        err(f"{w}: tag 'ambiguous' but expect does not ask")
            elif intent == "check":
                if set(exp) != {"objects", "answer"}:
                    err(f"{w}: check expect must be {{objects, answer}}")
                id_list("objects")
                if exp.get("answer") not in ("yes", "no"):
                    err(f"{w}: answer must be 'yes' or 'no'")
                if "check" not in tg:
                    err(f"{w}: check intent without tag 'check'")
            elif intent == "region":
                if set(exp) != {"objects"}:
                    err(f"{w}: region expect must be {{objects}}")
                id_list("objects", allow_empty=True)
                if "region" not in tg:
                    err(f"{w}: region intent without tag 'region'")
            elif intent == "correct":
                keys = set(exp)
                if keys == {"scenes"}:
                    s = exp["scenes"]
                    if not (isinstance(s, list) and s and all(isinstance(x, str) and x.strip() for x in s)):
                        err(f"{w}: scenes must be a non-empty list of names")
                elif keys == {"asks"}:
                    if exp["asks"] is not True:
                        err(f"{w}: asks must be true")
                elif keys == {"degree_given"}:
                    if exp["degree_given"] is not True:
                        err(f"{w}: degree_given must be true")
                else:
                    err(f"{w}: correct expect must be one of scenes / asks / degree_given")
                if not before:
                    err(f"{w}: correct case needs 'before'")
                if "correction" not in tg:
                    err(f"{w}: correct intent without tag 'correction'")
            if intent != "check" and "check" in tg:
                err(f"{w}: tag 'check' on a non-check case")
            if intent != "region" and "region" in tg:
                err(f"{w}: tag 'region' on a non-region case")
            if intent != "correct" and "correction" in tg:
                err(f"{w}: tag 'correction' on a non-correct case")
            if "ambiguous" in tg and intent not in ("locate", "describe_object", "edit"):
                err(f"{w}: 'ambiguous' only for locate / describe_object / edit")
            if "pronoun" in tg and not before:
                err(f"{w}: pronoun case needs 'before'")
            words = len(re.findall(r"[A-Za-z0-9']+", text))
            if "terse" in tg and words > 3:
                err(f"{w}: terse but {words} words")
            if "long" in tg and words < 20:
                err(f"{w}: long but only {words} words")
            if "speech" in tg:
                if text != text.lower() or re.search(r"[.,?!;:]", text):
                    err(f"{w}: speech text must be lower case without punctuation")

    for t, k in texts.items():
        if k > 1:
            err(f"cases.jsonl: text repeated {k} times: {t!r}")
    if n < MIN_CASES:
        err(f"cases.jsonl: {n} cases, need at least {MIN_CASES}")
    for i, m in INTENT_MIN.items():
        if intents[i] < m:
            err(f"intent {i}: {intents[i]} cases, need {m}")
    for t, m in TAG_MIN.items():
        if tags[t] < m:
            err(f"tag {t}: {tags[t]} cases, need {m}")

    print(f"cases: {n}")
    print("intents: " + ", ".join(f"{k}={intents[k]}" for k in sorted(intents)))
    print("tags: " + ", ".join(f"{t}={tags[t]}" for t in TAGS))
    print("tables: " + ", ".join(f"{k}={per_table[k]}" for k in sorted(per_table, key=lambda s: (s[0], int(s[1:])))))
    if errors:
        print(f"\n{len(errors)} error(s):")
        for e in errors:
            print("  - " + e)
        sys.exit(1)
    print("OK")


if __name__ == "__main__":
    main()
