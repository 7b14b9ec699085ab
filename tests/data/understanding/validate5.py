#!/usr/bin/env python3
"""Validate dev5.jsonl and known_scenes5.json (python3 standard library only).

Usage: python3 validate.py [dev5.jsonl] [known_scenes5.json]
Prints counts per intent, per style, per intent x style, edit actions and
extra tags. Exits 1 if any rule is broken.
"""
import difflib
import json
import os
import re
import sys
from collections import Counter, defaultdict

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "dev5.jsonl")
SCENES = sys.argv[2] if len(sys.argv) > 2 else os.path.join(HERE, "known_scenes5.json")

STYLES = ["speech", "rambling", "terse", "nonnative", "child", "elderly"]
EXTRA_TAGS = {"typo", "near_miss"}
MIN_PER_STYLE = 50
MIN_LINES = 400
MIN_NEAR_MISS = 35
MIN_INTENT = {
    "teach": 40, "recognise": 30, "similarity": 35, "explain": 20,
    "describe": 20, "locate": 30, "list": 18, "forget": 20, "rename": 18,
    "undo": 15, "edit": 45, "help": 12, "quit": 12, "yes": 15, "no": 15,
    "out_of_domain": 60,
}
RELATIONS = {"right_of", "left_of", "in_front_of", "behind", "above", "below", "near"}
DIRECTIONS = {"left", "right", "forward", "back", "up", "down"}
ACTIONS = {"show", "put", "move", "remove"}
LEADING_DROP = {"the", "a", "an", "my", "our", "this", "that", "um", "uh",
                "like", "please", "scene"}
NUMBER_WORDS = {
    "one", "two", "three", "four", "five", "six", "seven", "eight", "nine",
    "ten", "eleven", "twelve", "fifteen", "twenty", "thirty", "forty",
    "fifty", "hundred", "half", "quarter",
    # recogniser homophones for numbers
    "won", "too", "for",
}
TEXT_SLOTS = ("name", "other", "new_name", "object", "landmark")
KNOWN_NAME_INTENTS = {"similarity", "explain", "forget", "rename"}

errors = []


def err(lineno, msg):
    errors.append(f"line {lineno}: {msg}")


def norm_text(s):
    """Lowercase, punctuation (except apostrophes) to spaces, collapse spaces."""
    s = s.lower()
    s = re.sub(r"[^a-z0-9' ]+", " ", s)
    s = re.sub(r"(?<![a-z0-9])'|'(?![a-z0-9])", " ", s)  # quote marks, not apostrophes
    return " ".join(s.split())


def contains_phrase(text, phrase):
    return re.search(r"(?<![a-z0-9'])" + re.escape(phrase) + r"(?![a-z0-9'])", text) is not None


def check_value(lineno, key, val):
    if not isinstance(val, str):
        err(lineno, f"slot {key} must be a string")
        return False
    if val != val.strip() or val == "":
        err(lineno, f"slot {key} empty or has outer whitespace: {val!r}")
    if val != val.lower():
        err(lineno, f"slot {key} not lowercase: {val!r}")
    if "  " in val:
        err(lineno, f"slot {key} has double spaces: {val!r}")
    if re.search(r"[.,;:!?\"]$", val):
        err(lineno, f"slot {key} has trailing punctuation: {val!r}")
    words = val.split()
    if words and words[0] in LEADING_DROP:
        err(lineno, f"slot {key} starts with a word that should be dropped: {val!r}")
    if words and words[-1] in {"scene", "um", "uh", "please"}:
        err(lineno, f"slot {key} ends with a word that should be dropped: {val!r}")
    return True


# ---------------------------------------------------------------- scenes
try:
    with open(SCENES, encoding="utf-8") as f:
        known = json.load(f)
except Exception as e:  # noqa: BLE001
    print(f"cannot read {SCENES}: {e}")
    sys.exit(1)
if not isinstance(known, list) or not all(isinstance(x, str) for x in known):
    errors.append("known_scenes5.json must be a JSON list of strings")
    known = []
if not 16 <= len(known) <= 20:
    errors.append(f"known_scenes5.json has {len(known)} names, need 16-20")
if len(set(known)) != len(known):
    errors.append("known_scenes5.json has duplicates")
for k in known:
    if k != k.lower() or k != k.strip() or "  " in k or not k:
        errors.append(f"known scene not normalised: {k!r}")
