#!/usr/bin/env python3
"""Validate the held-out corpus test3.jsonl against known_scenes3.json.

Checks file structure, per-intent slot schemas, slot-string conventions,
scene names against the pool (misspellings only with the `typo` tag),
minimum counts (overall, per intent, per sub-form) and tags.
Prints counts per intent, sub-form counts and tag totals.
Exits with status 1 on any error.
"""
import json
import re
import sys
from collections import Counter
from pathlib import Path

HERE = Path(__file__).resolve().parent
TEST = HERE / "test3.jsonl"
POOL = HERE / "known_scenes3.json"

INTENTS = ["teach", "recognise", "similarity", "explain", "describe", "locate",
           "list", "forget", "rename", "undo", "edit", "help", "quit", "yes",
           "no", "out_of_domain"]
MIN_COUNTS = {"teach": 40, "recognise": 35, "similarity": 40, "explain": 25,
              "describe": 22, "locate": 35, "list": 20, "forget": 22,
              "rename": 20, "undo": 18, "edit": 50, "help": 18, "quit": 16,
              "yes": 18, "no": 18, "out_of_domain": 70}
MIN_TOTAL = 420
TAGS = {"typo", "british", "american", "contraction", "polite", "hedge",
        "question", "command", "long_name", "tricky", "ood"}
RELATIONS = {"right_of", "left_of", "in_front_of", "behind", "above", "below", "near"}
DIRECTIONS = {"left", "right", "forward", "back", "up", "down"}
DETERMINERS = {"the", "a", "an", "my", "our", "this", "that"}
FILLERS = {"please", "so", "about", "kindly", "scene", "pls", "plz"}
BANNED_ANYWHERE = {"please", "kindly", "scene", "pls", "plz"}
STRING_SLOTS = {"name", "other", "new_name", "object", "landmark"}
POOL_SLOTS = {"name", "other"}          # must come from the pool (except teach)
POOL_INTENTS = {"similarity", "explain", "forget", "rename"}
NUMBER_WORDS = {"one", "two", "three", "four", "five", "six", "seven", "eight",
                "nine", "ten", "eleven", "twelve", "fifteen", "twenty", "thirty",
                "forty", "fifty", "hundred", "half"}

errors = []


def err(lineno, msg):
    errors.append(f"line {lineno}: {msg}" if lineno else msg)


def edit_distance(a, b):
    prev = list(range(len(b) + 1))
    for i, ca in enumerate(a, 1):
        cur = [i]
        for j, cb in enumerate(b, 1):
            cur.append(min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (ca != cb)))
        prev = cur
    return prev[-1]


def norm_text(text):
    t = text.lower().replace('"', " ").replace("\u201c", " ").replace("\u201d", " ")
    # single quotes used as quotation marks (not apostrophes inside words)
    t = re.sub(r"(^|[\s(])'", r"\1 ", t)
    t = re.sub(r"'($|[\s,.?!:;)])", r" \1", t)
    return re.sub(r"\s+", " ", t)


# ---------------------------------------------------------------- pool
try:
    pool = json.loads(POOL.read_text(encoding="utf-8"))
except Exception as e:  # noqa: BLE001
    print(f"cannot read {POOL}: {e}")
    sys.exit(1)

if not isinstance(pool, list) or not all(isinstance(n, str) for n in pool):
    err(0, "pool must be a JSON list of strings")
    pool = [n for n in pool if isinstance(n, str)] if isinstance(pool, list) else []
if not 16 <= len(pool) <= 20:
    err(0, f"pool has {len(pool)} names, need 16-20")
if len(set(pool)) != len(pool):
    err(0, "pool has duplicate names")
for n in pool:
    if n != n.lower() or n != n.strip() or "  " in n:
        err(0, f"pool name not lowercase/clean: {n!r}")
    if not 1 <= len(n.split()) <= 4:
        err(0, f"pool name must have 1-4 words: {n!r}")
    if re.search(r"\d", n):
        err(0, f"pool name contains a digit: {n!r}")
    if n.split()[0] in DETERMINERS or any(w in FILLERS for w in n.split()):
        err(0, f"pool name starts with a determiner or holds a filler word: {n!r}")
if not any("'" in n for n in pool):
    err(0, "pool needs at least one name with an apostrophe")
if not any(len(n.split()) == 1 for n in pool):
    err(0, "pool needs at least one single-word name")
if sum(n.split()[-1] in {"table", "desk"} for n in pool) > len(pool) // 4:
    err(0, "too many pool names of the 'X table'/'X desk' kind")
POOL_SET = set(pool)


