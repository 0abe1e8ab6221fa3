"""Fixed-length 100 Hz history windows (row 0 oldest, row -1 newest)."""

import numpy as np


class HistoryWindow:
    """A ring buffer stored twice over, so the latest window is always one contiguous slice.

    `push` writes one row in O(1) without allocating; `window` returns a float32 copy.
    """

    def __init__(self, length: int, width: int):
        if length < 1:
            raise ValueError(f"history window length must be >= 1, got {length}")
        self.length = length
        self._buffer = np.zeros((2 * length, width), dtype=np.float32)
        self._next = 0

    def fill(self, row: np.ndarray) -> None:
        """Start a new history holding `row` everywhere (an episode's first sample)."""
        self._buffer[:] = row
        self._next = 0

    def push(self, row: np.ndarray) -> None:
        self._buffer[self._next] = row
        self._buffer[self._next + self.length] = row
        self._next = (self._next + 1) % self.length

    def push_rows(self, rows: np.ndarray) -> None:
        for row in rows:
            self.push(row)

    def window(self) -> np.ndarray:
        return self._buffer[self._next : self._next + self.length].copy()
