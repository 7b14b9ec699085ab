#!/usr/bin/env python3
"""Validate the held-out corpus in this folder (test2.jsonl + known_scenes2.json).

Checks every rule of the brief that can be checked mechanically: file shape, keys, intents,
slot keys per intent, slot string conventions, names from the pool (or a tagged typo of a pool
name), relation/direction/action vocabularies, numbers, minimum counts per intent and per form,
allowed tags. Prints counts per intent and tag totals; exits 1 on any error.

Usage: python3 validate.py [folder]   (default: the folder this file is in)
"""

from __future__ import annotations

import json
import re
import sys
from collections import Counter
from pathlib import Path

INTENTS = {
    "teach", "recognise", "similarity", "explain", "describe", "locate", "list", "forget",
    "rename", "undo", "edit", "help", "quit", "yes", "no", "out_of_domain",
}
MINIMUM = {
    "teach": 40, "recognise": 35, "similarity": 40, "explain": 25, "describe": 22, "locate": 35,
    "list": 20, "forget": 22, "rename": 20, "undo": 18, "edit": 50, "help": 18, "quit": 16,
    "yes": 18, "no": 18, "out_of_domain": 70,
}
TAGS = {
    "typo", "british", "american", "contraction", "polite", "hedge", "question", "command",
    "long_name", "tricky", "ood",
}
RELATIONS = {"right_of", "left_of", "in_front_of", "behind", "above", "below", "near"}
DIRECTIONS = {"left", "right", "forward", "back", "up", "down"}
ACTIONS = {"show", "put", "move", "remove"}
SLOT_KEYS = {
    "teach": {"name"}, "recognise": set(), "similarity": {"name", "other"},
    "explain": {"name"}, "describe": set(), "locate": {"object", "relation", "landmark"},
    "list": set(), "forget": {"name"}, "rename": {"name", "new_name"}, "undo": set(),
    "edit": {"action", "scene_number", "object", "relation", "landmark", "direction",
             "distance_cm"},
    "help": set(), "quit": set(), "yes": set(), "no": set(), "out_of_domain": set(),
}
# Words a slot string must not start with (articles/determiners, fillers) or contain as "scene".
LEADING_BANNED = {"the", "a", "an", "my", "our", "this", "that", "please", "so", "about",
                  "kindly"}
# a number followed by a unit: centimetres or metres (any spelling)
DISTANCE = re.compile(r"(\d+(?:\.\d+)?)\s*(cm|centimet(?:re|er)s?|m\b|met(?:re|er)s?)")
STRING_SLOTS = ("name", "other", "new_name", "object", "landmark")
POOL_NAME_SLOTS = ("name", "other")  # for similarity/explain/forget/rename

errors: list[str] = []


def err(where: str, msg: str) -> None:
    errors.append(f"{where}: {msg}")


def edit_distance(a: str, b: str) -> int:
    prev = list(range(len(b) + 1))
    for i, ca in enumerate(a, 1):
        cur = [i]
        for j, cb in enumerate(b, 1):
            cur.append(min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (ca != cb)))
        prev = cur
    return prev[-1]


def normalise_text(text: str) -> str:
    t = text.lower().replace("'", "").replace('"', "")
    return re.sub(r"\s+", " ", t)


def check_pool(path: Path) -> list[str]:
    where = path.name
    try:
        pool = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as exc:
        err(where, f"cannot read: {exc}")
        return []
    if not isinstance(pool, list) or not all(isinstance(n, str) for n in pool):
        err(where, "must be a JSON list of strings")
        return []
    if not 16 <= len(pool) <= 20:
        err(where, f"needs 16-20 names, has {len(pool)}")
    if len(set(pool)) != len(pool):
        err(where, "duplicate names")
    for n in pool:
        if n != n.lower() or n != " ".join(n.split()):
            err(where, f"{n!r} must be lowercase with single spaces")
        if not 1 <= len(n.split()) <= 4:
            err(where, f"{n!r} must have 1-4 words")
        if any(ch.isdigit() for ch in n):
            err(where, f"{n!r} contains a digit")
    if not any("'" in n for n in pool):
        err(where, "needs at least one name with an apostrophe")
    if not any(len(n.split()) == 1 for n in pool):
        err(where, "needs at least one one-word name")
    return pool


def check_slot_string(where: str, key: str, value: object, text_norm: str) -> None:
    if not isinstance(value, str) or not value:
        err(where, f"slot {key} must be a non-empty string")
        return
    if value != value.strip() or "  " in value:
        err(where, f"slot {key}={value!r} has stray spaces")
    if value != value.lower():
        err(where, f"slot {key}={value!r} not lowercase")
    if '"' in value or value.startswith("'") or value.endswith("'"):
        err(where, f"slot {key}={value!r} keeps quotes")
    if value and value[-1] in ".,;:!?-":
        err(where, f"slot {key}={value!r} has trailing punctuation")
    words = value.split()
    if words and words[0] in LEADING_BANNED:
        err(where, f"slot {key}={value!r} starts with {words[0]!r}")
    if key in ("name", "other", "new_name") and ("scene" in words[:1] or "scene" in words[-1:]):
        err(where, f"slot {key}={value!r} keeps the word 'scene'")
    if normalise_text(value) not in text_norm:
        err(where, f"slot {key}={value!r} is not in the text as said")