if not any("'" in k for k in known):
    errors.append("known_scenes5.json needs a name with an apostrophe")
known_set = set(known)

# ---------------------------------------------------------------- data
intents = Counter()
styles = Counter()
table = defaultdict(Counter)
actions = Counter()
extra = Counter()
seen_texts = {}
n = 0

with open(DATA, encoding="utf-8") as f:
    raw_lines = f.read().split("\n")
if raw_lines and raw_lines[-1] == "":
    raw_lines.pop()

for lineno, line in enumerate(raw_lines, 1):
    if not line.strip():
        err(lineno, "blank line")
        continue
    try:
        rec = json.loads(line)
    except json.JSONDecodeError as e:
        err(lineno, f"bad JSON: {e}")
        continue
    n += 1
    if not isinstance(rec, dict) or set(rec) != {"text", "intent", "slots", "tags"}:
        err(lineno, "record must have exactly keys text, intent, slots, tags")
        continue
    text, intent, slots, tags = rec["text"], rec["intent"], rec["slots"], rec["tags"]
    if not isinstance(text, str) or not text.strip() or text != text.strip():
        err(lineno, "text empty or has outer whitespace")
        continue
    if "  " in text:
        err(lineno, "text has double spaces")
    if intent not in MIN_INTENT:
        err(lineno, f"unknown intent {intent!r}")
        continue
    if not isinstance(slots, dict):
        err(lineno, "slots must be an object")
        continue
    if not isinstance(tags, list) or not all(isinstance(t, str) for t in tags):
        err(lineno, "tags must be a list of strings")
        continue
    if len(set(tags)) != len(tags):
        err(lineno, "duplicate tags")
    style_tags = [t for t in tags if t in STYLES]
    other_tags = [t for t in tags if t not in STYLES]
    if len(style_tags) != 1:
        err(lineno, f"need exactly one style tag, got {style_tags}")
        continue
    if tags[0] not in STYLES:
        err(lineno, "style tag must come first")
    for t in other_tags:
        if t not in EXTRA_TAGS:
            err(lineno, f"unknown tag {t!r}")
    style = style_tags[0]
    if "near_miss" in tags and intent != "out_of_domain":
        err(lineno, "near_miss only for out_of_domain")

    # duplicates (case and trailing punctuation insensitive)
    key = norm_text(text)
    if key in seen_texts:
        err(lineno, f"duplicate of line {seen_texts[key]}: {text!r}")
    else:
        seen_texts[key] = lineno

    # ---- style rules
    words = text.split()
    if style == "terse" and not 1 <= len(words) <= 3:
        err(lineno, f"terse line has {len(words)} words")
    if style == "rambling" and not 20 <= len(words) <= 60:
        err(lineno, f"rambling line has {len(words)} words")
    if style == "speech":
        if text != text.lower():
            err(lineno, "speech line not lowercase")
        if re.search(r"[^a-z' ]", text):
            err(lineno, "speech line has punctuation or digits")

    # ---- slot schema
    def need(keys, optional=()):
        ks = set(slots)
        missing = set(keys) - ks
        extra_k = ks - set(keys) - set(optional)
        if missing:
            err(lineno, f"{intent}: missing slots {sorted(missing)}")
        if extra_k:
            err(lineno, f"{intent}: unexpected slots {sorted(extra_k)}")

    if intent in {"recognise", "describe", "list", "undo", "help", "quit",
                  "yes", "no", "out_of_domain"}:
        need([])
    elif intent == "teach":
        need(["name"])
    elif intent == "similarity":
        need(["name"], ["other"])
    elif intent == "explain":
        need([], ["name"])
    elif intent == "forget":
        need(["name"])
    elif intent == "rename":
        need(["name", "new_name"])
    elif intent == "locate":
        if "object" in slots:
            need(["object"])
        else:
            need(["relation", "landmark"])
    elif intent == "edit":
        act = slots.get("action")
        if act not in ACTIONS:
            err(lineno, f"edit: bad action {act!r}")
        else:
            actions[act] += 1
            if act == "show":
                need(["action", "scene_number"])
                sn = slots.get("scene_number")
                if type(sn) is not int or not 1 <= sn <= 3:
                    err(lineno, f"edit show: scene_number must be int 1-3, got {sn!r}")
            elif act == "put":
                if "relation" in slots or "landmark" in slots:
                    need(["action", "object", "relation", "landmark"])
                else:
                    need(["action", "object"])
            elif act == "remove":
                need(["action", "object"])
            elif act == "move":
                has_dir = "direction" in slots
                has_rel = "relation" in slots or "landmark" in slots
                if has_dir == has_rel:
                    err(lineno, "edit move: need exactly one of direction or relation+landmark")
                elif has_dir:
                    need(["action", "object", "direction"], ["distance_cm"])
                else:
                    need(["action", "object", "relation", "landmark"])
                if "distance_cm" in slots and not has_dir:
                    err(lineno, "edit move: distance_cm only with direction")

    # ---- slot values
    ntext = norm_text(text)
    for k in TEXT_SLOTS:
        if k in slots and check_value(lineno, k, slots[k]):
            if not contains_phrase(ntext, slots[k]):
                err(lineno, f"slot {k}={slots[k]!r} not found in text")
    if "relation" in slots and slots["relation"] not in RELATIONS:
        err(lineno, f"bad relation {slots['relation']!r}")
    if "direction" in slots and slots["direction"] not in DIRECTIONS:
        err(lineno, f"bad direction {slots['direction']!r}")
    if "distance_cm" in slots:
        d = slots["distance_cm"]
        if type(d) not in (int, float) or not 0 < d <= 500:
            err(lineno, f"bad distance_cm {d!r}")
        if not (re.search(r"\d", text) or set(ntext.split()) & NUMBER_WORDS):
            err(lineno, "distance_cm given but no number said")
    if intent == "edit" and "distance_cm" not in slots and slots.get("action") == "move":
        if re.search(r"\d", text):
            err(lineno, "move with a digit in text but no distance_cm")

    # known scene names
    if intent in KNOWN_NAME_INTENTS:
        for k in ("name", "other"):
            v = slots.get(k)
            if not isinstance(v, str):
                continue
            if v not in known_set:
                if "typo" not in tags:
                    err(lineno, f"{k}={v!r} not a known scene (tag typo if misspelt)")
                elif not difflib.get_close_matches(v, known, n=1, cutoff=0.7):
                    err(lineno, f"{k}={v!r} tagged typo but not close to any known scene")
    if intent == "similarity" and "other" in slots and isinstance(slots.get("name"), str):
        i, j = ntext.find(slots["name"]), ntext.find(slots["other"])
        if i >= 0 and j >= 0 and i > j:
            err(lineno, "similarity: name must be the scene said first")
    if intent == "rename" and slots.get("name") == slots.get("new_name"):
        err(lineno, "rename: new_name equals name")

    intents[intent] += 1
    styles[style] += 1
    table[intent][style] += 1
    for t in other_tags:
        extra[t] += 1