# ---------------------------------------------------------------- helpers
def check_string_slot(lineno, key, val, text_n):
    if not isinstance(val, str) or not val:
        err(lineno, f"slot {key} must be a non-empty string")
        return
    if val != val.lower():
        err(lineno, f"slot {key}={val!r} not lowercase")
    if val != val.strip() or "  " in val:
        err(lineno, f"slot {key}={val!r} has extra whitespace")
    if re.search(r"[.,!?;:]$", val):
        err(lineno, f"slot {key}={val!r} has trailing punctuation")
    if any(q in val for q in ['"', "\u201c", "\u201d", "`"]) or val.startswith("'") or val.endswith("'"):
        err(lineno, f"slot {key}={val!r} contains quotes")
    words = val.split()
    if words and words[0] in DETERMINERS:
        err(lineno, f"slot {key}={val!r} starts with a determiner")
    if words and (words[0] in FILLERS or words[-1] in FILLERS):
        err(lineno, f"slot {key}={val!r} starts/ends with a filler word")
    if any(w in BANNED_ANYWHERE for w in words):
        err(lineno, f"slot {key}={val!r} contains a filler word")
    if val not in text_n:
        err(lineno, f"slot {key}={val!r} not found in text")


def check_pool_name(lineno, key, val, tags):
    if not isinstance(val, str):
        return
    if val in POOL_SET:
        return
    best = min(pool, key=lambda p: edit_distance(val, p)) if pool else ""
    d = edit_distance(val, best) if best else 99
    if "typo" not in tags:
        err(lineno, f"slot {key}={val!r} is not in the pool and the line is not tagged typo")
    elif d > 2:
        err(lineno, f"slot {key}={val!r} is too far from any pool name (closest {best!r}, distance {d})")


def keyset(slots):
    return set(slots.keys())


# ---------------------------------------------------------------- corpus
counts = Counter()
tag_totals = Counter()
sub = Counter()
seen = {}
n_lines = 0

try:
    raw_lines = TEST.read_text(encoding="utf-8").splitlines()
except Exception as e:  # noqa: BLE001
    print(f"cannot read {TEST}: {e}")
    sys.exit(1)