def check_line(where: str, rec: dict, pool: set[str]) -> None:
    if set(rec) != {"text", "intent", "slots", "tags"}:
        err(where, f"keys must be text,intent,slots,tags; got {sorted(rec)}")
        return
    text, intent, slots, tags = rec["text"], rec["intent"], rec["slots"], rec["tags"]
    if not isinstance(text, str) or not text.strip():
        err(where, "empty text")
        return
    if intent not in INTENTS:
        err(where, f"unknown intent {intent!r}")
        return
    if not isinstance(slots, dict):
        err(where, "slots must be an object")
        return
    if not isinstance(tags, list) or not all(isinstance(t, str) for t in tags):
        err(where, "tags must be a list of strings")
        return
    bad_tags = set(tags) - TAGS
    if bad_tags:
        err(where, f"unknown tags {sorted(bad_tags)}")
    if len(set(tags)) != len(tags):
        err(where, "duplicate tags")
    if ("ood" in tags) != (intent == "out_of_domain"):
        err(where, "tag 'ood' must be on exactly the out_of_domain lines")
    extra = set(slots) - SLOT_KEYS[intent]
    if extra:
        err(where, f"slots {sorted(extra)} not allowed for {intent}")
    text_norm = normalise_text(text)
    for key in STRING_SLOTS:
        if key in slots:
            check_slot_string(where, key, slots[key], text_norm)

    def need(*keys: str) -> None:
        for k in keys:
            if k not in slots:
                err(where, f"{intent} needs slot {k}")

    def pool_name(key: str) -> None:
        v = slots.get(key)
        if not isinstance(v, str):
            return
        if v in pool:
            return
        if "typo" not in tags:
            err(where, f"{key}={v!r} not in known_scenes2.json (and line not tagged typo)")
        elif min(edit_distance(v, p) for p in pool) > 3:
            err(where, f"{key}={v!r} tagged typo but not within 3 edits of a pool name")

    if intent == "teach":
        need("name")
    elif intent == "similarity":
        need("name")
        pool_name("name")
        pool_name("other")
        if slots.get("name") is not None and slots.get("name") == slots.get("other"):
            err(where, "name and other are the same scene")
    elif intent == "explain":
        pool_name("name")
    elif intent == "forget":
        need("name")
        pool_name("name")
    elif intent == "rename":
        need("name", "new_name")
        pool_name("name")
    elif intent == "locate":
        has_obj = "object" in slots
        has_rel = "relation" in slots or "landmark" in slots
        if has_obj == has_rel:
            err(where, "locate needs either object, or relation+landmark")
        if has_rel:
            need("relation", "landmark")
    elif intent == "edit":
        check_edit(where, text, slots)
    if "relation" in slots and slots["relation"] not in RELATIONS:
        err(where, f"relation {slots['relation']!r} not in {sorted(RELATIONS)}")
    if "long_name" in tags:
        longest = max((len(str(slots.get(k, "")).split()) for k in ("name", "other", "new_name")),
                      default=0)
        if longest < 3:
            err(where, "tagged long_name but no name of 3+ words")


def check_edit(where: str, text: str, slots: dict) -> None:
    action = slots.get("action")
    if action not in ACTIONS:
        err(where, f"edit action {action!r} not in {sorted(ACTIONS)}")
        return
    allowed = {
        "show": {"action", "scene_number"},
        "put": {"action", "object", "relation", "landmark"},
        "move": {"action", "object", "direction", "distance_cm", "relation", "landmark"},
        "remove": {"action", "object"},
    }[action]
    extra = set(slots) - allowed
    if extra:
        err(where, f"edit/{action} must not have {sorted(extra)}")
    if action == "show":
        n = slots.get("scene_number")
        if not isinstance(n, int) or isinstance(n, bool) or not 1 <= n <= 3:
            err(where, f"show needs integer scene_number 1-3, got {n!r}")
        return
    if "object" not in slots:
        err(where, f"edit/{action} needs object")
    if ("relation" in slots) != ("landmark" in slots):
        err(where, "relation and landmark go together")
    if action == "move":
        has_dir = "direction" in slots
        has_rel = "relation" in slots
        if has_dir == has_rel:
            err(where, "move needs either direction or relation+landmark")
        if has_dir and slots["direction"] not in DIRECTIONS:
            err(where, f"direction {slots['direction']!r} not in {sorted(DIRECTIONS)}")
        if "distance_cm" in slots:
            d = slots["distance_cm"]
            if not has_dir:
                err(where, "distance_cm only with a direction")
            if not isinstance(d, (int, float)) or isinstance(d, bool) or d <= 0:
                err(where, f"distance_cm must be a positive number, got {d!r}")
        said = DISTANCE.search(text.lower())
        if (said is not None) != ("distance_cm" in slots):
            err(where, "distance_cm must be present exactly when a distance is said")
        elif said is not None:
            number = float(said.group(1))
            unit = said.group(2)
            expected = number if unit.startswith(("cm", "centi")) else number * 100
            if abs(expected - float(slots["distance_cm"])) > 1e-9:
                err(where, f"distance_cm {slots['distance_cm']} but text says {said.group(0)!r}")


