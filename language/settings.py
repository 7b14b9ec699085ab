"""The reader's settings: the thresholds that decide when it asks, and the weights of what it
found, read from reader.toml beside the language rather than written into the code."""

from __future__ import annotations

import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib import resources
from typing import Any

from scenechat.language.errors import LanguageSourceError


@dataclass(frozen=True, slots=True, kw_only=True)
class ReaderSettings:
    """See reader.toml for what each one means and how it was chosen."""

    ask_below: float = 0.45
    confirm_below: float = 0.8
    close_readings: float = 0.12
    unknown_below: float = 0.22
    nothing_below: float = 0.15
    swap_above: float = 0.15
    template_bonus: float = 0.2
    temperature: float = 0.07
    evidence_floor: float = 0.35
    evidence_full: float = 0.7
    linear_weight: float = 0.4
    known_name_score: float = 70.0
    unknown_thing_cost: float = 0.4
    about_learned: Mapping[str, float] = field(default_factory=dict)

    @classmethod
    def parse(cls, text: str) -> ReaderSettings:
        """Settings from reader.toml's text: every key known, every number a number."""
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as error:
            raise LanguageSourceError(f"reader.toml: not TOML ({error})") from error
        values: dict[str, Any] = {}
        for section in ("gating", "scoring"):
            for key, value in data.get(section, {}).items():
                if key not in cls.__dataclass_fields__ or not isinstance(value, int | float):
                    raise LanguageSourceError(
                        f"reader.toml: [{section}] {key} = {value!r} is no setting of the reader"
                    )
                values[key] = float(value)
        values["about_learned"] = {
            str(k): float(v) for k, v in data.get("about_learned", {}).items()
        }
        return cls(**values)

    @classmethod
    def shipped(cls) -> ReaderSettings:
        text = resources.files("scenechat.language").joinpath("reader.toml").read_text("utf-8")
        return cls.parse(text)