for lineno, line in enumerate(raw_lines, 1):
    if not line.strip():
        err(lineno, "empty line")
        continue
    try:
        obj = json.loads(line)
    except json.JSONDecodeError as e:
        err(lineno, f"invalid JSON: {e}")
        continue
    n_lines += 1
    if not isinstance(obj, dict) or set(obj.keys()) != {"text", "intent", "slots", "tags"}:
        err(lineno, f"keys must be exactly text, intent, slots, tags; got {list(obj) if isinstance(obj, dict) else type(obj)}")
        continue
    text, intent, slots, tags = obj["text"], obj["intent"], obj["slots"], obj["tags"]
    if not isinstance(text, str) or not text.strip():
        err(lineno, "text must be a non-empty string")
        continue
    if text != text.strip():
        err(lineno, "text has leading/trailing whitespace")
    key = re.sub(r"\s+", " ", text.strip().lower())
    if key in seen:
        err(lineno, f"duplicate text (first on line {seen[key]}): {text!r}")
    seen[key] = lineno
    if intent not in INTENTS:
        err(lineno, f"unknown intent {intent!r}")
        continue
    if not isinstance(slots, dict):
        err(lineno, "slots must be an object")
        continue
    if not isinstance(tags, list) or not all(isinstance(t, str) for t in tags):
        err(lineno, "tags must be a list of strings")
        tags = []
    for t in tags:
        if t not in TAGS:
            err(lineno, f"unknown tag {t!r}")
    if len(set(tags)) != len(tags):
        err(lineno, "duplicate tags")
    counts[intent] += 1
    tag_totals.update(set(tags))
    text_n = norm_text(text)

    # string slot conventions
    for k, v in slots.items():
        if k in STRING_SLOTS:
            check_string_slot(lineno, k, v, text_n)

    ks = keyset(slots)
    if intent == "teach":
        if ks != {"name"}:
            err(lineno, f"teach needs exactly {{name}}, got {sorted(ks)}")
    elif intent == "similarity":
        if ks == {"name"}:
            sub["similarity:current_vs_scene"] += 1
        elif ks == {"name", "other"}:
            sub["similarity:scene_vs_scene"] += 1
            if slots["name"] == slots["other"]:
                err(lineno, "similarity name and other are equal")
            elif isinstance(slots["name"], str) and isinstance(slots["other"], str):
                i, j = text_n.find(slots["name"]), text_n.find(slots["other"])
                if i >= 0 and j >= 0 and i > j:
                    err(lineno, "similarity name/other not in the order said")
        else:
            err(lineno, f"similarity needs {{name}} or {{name, other}}, got {sorted(ks)}")
    elif intent == "explain":
        if ks == set():
            sub["explain:no_name"] += 1
        elif ks == {"name"}:
            sub["explain:named"] += 1
        else:
            err(lineno, f"explain needs {{}} or {{name}}, got {sorted(ks)}")
    elif intent == "locate":
        if ks == {"object"}:
            sub["locate:object"] += 1
        elif ks == {"relation", "landmark"}:
            sub["locate:relation"] += 1
        else:
            err(lineno, f"locate needs {{object}} or {{relation, landmark}}, got {sorted(ks)}")
    elif intent == "forget":
        if ks != {"name"}:
            err(lineno, f"forget needs exactly {{name}}, got {sorted(ks)}")
    elif intent == "rename":
        if ks != {"name", "new_name"}:
            err(lineno, f"rename needs exactly {{name, new_name}}, got {sorted(ks)}")
        elif slots["name"] == slots["new_name"]:
            err(lineno, "rename new_name equals name")
    elif intent == "edit":
        action = slots.get("action")
        if action == "show":
            if ks != {"action", "scene_number"}:
                err(lineno, f"edit/show needs {{action, scene_number}}, got {sorted(ks)}")
            sn = slots.get("scene_number")
            if not (isinstance(sn, int) and not isinstance(sn, bool) and 1 <= sn <= 3):
                err(lineno, f"scene_number must be an integer 1-3, got {sn!r}")
            sub["edit:show"] += 1
        elif action == "put":
            if ks == {"action", "object"}:
                sub["edit:put_plain"] += 1
            elif ks == {"action", "object", "relation", "landmark"}:
                sub["edit:put_relation"] += 1
            else:
                err(lineno, f"edit/put needs object [+relation+landmark], got {sorted(ks)}")
        elif action == "move":
            if ks in ({"action", "object", "direction"}, {"action", "object", "direction", "distance_cm"}):
                sub["edit:move_direction"] += 1
            elif ks == {"action", "object", "relation", "landmark"}:
                sub["edit:move_relation"] += 1
            else:
                err(lineno, f"edit/move needs object + direction[+distance_cm] or relation+landmark, got {sorted(ks)}")
        elif action == "remove":
            if ks != {"action", "object"}:
                err(lineno, f"edit/remove needs {{action, object}}, got {sorted(ks)}")
            sub["edit:remove"] += 1
        else:
            err(lineno, f"edit action must be show/put/move/remove, got {action!r}")
        if "direction" in slots and slots["direction"] not in DIRECTIONS:
            err(lineno, f"direction {slots['direction']!r} not allowed")
        if "distance_cm" in slots:
            dc = slots["distance_cm"]
            if isinstance(dc, bool) or not isinstance(dc, (int, float)) or dc <= 0:
                err(lineno, f"distance_cm must be a positive number, got {dc!r}")
            words = set(re.findall(r"[a-z]+", text_n))
            if not re.search(r"\d", text_n) and not (words & NUMBER_WORDS):
                err(lineno, "distance_cm given but no number is said")
        elif action == "move" and "direction" in slots and re.search(r"\d\s*(cm|mm|m|centim|metre|meter)", text_n):
            err(lineno, "a distance is said but distance_cm is missing")
    else:
        # recognise, describe, list, undo, help, quit, yes, no, out_of_domain
        if slots:
            err(lineno, f"{intent} must have empty slots, got {sorted(ks)}")

    if "relation" in slots and slots["relation"] not in RELATIONS:
        err(lineno, f"relation {slots['relation']!r} not allowed")
    if intent in POOL_INTENTS:
        for k in POOL_SLOTS & ks:
            check_pool_name(lineno, k, slots[k], tags)

    # tag consistency
    if intent == "out_of_domain":
        if "ood" not in tags:
            err(lineno, "out_of_domain lines must carry the ood tag")
        if "tricky" in tags:
            sub["out_of_domain:near_miss"] += 1
    elif "ood" in tags:
        err(lineno, "ood tag only allowed on out_of_domain lines")
    if "long_name" in tags:
        names = [slots.get(k) for k in ("name", "other", "new_name") if isinstance(slots.get(k), str)]
        if not any(len(n.split()) >= 3 for n in names):
            err(lineno, "long_name tag needs a name of 3+ words")

# ---------------------------------------------------------------- minimums
if n_lines < MIN_TOTAL:
    err(0, f"only {n_lines} lines, need at least {MIN_TOTAL}")
for intent, m in MIN_COUNTS.items():
    if counts[intent] < m:
        err(0, f"{intent}: {counts[intent]} lines, need at least {m}")
SUB_MIN = {"similarity:current_vs_scene": 15, "similarity:scene_vs_scene": 15,
           "locate:object": 12, "locate:relation": 12,
           "edit:show": 1, "edit:remove": 1, "edit:move_direction": 1,
           "edit:move_relation": 1, "out_of_domain:near_miss": 30}
for k, m in SUB_MIN.items():
    if sub[k] < m:
        err(0, f"{k}: {sub[k]}, need at least {m}")
if sub["edit:put_plain"] + sub["edit:put_relation"] < 1:
    err(0, "edit needs at least one put")

# ---------------------------------------------------------------- report
print(f"lines: {n_lines}")
print("counts per intent:")
for intent in INTENTS:
    print(f"  {intent:14s} {counts[intent]:4d}  (min {MIN_COUNTS[intent]})")
print("sub-forms:")
for k in sorted(sub):
    print(f"  {k:30s} {sub[k]:4d}")
print("tag totals:")
for t in sorted(TAGS):
    print(f"  {t:12s} {tag_totals[t]:4d}")

if errors:
    print(f"\n{len(errors)} error(s):")
    for e in errors:
        print("  " + e)
    sys.exit(1)
print("\nOK: no errors")
