#!/usr/bin/env python3
"""Validate the held-out scenechat NLU corpus (dev.jsonl, test.jsonl)."""
import json, os, re, sys
from collections import Counter

HERE = os.path.dirname(os.path.abspath(__file__))
INTENTS = {"teach", "recognise", "similarity", "explain", "describe", "locate", "list",
           "forget", "rename", "undo", "edit", "help", "quit", "yes", "no", "out_of_domain"}
RELATIONS = {"right_of", "left_of", "in_front_of", "behind", "above", "below", "near"}
DIRECTIONS = {"left", "right", "forward", "back", "up", "down"}
TAGS = {"typo", "british", "american", "contraction", "polite", "hedge", "question",
        "command", "long_name", "tricky", "ood"}
ALLOWED = {  # intent -> (required keys, optional keys)
    "teach": ({"name"}, set()),
    "similarity": ({"name"}, {"other"}),
    "explain": (set(), {"name"}),
    "locate": (set(), {"object", "relation", "landmark"}),
    "forget": ({"name"}, set()),
    "rename": ({"name", "new_name"}, set()),
    "edit": ({"action"}, {"scene_number", "object", "relation", "landmark", "direction", "distance_cm"}),
}
EDIT_KEYS = {
    "show": ({"scene_number"}, set()),
    "put": ({"object"}, {"relation", "landmark"}),
    "move": ({"object"}, {"direction", "distance_cm", "relation", "landmark"}),
    "remove": ({"object"}, set()),
}
ARTICLES = {"the", "a", "an", "my", "our", "this", "that", "please", "so", "about", "scene", "kindly"}
MIN_TEST = {"edit": 40, "locate": 30, "teach": 35, "recognise": 35, "similarity": 35,
            "out_of_domain": 70}

known = set(json.load(open(os.path.join(HERE, "known_scenes.json"), encoding="utf-8")))
errors = []

def err(fn, i, msg):
    errors.append(f"{fn}:{i}: {msg}")

def check_keys(fn, i, slots, req, opt):
    keys = set(slots)
    if not req <= keys:
        err(fn, i, f"missing slot(s) {req - keys}")
    if keys - req - opt:
        err(fn, i, f"unexpected slot(s) {keys - req - opt}")

def load(fn):
    rows = []
    with open(os.path.join(HERE, fn), encoding="utf-8") as fh:
        for i, line in enumerate(fh, 1):
            try:
                e = json.loads(line)
            except json.JSONDecodeError as ex:
                err(fn, i, f"bad json: {ex}"); continue
            rows.append((i, e))
    return rows

