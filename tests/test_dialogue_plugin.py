"""The pytest plugin that turns dialogue files into tests, run on a file that fails."""

from __future__ import annotations

import pytest

pytest_plugins = ["pytester"]


def test_a_failing_dialogue_shows_line_expectation_and_reply(pytester: pytest.Pytester) -> None:
    pytester.makefile(
        ".dialogue",
        wrong="what is this?\n< This is a kitchen\nhelp\n< I understand:\n",
    )
    result = pytester.runpytest()  # the plugin comes with scenechat (entry point)
    result.assert_outcomes(failed=1)
    result.stdout.fnmatch_lines(
        [
            "*wrong.dialogue:2: expected the reply to 'what is this?' to contain*",
            "*'This is a kitchen'*",
            "*the reply was: \"I don't know any scenes yet.*",
        ]
    )


def test_a_passing_dialogue_is_one_passing_test(pytester: pytest.Pytester) -> None:
    pytester.makefile(".dialogue", right="this is a desk\n< I learned 'desk'\n")
    result = pytester.runpytest()  # the plugin comes with scenechat (entry point)
    result.assert_outcomes(passed=1)
