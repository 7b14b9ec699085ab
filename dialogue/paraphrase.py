"""How the robot says what it took a request to mean, when it asks before acting.

"Do you want me to learn this as 'tea corner', or to compare it with 'tea table'?" needs a
short phrase for each reading; it names the slots as the person said them.
"""

from __future__ import annotations

from collections.abc import Callable

from scenechat.dialogue.replies import place_words
from scenechat.language import Request


def what_it_would_do(request: Request) -> str:
    """ "learn this as 'tea corner'": the reading, as the object of "Do you want me to ..."."""
    if request.intent in _ABOUT_SCENES:
        return _about_scenes(request)
    phrase = _PHRASED.get(request.intent)
    if phrase is not None:
        return phrase(request)
    return _SLOTLESS.get(request.intent, "do that")


def _check(request: Request) -> str:
    place = place_words(request.relation or "near")
    return f"check whether the {request.object} is {place} the {request.landmark}"


def _describe(request: Request) -> str:
    return f"tell you about the {request.object}" if request.object else "describe the table"


_ABOUT_SCENES = frozenset({"teach", "similarity", "explain", "forget", "rename"})


def _about_scenes(request: Request) -> str:
    name, other, new = (repr(s or "") for s in (request.name, request.other, request.new_name))
    if request.intent == "similarity":
        return f"compare {name} with {other}" if request.other else f"compare this with {name}"
    if request.intent == "explain":
        if request.missing:
            return f"say what this lacks to be {name}"
        return f"explain why this is or is not {name}" if request.name else "explain my answer"
    return {
        "teach": f"learn this as {name}",
        "forget": f"forget the scene {name}",
        "rename": f"rename {name} to {new}",
    }[request.intent]


_SLOTLESS = {
    "recognise": "tell you what this scene is",
    "describe": "describe the table",
    "list": "list the scenes I know",
    "undo": "undo the last change",
    "help": "tell you what I understand",
    "quit": "end our conversation",
    "confidence": "say how sure I am",
}


def _locate(request: Request) -> str:
    if request.region and not request.object:
        return f"tell you what is on the {request.region} of the table"
    if request.object:
        return f"find the {request.object}"
    place = place_words(request.relation or "near")
    return f"tell you what is {place} the {request.landmark}"


def _edit(request: Request) -> str:
    simple = {
        "show": f"show the paper's scene {request.scene_number}",
        "put": f"put a {request.object} on the demo table",
        "remove": f"take the {request.object} off the demo table",
        "swap": f"swap the {request.object}"
        + (f" and the {request.landmark}" if request.landmark else ""),
    }
    if request.action in simple:
        return simple[request.action]
    if request.landmark:
        place = place_words(request.relation or "near")
        return f"move the {request.object} {place} the {request.landmark}"
    if request.direction:
        return f"move the {request.object} {request.direction}"
    return f"move the {request.object}"


_PHRASED: dict[str, Callable[[Request], str]] = {
    "locate": _locate,
    "edit": _edit,
    "check": _check,
    "describe": _describe,
    "correct": lambda r: f"call the scene I just learned {r.new_name!r} instead",
    "deny": lambda _: "learn what this is instead",
}