# ---------------------------------------------------------------- totals
if n < MIN_LINES:
    errors.append(f"only {n} lines, need {MIN_LINES}")
for it, m in MIN_INTENT.items():
    if intents[it] < m:
        errors.append(f"intent {it}: {intents[it]} < {m}")
for s in STYLES:
    if styles[s] < MIN_PER_STYLE:
        errors.append(f"style {s}: {styles[s]} < {MIN_PER_STYLE}")
if extra["near_miss"] < MIN_NEAR_MISS:
    errors.append(f"near_miss: {extra['near_miss']} < {MIN_NEAR_MISS}")
for a in ACTIONS:
    if actions[a] == 0:
        errors.append(f"edit action {a} never used")

# ---------------------------------------------------------------- report
print(f"lines: {n}   known scenes: {len(known)}")
print("\nper intent:")
for it in MIN_INTENT:
    print(f"  {it:<14}{intents[it]:>4}  (min {MIN_INTENT[it]})")
print("\nper style:")
for s in STYLES:
    print(f"  {s:<14}{styles[s]:>4}")
print("\nintent x style:")
print("  " + " " * 14 + "".join(f"{s[:6]:>8}" for s in STYLES))
for it in MIN_INTENT:
    print(f"  {it:<14}" + "".join(f"{table[it][s]:>8}" for s in STYLES))
print("\nedit actions: " + ", ".join(f"{a}={actions[a]}" for a in sorted(ACTIONS)))
print("extra tags:   " + ", ".join(f"{t}={extra[t]}" for t in sorted(EXTRA_TAGS)))

if errors:
    print(f"\n{len(errors)} error(s):")
    for e in errors:
        print("  " + e)
    sys.exit(1)
print("\nOK")
