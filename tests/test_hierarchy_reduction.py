"""The reduced hierarchy view, on hand-built cases with degrees worked out by hand."""

from __future__ import annotations

import pytest

from scenechat.reasoner import chain_degree, reduced


def test_a_crisp_chain_hides_the_shortcut() -> None:
    full = {("A", "B"): 1.0, ("B", "C"): 1.0, ("A", "C"): 1.0}
    assert reduced(full) == {("A", "B"): 1.0, ("B", "C"): 1.0}


def test_a_weaker_chain_keeps_the_shortcut() -> None:
    """A -> B .9 and B -> C .8 guarantee only .9 + .8 - 1 = .7 < .75 for A -> C."""
    full = {("A", "B"): 0.9, ("B", "C"): 0.8, ("A", "C"): 0.75}
    assert chain_degree(0.9, 0.8) == pytest.approx(0.7)
    assert reduced(full) == full


def test_a_chain_at_exactly_the_direct_degree_explains_it() -> None:
    full = {("A", "B"): 0.9, ("B", "C"): 0.8, ("A", "C"): 0.7}
    assert reduced(full) == {("A", "B"): 0.9, ("B", "C"): 0.8}


def test_the_papers_hierarchy_keeps_every_edge() -> None:
    """Scene2 -> Scene3 (3/7) then Scene3 -> Scene1 (1) guarantees 3/7 < 1 for Scene2 -> Scene1."""
    full = {
        ("Scene2", "Scene1"): 1.0,
        ("Scene3", "Scene1"): 1.0,
        ("Scene2", "Scene3"): 3 / 7,
        ("Scene3", "Scene2"): 2 / 3,
    }
    assert reduced(full) == full


def test_two_paths_and_a_diamond() -> None:
    """D under B and C, both under A at 1: D -> A is explained (through B or C) and hidden."""
    full = {
        ("D", "B"): 1.0,
        ("D", "C"): 0.6,
        ("B", "A"): 1.0,
        ("C", "A"): 1.0,
        ("D", "A"): 1.0,
    }
    assert reduced(full) == {("D", "B"): 1.0, ("D", "C"): 0.6, ("B", "A"): 1.0, ("C", "A"): 1.0}


def test_classes_that_subsume_each_other_stay_connected() -> None:
    """B and C are equivalent (1 both ways) and both under A: one A edge must stay shown."""
    full = {("B", "C"): 1.0, ("C", "B"): 1.0, ("B", "A"): 1.0, ("C", "A"): 1.0}
    shown = reduced(full)
    assert ("B", "C") in shown
    assert ("C", "B") in shown
    assert len([p for p in shown if p[1] == "A"]) == 1
