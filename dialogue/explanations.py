"""Why a scene has the degree it has in a class, feature by feature, in words.

Recognition is the min over the class's features of its shoulder at the scene's count, so the
degree is decided by the weakest feature: the explanation names it first, with what the class
needs (its apex, and the count at or below which it gives 0), what the scene has, and the
degree that gives; then whatever else falls short; then what is met.
"""

from __future__ import annotations

from dataclasses import dataclass

from scenechat.dialogue import replies
from scenechat.reasoner import SceneClass, SceneIndividual, Shoulder


@dataclass(frozen=True, slots=True)
class FeatureCheck:
    feature: str
    shoulder: Shoulder
    count: float
    degree: float

    def needs(self) -> str:
        text = f"{self.feature} {replies.degree_text(self.shoulder.upper)} or more"
        if self.shoulder.lower < self.shoulder.upper:
            text += f" (nothing at {replies.degree_text(self.shoulder.lower)} or less)"
        return text

    def has(self) -> str:
        return "none" if self.count == 0.0 else replies.degree_text(self.count)


def checks(scene_class: SceneClass, scene: SceneIndividual) -> list[FeatureCheck]:
    """Every feature of the class against the scene, weakest first; among equally weak ones
    those the scene lacks altogether first, as the plainest reason."""
    found = [FeatureCheck(f, s, scene.value(f), s(scene.value(f))) for f, s in scene_class.items()]
    return sorted(found, key=lambda c: (c.degree, c.count > 0.0, c.feature))


def explanation(name: str, scene_class: SceneClass, scene: SceneIndividual, degree: float) -> str:
    found = checks(scene_class, scene)
    short = [c for c in found if c.degree < 1.0]
    met = [c for c in found if c.degree >= 1.0]
    head = f"This scene is {replies.graded(name, degree)}"
    if not short:
        return (
            f"{head} because it has everything {name!r} needs: "
            + "; ".join(
                f"{c.feature} {c.has()} (needs {replies.degree_text(c.shoulder.upper)})"
                for c in met
            )
            + "."
        )
    weakest = short[0]
    text = (
        f"{head} because of {weakest.feature}: {name!r} needs {weakest.needs()}, and this "
        f"scene has {weakest.has()}, which gives {replies.degree_text(weakest.degree)}."
    )
    if len(short) > 1:
        text += (
            " Also short: "
            + "; ".join(
                f"{c.feature} has {c.has()} of {replies.degree_text(c.shoulder.upper)} "
                f"({replies.degree_text(c.degree)})"
                for c in short[1:]
            )
            + "."
        )
    if met:
        text += " Met: " + ", ".join(c.feature for c in met) + "."
    return text


def what_is_missing(
    name: str, scene_class: SceneClass, scene: SceneIndividual, degree: float, *, threshold: float
) -> str:
    if degree >= threshold:
        return f"Nothing: this already is {replies.graded(name, degree)}."
    short = [c for c in checks(scene_class, scene) if c.degree < threshold]
    wanted = [
        f"{c.feature} {replies.degree_text(c.shoulder.upper)} or more (it has {c.has()})"
        for c in short
    ]
    return f"To be {name!r} this scene would need {replies.joined(wanted)}."