def main() -> int:
    folder = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parent
    pool = set(check_pool(folder / "known_scenes2.json"))
    path = folder / "test2.jsonl"
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except OSError as exc:
        print(f"ERROR cannot read {path}: {exc}")
        return 1
    records = []
    seen: dict[str, int] = {}
    for i, line in enumerate(lines, 1):
        where = f"test2.jsonl:{i}"
        if not line.strip():
            err(where, "blank line")
            continue
        try:
            rec = json.loads(line)
        except json.JSONDecodeError as exc:
            err(where, f"not JSON: {exc}")
            continue
        if not isinstance(rec, dict):
            err(where, "not a JSON object")
            continue
        check_line(where, rec, pool)
        key = " ".join(str(rec.get("text", "")).lower().split())
        if key in seen:
            err(where, f"duplicate text of line {seen[key]}: {rec.get('text')!r}")
        seen.setdefault(key, i)
        records.append(rec)

    if len(records) < 420:
        err("test2.jsonl", f"needs at least 420 lines, has {len(records)}")
    counts = Counter(r.get("intent") for r in records)
    for intent, n in MINIMUM.items():
        if counts[intent] < n:
            err("counts", f"{intent}: {counts[intent]} < {n}")

    def count(pred) -> int:
        return sum(1 for r in records if isinstance(r.get("slots"), dict) and pred(r))

    sim_scene = count(lambda r: r["intent"] == "similarity" and "other" not in r["slots"])
    sim_pair = count(lambda r: r["intent"] == "similarity" and "other" in r["slots"])
    loc_obj = count(lambda r: r["intent"] == "locate" and "object" in r["slots"])
    loc_rel = count(lambda r: r["intent"] == "locate" and "relation" in r["slots"])
    edit_by = Counter(r["slots"].get("action") for r in records
                      if r.get("intent") == "edit" and isinstance(r.get("slots"), dict))
    move_dir = count(lambda r: r["intent"] == "edit" and "direction" in r["slots"])
    move_rel = count(lambda r: r["intent"] == "edit" and r["slots"].get("action") == "move"
                     and "relation" in r["slots"])
    near_miss = count(lambda r: r["intent"] == "out_of_domain" and "tricky" in r["tags"])
    if sim_scene < 15 or sim_pair < 15:
        err("counts", f"similarity forms need >=15 each: table-vs-scene {sim_scene}, "
                      f"scene-vs-scene {sim_pair}")
    if loc_obj < 12 or loc_rel < 12:
        err("counts", f"locate forms need >=12 each: object {loc_obj}, relation {loc_rel}")
    for a in sorted(ACTIONS):
        if edit_by[a] == 0:
            err("counts", f"no edit/{a} lines")
    if move_dir == 0 or move_rel == 0:
        err("counts", f"move needs both forms: direction {move_dir}, relation {move_rel}")
    if near_miss < 30:
        err("counts", f"out_of_domain near-misses (tagged tricky) {near_miss} < 30")

    print(f"lines: {len(records)}")
    print("counts per intent:")
    for intent in MINIMUM:
        print(f"  {intent:14s} {counts[intent]:4d}  (min {MINIMUM[intent]})")
    print(f"similarity: table-vs-scene {sim_scene}, scene-vs-scene {sim_pair}")
    print(f"locate: object {loc_obj}, relation+landmark {loc_rel}")
    print("edit: " + ", ".join(f"{a} {edit_by[a]}" for a in ("show", "put", "move", "remove"))
          + f" (move by direction {move_dir}, move to relation {move_rel})")
    print(f"out_of_domain near-misses: {near_miss}")
    tag_totals = Counter(t for r in records if isinstance(r.get("tags"), list)
                         for t in r["tags"])
    print("tag totals: " + ", ".join(f"{t} {tag_totals[t]}" for t in sorted(TAGS)))
    if errors:
        print(f"\n{len(errors)} ERROR(S):")
        for e in errors:
            print("  " + e)
        return 1
    print("\nOK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
