"""Every turn's latency at 1,000 learned scenes, from the `ms` each turn reports.

A memory of 1,000 typical scenes (bench/workload.py) plus the paper's three, then the tour's
kinds of utterance against it, many times over: recognise, similarity, explain, what is missing,
relations, list, describe, locate, teach, widen, rename, forget, undo, help, typos. Target:
every turn within 100 ms. Then the table turns (describe, locate) on a frame of 1,000 objects
grounded from geometry, where each relation has a million degrees to choose from. Also the
time from starting `scenechat` to its first prompt (target 1.5 s), in a new process with the
recording on, as a person starts it.
"""

from __future__ import annotations

import os
import pty
import select
import statistics
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path
from typing import Any

from bench import workload
from bench.m1 import geometry_frame
from bench.timing import percentile, print_table
from scenechat.dialogue import DialogueManager
from scenechat.grounding import demo_frame
from scenechat.memory import IN_MEMORY, SceneMemory

ROUNDS = 20
UTTERANCES = (
    "what is this?",
    "is this a Scene2?",
    "why?",
    "why not Scene3?",
    "what would make this a Scene3?",
    "how alike are Scene2 and Scene3?",
    "whta is this",
    "what do you know?",
    "what do you see?",
    "where is the book?",
    "what is left of D?",
    "what is near the books?",
    "help",
)
CROWDED_OBJECTS = 1000
TABLE_UTTERANCES = (
    "what do you see?",
    "where is o5?",
    "what is left of o5?",
    "what is near the type3s?",
    "where is the type3 near o9?",
)
TARGET_MS = 100.0
FIRST_PROMPT_TARGET_S = 1.5
TERMINAL_PROMPT_TARGET_S = 0.5
"""On a real terminal the first prompt should show within this (issue: people noticed 1 s)."""


def run(
    *, scenes: int = 1000, rounds: int = ROUNDS, crowded_objects: int = CROWDED_OBJECTS
) -> dict[str, Any]:
    memory = SceneMemory.open(IN_MEMORY)
    memory.learn_many(
        (f"s{i}", s) for i, s in enumerate(workload.scenes(scenes, kind="typical", seed=5))
    )
    manager = DialogueManager(memory, frame=demo_frame("S1"))
    for k in (1, 2, 3):
        manager.handle(f"show scene {k}")
        manager.handle(f"this is Scene{k}")
    by_intent: dict[str, list[float]] = defaultdict(list)
    for round_ in range(rounds):
        manager.handle(f"show scene {round_ % 3 + 1}")
        for utterance in UTTERANCES:
            turn = manager.handle(utterance)
            by_intent[turn.intent].append(turn.ms)
        for utterance in (
            f"this is a table {round_}",
            f"rename table {round_} to desk {round_}",
            f"forget desk {round_}",
            "undo",
            "show scene 1",
            "this is Scene2",
            "yes",
            "undo",
        ):
            turn = manager.handle(utterance)
            by_intent[turn.intent].append(turn.ms)
    rows = [
        [intent, len(ms), statistics.median(ms), percentile(ms, 0.95), max(ms)]
        for intent, ms in sorted(by_intent.items())
    ]
    worst = max(max(ms) for ms in by_intent.values())
    crowded = _crowded_table(crowded_objects)
    first_prompt, first_answer = _first_prompt_and_answer_s()
    on_terminal = _first_prompt_on_terminal_s()
    on_new_machine = _first_prompt_on_terminal_s(fresh_cache=True)
    turns = sum(len(v) for v in by_intent.values())
    print_table(
        f"Turn latency at {len(memory)} learned scenes ({turns} turns; ms as each turn reports)",
        ["intent", "turns", "median", "p95", "max"],
        rows,
    )
    print(
        f"  slowest turn {worst:.2f} ms (target {TARGET_MS:.0f} ms); first prompt after "
        f"{first_prompt:.2f} s on a pipe, {on_terminal:.2f} s on a terminal, "
        f"{on_new_machine:.2f} s on a terminal with no trained weights cached yet (target "
        f"{FIRST_PROMPT_TARGET_S} s; {TERMINAL_PROMPT_TARGET_S} s on a terminal); an "
        f"utterance typed at once answered {first_answer:.2f} s after start (it waits for the "
        "reader to be built)"
    )
    print_table(
        f"Table turns on {crowded_objects} objects from geometry (ms as each turn reports)",
        ["utterance", "intent", "median", "max"],
        [[u, r["intent"], r["median_ms"], r["max_ms"]] for u, r in crowded.items()],
    )
    worst = max(worst, *(r["max_ms"] for r in crowded.values()))
    return {
        "scenes": len(memory),
        "by_intent": {
            r[0]: {"turns": r[1], "median_ms": r[2], "p95_ms": r[3], "max_ms": r[4]} for r in rows
        },
        "crowded_table": crowded,
        "slowest_turn_ms": worst,
        "first_prompt_s": first_prompt,
        "first_prompt_on_terminal_s": on_terminal,
        "first_prompt_on_terminal_no_cache_s": on_new_machine,
        "first_answer_s": first_answer,
        "targets_met": worst <= TARGET_MS
        and first_prompt <= FIRST_PROMPT_TARGET_S
        and max(on_terminal, on_new_machine) <= TERMINAL_PROMPT_TARGET_S,
    }


