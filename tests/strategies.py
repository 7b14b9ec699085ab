"""Hypothesis strategies shared by the property tests: counts, shoulders, classes, scenes."""

from __future__ import annotations

from hypothesis import strategies as st

from scenechat.reasoner import SceneClass, SceneIndividual, Shoulder

FEATURES = ("hasBookRight", "hasBookLeft", "hasCupRight", "hasCupLeft", "hasPenNear")

counts = st.floats(min_value=0.0, max_value=20.0, allow_nan=False, allow_infinity=False)
positive_counts = st.floats(min_value=0.01, max_value=20.0, allow_nan=False)
fuzziness = st.floats(min_value=0.05, max_value=1.0, allow_nan=False)
degrees = st.floats(min_value=0.0, max_value=1.0, allow_nan=False)


@st.composite
def shoulders(draw: st.DrawFn, *, allow_steps: bool = True) -> Shoulder:
    """Any valid shoulder, including fuzzyDL's degenerate steps (a == b) when allowed."""
    upper = draw(positive_counts)
    if allow_steps and draw(st.booleans()):
        return Shoulder(upper, upper)
    lower = draw(st.floats(min_value=0.0, max_value=upper, exclude_max=True))
    return Shoulder(lower, upper)


@st.composite
def scene_classes(draw: st.DrawFn, *, allow_steps: bool = True) -> SceneClass:
    names = draw(st.sets(st.sampled_from(FEATURES), min_size=1, max_size=3))
    return SceneClass.of({n: draw(shoulders(allow_steps=allow_steps)) for n in sorted(names)})


@st.composite
def individuals(draw: st.DrawFn, *, min_size: int = 0) -> SceneIndividual:
    names = draw(st.sets(st.sampled_from(FEATURES), min_size=min_size))
    return SceneIndividual.of({n: draw(positive_counts) for n in sorted(names)})


def typed_scenes(
    *, max_objects: int, types: int, max_relations: int
) -> st.SearchStrategy[tuple[list[list[float]], list[list[list[float]]]]]:
    """(type degrees per object, relation matrices) for M1: 1 to `max_objects` objects with
    `types` type degrees each, and 1 to `max_relations` dense n x n relations."""
    return st.integers(min_value=1, max_value=max_objects).flatmap(
        lambda n: st.tuples(
            st.lists(st.lists(degrees, min_size=types, max_size=types), min_size=n, max_size=n),
            st.lists(
                st.lists(st.lists(degrees, min_size=n, max_size=n), min_size=n, max_size=n),
                min_size=1,
                max_size=max_relations,
            ),
        )
    )
