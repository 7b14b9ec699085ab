#!/usr/bin/env python3
"""Validate the held-out style corpus (test4.jsonl + known_scenes4.json).

Standard library only. Prints counts per intent and per style and exits
non-zero if any rule is broken.
"""
import json
import os
import re
import sys
from collections import Counter, defaultdict

HERE = os.path.dirname(os.path.abspath(__file__))
POOL_FILE = os.path.join(HERE, "known_scenes4.json")
TEST_FILE = os.path.join(HERE, "test4.jsonl")

STYLES = ["speech", "rambling", "terse", "nonnative", "child", "elderly"]
EXTRA_TAGS = {"typo", "near_miss"}
MIN_PER_STYLE = 60
MIN_LINES = 460

MIN_INTENT = {
    "teach": 45, "recognise": 35, "similarity": 40, "explain": 25,
    "describe": 22, "locate": 35, "list": 20, "forget": 22, "rename": 20,
    "undo": 18, "edit": 50, "help": 15, "quit": 15, "yes": 18, "no": 18,
    "out_of_domain": 70,
}
RELATIONS = {"right_of", "left_of", "in_front_of", "behind", "above", "below", "near"}
DIRECTIONS = {"left", "right", "forward", "back", "up", "down"}
DETERMINERS = {"the", "a", "an", "my", "our", "this", "that"}
FILLERS = {"um", "uh", "er", "erm", "please", "kindly"}
STRING_SLOTS = {"name", "other", "new_name", "object", "landmark"}
POOL_SLOT_INTENTS = {"similarity", "explain", "forget", "rename"}

NUM_WORDS = {
    "one": 1, "won": 1, "two": 2, "too": 2, "three": 3, "four": 4, "for": 4,
    "five": 5, "six": 6, "seven": 7, "eight": 8, "nine": 9, "ten": 10,
    "eleven": 11, "twelve": 12, "thirteen": 13, "fourteen": 14,
    "fifteen": 15, "sixteen": 16, "seventeen": 17, "eighteen": 18,
    "nineteen": 19, "twenty": 20, "thirty": 30, "forty": 40, "fifty": 50,
}
SCENE_NUMBER_TOKENS = {
    1: {"1", "one", "won", "first"},
    2: {"2", "two", "too", "second"},
    3: {"3", "three", "third"},
}
DIST_RE = re.compile(
    r"(?<![a-z0-9])(\d+(?:\.\d+)?|" + "|".join(sorted(NUM_WORDS, key=len, reverse=True)) +
    r")\s*(cm|centimet(?:re|er)s?|mm|millimet(?:re|er)s?|m|met(?:re|er)s?)(?![a-z])"
)

errors = []


def err(lineno, msg):
    errors.append(f"line {lineno}: {msg}" if lineno else msg)


def norm_text(s):
    s = s.lower()
    s = re.sub(r"[^a-z0-9' ]+", " ", s)
    return " ".join(s.split())


def check_slot_string(lineno, key, val):
    if not isinstance(val, str) or not val:
        err(lineno, f"slot {key} must be a non-empty string")
        return
    if val != val.strip() or "  " in val:
        err(lineno, f"slot {key}={val!r}: stray whitespace")
    if val != val.lower():
        err(lineno, f"slot {key}={val!r}: not lowercase")
    if re.search(r"[.,!?;:]$", val):
        err(lineno, f"slot {key}={val!r}: trailing punctuation")
    if '"' in val or val.startswith("'") or val.endswith("'") or "\u201c" in val or "\u201d" in val:
        err(lineno, f"slot {key}={val!r}: quotes not removed")
    toks = val.split()
    if toks and toks[0] in DETERMINERS:
        err(lineno, f"slot {key}={val!r}: leading article/determiner")
    if toks and toks[0] == "like":
        err(lineno, f"slot {key}={val!r}: leading filler 'like'")
    if any(t in FILLERS for t in toks) or "you know" in val:
        err(lineno, f"slot {key}={val!r}: contains filler/politeness word")
    if key in ("name", "other", "new_name") and toks and (toks[0] in ("scene", "scenes") or toks[-1] in ("scene", "scenes")):
        err(lineno, f"slot {key}={val!r}: 'scene' should be dropped")


