"""Stroke paths of the capitals the scripted human writes in WritingAssist.

Each letter is a few strokes (pen-down polylines) in letter units: u to the writer's right, v up the page,
the letter's cap height 1. Only straight-line capitals: the human moves along each edge as one
minimum-jerk segment and stops at the corners, as people do writing block capitals.

One letter is held out of all training (`HELD_OUT_LETTER`): default sampling draws from
`TRAINING_LETTERS`, and evaluation asks for the held-out one explicitly.
"""

from collections.abc import Iterable

import numpy as np

Stroke = tuple[tuple[float, float], ...]

LETTERS: dict[str, tuple[Stroke, ...]] = {
    "A": (((0.0, 0.0), (0.35, 1.0), (0.7, 0.0)), ((0.175, 0.5), (0.525, 0.5))),
    "E": (((0.6, 1.0), (0.0, 1.0), (0.0, 0.0), (0.6, 0.0)), ((0.0, 0.5), (0.45, 0.5))),
    "F": (((0.6, 1.0), (0.0, 1.0), (0.0, 0.0)), ((0.0, 0.5), (0.45, 0.5))),
    "H": (((0.0, 1.0), (0.0, 0.0)), ((0.6, 1.0), (0.6, 0.0)), ((0.0, 0.5), (0.6, 0.5))),
    "I": (((0.3, 1.0), (0.3, 0.0)), ((0.1, 1.0), (0.5, 1.0)), ((0.1, 0.0), (0.5, 0.0))),
    "K": (((0.0, 1.0), (0.0, 0.0)), ((0.6, 1.0), (0.0, 0.4)), ((0.2, 0.6), (0.6, 0.0))),
    "L": (((0.0, 1.0), (0.0, 0.0), (0.55, 0.0)),),
    "M": (((0.0, 0.0), (0.0, 1.0), (0.35, 0.4), (0.7, 1.0), (0.7, 0.0)),),
    "N": (((0.0, 0.0), (0.0, 1.0), (0.6, 0.0), (0.6, 1.0)),),
    "T": (((0.0, 1.0), (0.6, 1.0)), ((0.3, 1.0), (0.3, 0.0))),
    "V": (((0.0, 1.0), (0.35, 0.0), (0.7, 1.0)),),
    "W": (((0.0, 1.0), (0.2, 0.0), (0.4, 0.6), (0.6, 0.0), (0.8, 1.0)),),
    "X": (((0.0, 1.0), (0.6, 0.0)), ((0.6, 1.0), (0.0, 0.0))),
    "Y": (((0.0, 1.0), (0.3, 0.5), (0.6, 1.0)), ((0.3, 0.5), (0.3, 0.0))),
    "Z": (((0.0, 1.0), (0.6, 1.0), (0.0, 0.0), (0.6, 0.0)),),
}

HELD_OUT_LETTER = "K"  # never drawn unless asked for: the unseen-letter evaluation
TRAINING_LETTERS = tuple(sorted(set(LETTERS) - {HELD_OUT_LETTER}))


def check_letters(letters: str | Iterable[str] | None) -> tuple[str, ...]:
    """The letters to draw from: None means `TRAINING_LETTERS`; anything else must be known capitals."""
    if letters is None:
        return TRAINING_LETTERS
    chosen = tuple(dict.fromkeys(letters))
    unknown = [letter for letter in chosen if letter not in LETTERS]
    if not chosen or unknown:
        raise ValueError(
            f"unknown letter(s) {unknown or chosen!r}; valid letters: {''.join(sorted(LETTERS))} "
            f"({HELD_OUT_LETTER!r} is held out of the default {''.join(TRAINING_LETTERS)!r})"
        )
    return chosen


def letter_width(letter: str) -> float:
    """Width in letter units (cap height 1)."""
    return max(u for stroke in LETTERS[letter] for u, _ in stroke)


def lay_out(letter: str, origin: np.ndarray, right: np.ndarray, up: np.ndarray, height: float) -> list[np.ndarray]:
    """The letter's strokes as (n, 3) polylines: letter point (u, v) -> origin + height * (u right + v up)."""
    right, up = np.asarray(right, dtype=float), np.asarray(up, dtype=float)
    return [
        np.array([origin + height * (u * right + v * up) for u, v in stroke]) for stroke in LETTERS[letter]
    ]