def validate(fn, rows):
    for i, e in rows:
        if set(e) != {"text", "intent", "slots", "tags"}:
            err(fn, i, f"keys {set(e)}")
        text, intent, slots, tags = e.get("text"), e.get("intent"), e.get("slots"), e.get("tags")
        if not isinstance(text, str) or not text.strip():
            err(fn, i, "empty text"); continue
        if intent not in INTENTS:
            err(fn, i, f"unknown intent {intent}"); continue
        if not isinstance(slots, dict) or not isinstance(tags, list):
            err(fn, i, "slots/tags type"); continue
        if set(tags) - TAGS:
            err(fn, i, f"unknown tags {set(tags) - TAGS}")
        req, opt = ALLOWED.get(intent, (set(), set()))
        check_keys(fn, i, slots, req, opt)
        if intent == "locate":
            k = set(slots)
            if k not in ({"object"}, {"relation", "landmark"}):
                err(fn, i, f"locate needs object or relation+landmark, got {k}")
        if intent == "edit":
            act = slots.get("action")
            if act not in EDIT_KEYS:
                err(fn, i, f"bad edit action {act}")
            else:
                r2, o2 = EDIT_KEYS[act]
                check_keys(fn, i, {k: v for k, v in slots.items() if k != "action"}, r2, o2)
                if act == "move" and ("direction" in slots) == ("relation" in slots):
                    err(fn, i, "move needs exactly one of direction / relation")
                if "distance_cm" in slots and "direction" not in slots:
                    err(fn, i, "distance_cm without direction")
        if ("relation" in slots) != ("landmark" in slots):
            err(fn, i, "relation and landmark must come together")
        if "relation" in slots and slots["relation"] not in RELATIONS:
            err(fn, i, f"bad relation {slots['relation']}")
        if "direction" in slots and slots["direction"] not in DIRECTIONS:
            err(fn, i, f"bad direction {slots['direction']}")
        if "scene_number" in slots:
            v = slots["scene_number"]
            if type(v) is not int or v not in (1, 2, 3):
                err(fn, i, f"bad scene_number {v!r}")
        if "distance_cm" in slots:
            v = slots["distance_cm"]
            if type(v) not in (int, float) or v <= 0:
                err(fn, i, f"bad distance_cm {v!r}")
        low = re.sub(r"\s+", " ", text.lower().replace("'", "'"))
        for k, v in slots.items():
            if k in ("action", "relation", "direction", "scene_number", "distance_cm"):
                continue
            if not isinstance(v, str) or v != v.strip().lower() or "  " in v or not v:
                err(fn, i, f"slot {k}={v!r} not normalised")
                continue
            if re.search(r"[.,!?;:\"]$", v):
                err(fn, i, f"slot {k}={v!r} trailing punctuation")
            if v.split()[0] in ARTICLES:
                err(fn, i, f"slot {k}={v!r} starts with article/filler")
            if v not in low:
                err(fn, i, f"slot {k}={v!r} not found in text")
        for k in ("name", "other"):
            if intent in ("similarity", "explain", "forget", "rename") and k in slots:
                if slots[k] not in known and "typo" not in tags:
                    err(fn, i, f"{k}={slots[k]!r} not in known_scenes.json (and not tagged typo)")
        if intent == "out_of_domain" and slots:
            err(fn, i, "ood with slots")

dev, test = load("dev.jsonl"), load("test.jsonl")
validate("dev.jsonl", dev)
validate("test.jsonl", test)

norm = lambda s: re.sub(r"[^a-z0-9]+", " ", s.lower()).strip()
for fn, rows in (("dev.jsonl", dev), ("test.jsonl", test)):
    c = Counter(norm(e["text"]) for _, e in rows)
    for tx, k in c.items():
        if k > 1:
            errors.append(f"{fn}: duplicate text {tx!r} x{k}")
shared = {norm(e["text"]) for _, e in dev} & {norm(e["text"]) for _, e in test}
for tx in sorted(shared):
    errors.append(f"text shared by dev and test (after normalising case/punctuation): {tx!r}")

cdev = Counter(e["intent"] for _, e in dev)
ctest = Counter(e["intent"] for _, e in test)
if set(cdev) != INTENTS:
    errors.append(f"dev missing intents {INTENTS - set(cdev)}")
for it in INTENTS:
    need = MIN_TEST.get(it, 15)
    if ctest[it] < need:
        errors.append(f"test: {it} has {ctest[it]} < {need}")
if len(test) < 460:
    errors.append(f"test has {len(test)} < 460 lines")
acts = Counter(e["slots"]["action"] for _, e in test if e["intent"] == "edit")
if set(acts) != set(EDIT_KEYS):
    errors.append(f"test edit actions missing: {set(EDIT_KEYS) - set(acts)}")
lforms = Counter("object" if "object" in e["slots"] else "relation"
                 for _, e in test if e["intent"] == "locate")
if len(lforms) < 2:
    errors.append("test locate lacks one of the two forms")

print(f"{'intent':15s} {'dev':>5s} {'test':>5s}")
for it in sorted(INTENTS):
    print(f"{it:15s} {cdev[it]:5d} {ctest[it]:5d}")
print(f"{'TOTAL':15s} {len(dev):5d} {len(test):5d}")
print("test edit actions:", dict(acts), " test locate forms:", dict(lforms))
tagc = Counter(t for _, e in dev + test for t in e["tags"])
print("tags (both files):", dict(sorted(tagc.items())))
if errors:
    print(f"\n{len(errors)} problem(s):")
    for m in errors:
        print("  " + m)
    sys.exit(1)
print("\nOK: all checks passed")