def main():
    # ---------- pool ----------
    try:
        with open(POOL_FILE, encoding="utf-8") as f:
            pool = json.load(f)
    except Exception as e:  # noqa: BLE001
        print(f"ERROR: cannot read {os.path.basename(POOL_FILE)}: {e}")
        return 1
    if not isinstance(pool, list) or not all(isinstance(p, str) for p in pool):
        err(0, "known_scenes4.json must be a JSON list of strings")
        pool = [p for p in pool if isinstance(p, str)] if isinstance(pool, list) else []
    if not 16 <= len(pool) <= 20:
        err(0, f"pool has {len(pool)} names, need 16-20")
    if len(set(pool)) != len(pool):
        err(0, "pool has duplicate names")
    for p in pool:
        if p != p.lower() or p != " ".join(p.split()):
            err(0, f"pool name {p!r} not lowercase/single-spaced")
        if not 1 <= len(p.split()) <= 4:
            err(0, f"pool name {p!r} must have 1-4 words")
    if not any("'" in p for p in pool):
        err(0, "pool needs at least one name with an apostrophe")
    pool_set = set(pool)

    # ---------- test lines ----------
    intents = Counter()
    styles = Counter()
    table = defaultdict(Counter)
    sim_forms = Counter()
    loc_forms = Counter()
    edit_forms = Counter()
    near_miss = 0
    seen_texts = {}
    n = 0

    with open(TEST_FILE, encoding="utf-8") as f:
        raw_lines = f.read().split("\n")
    if raw_lines and raw_lines[-1] == "":
        raw_lines.pop()

    for lineno, line in enumerate(raw_lines, 1):
        if not line.strip():
            err(lineno, "blank line")
            continue
        try:
            obj = json.loads(line)
        except json.JSONDecodeError as e:
            err(lineno, f"invalid JSON: {e}")
            continue
        n += 1
        if not isinstance(obj, dict) or set(obj) != {"text", "intent", "slots", "tags"}:
            err(lineno, f"keys must be exactly text,intent,slots,tags; got {sorted(obj) if isinstance(obj, dict) else type(obj)}")
            continue
        text, intent, slots, tags = obj["text"], obj["intent"], obj["slots"], obj["tags"]
        if not isinstance(text, str) or not text.strip() or text != text.strip():
            err(lineno, "text must be a non-empty stripped string")
            continue
        if intent not in MIN_INTENT:
            err(lineno, f"unknown intent {intent!r}")
            continue
        if not isinstance(slots, dict):
            err(lineno, "slots must be an object")
            continue
        if not isinstance(tags, list) or not all(isinstance(t, str) for t in tags):
            err(lineno, "tags must be a list of strings")
            continue

        key = norm_text(text)
        if key in seen_texts:
            err(lineno, f"duplicate text (same as line {seen_texts[key]}): {text!r}")
        seen_texts[key] = lineno

        # ----- tags / style -----
        style_tags = [t for t in tags if t in STYLES]
        other_tags = [t for t in tags if t not in STYLES]
        if len(style_tags) != 1:
            err(lineno, f"need exactly one style tag, got {style_tags}")
            continue
        style = style_tags[0]
        for t in other_tags:
            if t not in EXTRA_TAGS:
                err(lineno, f"unknown tag {t!r}")
        if len(set(tags)) != len(tags):
            err(lineno, "duplicate tags")
        if "near_miss" in tags:
            if intent != "out_of_domain":
                err(lineno, "near_miss tag only allowed on out_of_domain")
            else:
                near_miss += 1

        words = text.split()
        if style == "speech":
            if not re.fullmatch(r"[a-z]+( [a-z]+)*", text):
                err(lineno, f"speech must be lowercase letters and single spaces only (numbers as words): {text!r}")
        elif style == "terse":
            if not 1 <= len(words) <= 3:
                err(lineno, f"terse must be 1-3 words, has {len(words)}: {text!r}")
        elif style == "rambling":
            if not 20 <= len(words) <= 60:
                err(lineno, f"rambling must be 20-60 words, has {len(words)}: {text!r}")
        elif style == "elderly":
            if len(words) < 3:
                err(lineno, f"elderly line suspiciously short: {text!r}")

        intents[intent] += 1
        styles[style] += 1
        table[intent][style] += 1

        # ----- slot schema -----
        ks = set(slots)
        def need(allowed_sets):
            if not any(ks == set(a) for a in allowed_sets):
                err(lineno, f"{intent}: slot keys {sorted(ks)} not one of {[sorted(a) for a in allowed_sets]}")
                return False
            return True

        if intent == "teach":
            need([{"name"}])
        elif intent == "similarity":
            if need([{"name"}, {"name", "other"}]):
                sim_forms["two" if "other" in ks else "one"] += 1
        elif intent == "explain":
            need([set(), {"name"}])
        elif intent == "locate":
            if need([{"object"}, {"relation", "landmark"}]):
                loc_forms["object" if "object" in ks else "relation"] += 1
        elif intent == "forget":
            need([{"name"}])
        elif intent == "rename":
            need([{"name", "new_name"}])
        elif intent == "edit":
            action = slots.get("action")
            if action == "show":
                if need([{"action", "scene_number"}]):
                    edit_forms["show"] += 1
            elif action == "put":
                if need([{"action", "object"}, {"action", "object", "relation", "landmark"}]):
                    edit_forms["put"] += 1
            elif action == "move":
                if need([{"action", "object", "direction"}, {"action", "object", "direction", "distance_cm"},
                         {"action", "object", "relation", "landmark"}]):
                    edit_forms["move_rel" if "relation" in ks else "move_dir"] += 1
            elif action == "remove":
                if need([{"action", "object"}]):
                    edit_forms["remove"] += 1
            else:
                err(lineno, f"edit: bad action {action!r}")
        else:
            need([set()])

        # ----- slot values -----
        ntext = " " + key + " "
        for k, v in slots.items():
            if k in STRING_SLOTS:
                check_slot_string(lineno, k, v)
                if isinstance(v, str) and (" " + norm_text(v) + " ") not in ntext:
                    err(lineno, f"slot {k}={v!r} not found as said in text {text!r}")
            elif k == "relation":
                if v not in RELATIONS:
                    err(lineno, f"bad relation {v!r}")
            elif k == "direction":
                if v not in DIRECTIONS:
                    err(lineno, f"bad direction {v!r}")
            elif k == "scene_number":
                if type(v) is not int or not 1 <= v <= 3:
                    err(lineno, f"scene_number must be int 1-3, got {v!r}")
                elif not (set(key.split()) & SCENE_NUMBER_TOKENS[v]):
                    err(lineno, f"scene_number {v} not said in text {text!r}")
            elif k == "distance_cm":
                if type(v) not in (int, float) or v <= 0:
                    err(lineno, f"distance_cm must be a positive number, got {v!r}")
            elif k == "action":
                pass
            else:
                err(lineno, f"unknown slot key {k!r}")

        # distance only when a number + unit is said, and then it must match
        m = DIST_RE.search(text.lower())
        if "distance_cm" in slots:
            if not m:
                err(lineno, f"distance_cm given but no number+unit in text {text!r}")
            else:
                num, unit = m.group(1), m.group(2)
                val = float(num) if num[0].isdigit() else NUM_WORDS[num]
                if unit.startswith("mm") or unit.startswith("milli"):
                    val = val / 10
                elif unit == "m" or unit.startswith("met"):
                    val = val * 100
                if abs(val - slots["distance_cm"]) > 1e-6:
                    err(lineno, f"distance_cm {slots['distance_cm']} but text says {m.group(0)!r}")
        elif m and intent == "edit" and slots.get("action") == "move":
            err(lineno, f"number+unit said but no distance_cm: {text!r}")

        # names from the pool
        if intent in POOL_SLOT_INTENTS:
            for k in ("name", "other"):
                if k in slots and slots[k] not in pool_set and "typo" not in tags:
                    err(lineno, f"{intent}: {k}={slots[k]!r} not in pool and not tagged typo")

    # ---------- totals ----------
    if n < MIN_LINES:
        err(0, f"only {n} lines, need >= {MIN_LINES}")
    for it, mn in MIN_INTENT.items():
        if intents[it] < mn:
            err(0, f"intent {it}: {intents[it]} < {mn}")
    for st in STYLES:
        if styles[st] < MIN_PER_STYLE:
            err(0, f"style {st}: {styles[st]} < {MIN_PER_STYLE}")
    if styles and max(styles.values()) > 1.5 * min(styles[s] for s in STYLES):
        err(0, "styles not roughly even (max > 1.5 x min)")
    for form in ("one", "two"):
        if sim_forms[form] < 15:
            err(0, f"similarity form {form}: {sim_forms[form]} < 15")
    for form in ("object", "relation"):
        if loc_forms[form] < 12:
            err(0, f"locate form {form}: {loc_forms[form]} < 12")
    for form in ("show", "put", "move_dir", "move_rel", "remove"):
        if edit_forms[form] < 1:
            err(0, f"edit form {form} missing")
    if near_miss < 40:
        err(0, f"near_miss out_of_domain: {near_miss} < 40")

    # ---------- report ----------
    print(f"lines: {n}   pool names: {len(pool)}")
    print("\nper intent:")
    for it in MIN_INTENT:
        print(f"  {it:<14} {intents[it]:>4}   (min {MIN_INTENT[it]})")
    print("\nper style:")
    for st in STYLES:
        print(f"  {st:<10} {styles[st]:>4}")
    print("\nintent x style:")
    print("  " + " " * 14 + "".join(f"{s[:6]:>8}" for s in STYLES))
    for it in MIN_INTENT:
        print(f"  {it:<14}" + "".join(f"{table[it][s]:>8}" for s in STYLES))
    print(f"\nsimilarity forms: one={sim_forms['one']} two={sim_forms['two']}")
    print(f"locate forms: object={loc_forms['object']} relation+landmark={loc_forms['relation']}")
    print("edit forms: " + " ".join(f"{k}={edit_forms[k]}" for k in ("show", "put", "move_dir", "move_rel", "remove")))
    print(f"near_miss out_of_domain: {near_miss}")

    if errors:
        print(f"\n{len(errors)} ERROR(S):")
        for e in errors:
            print("  " + e)
        return 1
    print("\nOK: no errors")
    return 0


if __name__ == "__main__":
    sys.exit(main())