def _crowded_table(objects: int) -> dict[str, dict[str, Any]]:
    manager = DialogueManager(
        SceneMemory.open(IN_MEMORY), frame=geometry_frame(objects, seed=objects)
    )
    results = {}
    for utterance in TABLE_UTTERANCES:
        turns = [manager.handle(utterance) for _ in range(5)]
        ms = [t.ms for t in turns]
        results[utterance] = {
            "intent": turns[0].intent,
            "median_ms": statistics.median(ms),
            "max_ms": max(ms),
        }
    return results


def _first_prompt_on_terminal_s(*, runs: int = 3, fresh_cache: bool = False) -> float:
    """Seconds from starting `scenechat` on a pseudo-terminal (prompt_toolkit's line editor,
    the recording on) until its prompt shows; the median of `runs` starts. With
    `fresh_cache`, each start finds no trained weights (as on a new machine) and trains them
    on its warm-up thread while the prompt is drawn."""
    script = Path(sys.executable).with_name("scenechat")
    samples = []
    for _ in range(runs):
        with tempfile.TemporaryDirectory() as home:
            leader, follower = pty.openpty()
            environment = {**os.environ, "SCENECHAT_HOME": home, "TERM": "xterm",
                           "PROMPT_TOOLKIT_NO_CPR": "1"}  # fmt: skip
            if fresh_cache:
                environment["SCENECHAT_CACHE_DIR"] = f"{home}/cache"
            started = time.perf_counter()
            process = subprocess.Popen(
                [str(script), "--memory", ":memory:", "--record", f"{home}/s.rrd"],
                stdin=follower, stdout=follower, stderr=follower, env=environment,
                close_fds=True,
            )  # fmt: skip
            os.close(follower)
            seen = b""
            while b"you>" not in seen and time.perf_counter() - started < 30:
                ready, _, _ = select.select([leader], [], [], 1.0)
                if ready:
                    seen += os.read(leader, 4096)
            samples.append(time.perf_counter() - started)
            os.write(leader, b"quit\r")
            process.wait(timeout=60)
            os.close(leader)
    return statistics.median(samples)


def _first_prompt_and_answer_s() -> tuple[float, float]:
    """Seconds from starting `scenechat` (recording on) until its prompt is printed, and until
    it has answered an utterance typed as soon as the prompt showed: the prompt does not wait
    for the reader to be built, the answer does."""
    script = Path(sys.executable).with_name("scenechat")
    with tempfile.TemporaryDirectory() as home:
        started = time.perf_counter()
        process = subprocess.Popen(
            [str(script), "--memory", ":memory:", "--record", f"{home}/s.rrd"],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
        )
        assert process.stdin is not None
        assert process.stdout is not None
        seen = ""
        while "you> " not in seen:
            seen += process.stdout.read(1)
        prompt_s = time.perf_counter() - started
        process.stdin.write("help\n")
        process.stdin.flush()
        while seen.count("you> ") < 2:
            seen += process.stdout.read(1)
        answer_s = time.perf_counter() - started
        process.communicate("quit\n", timeout=60)
    return prompt_s, answer_s
