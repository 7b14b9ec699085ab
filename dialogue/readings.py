"""How the robot says what it took a request to mean, when it asks before acting.

"Do you want me to learn this as 'tea corner', or to compare it with 'tea table'?" needs a
short phrase for each reading; it names the slots as the person said them.
"""

from __future__ import annotations

from scenechat.language.request import Request


def what_it_would_do(request: Request) -> str:
    """ "learn this as 'tea corner'": the reading, as the object of "Do you want me to ..."."""
    if request.intent in _ABOUT_SCENES:
        return _about_scenes(request)
    if request.intent == "locate":
        return _locate(request)
    if request.intent == "edit":
        return _edit(request)
    return _SLOTLESS.get(request.intent, "do that")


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
}


def _locate(request: Request) -> str:
    if request.object:
        return f"find the {request.object}"
    place = (request.relation or "near").replace("_", " ")
    return f"tell you what is {place} the {request.landmark}"


def _edit(request: Request) -> str:
    if request.action == "show":
        return f"show the paper's scene {request.scene_number}"
    if request.action == "put":
        return f"put a {request.object} on the demo table"
    if request.action == "remove":
        return f"take the {request.object} off the demo table"
    return f"move the {request.object}"
