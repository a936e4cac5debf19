"""The latest seconds of a run, kept while it streams to disk: what the figures show."""

from __future__ import annotations

from collections import deque

from gaitsim.simulate.result import Result


class Window:
    """The chunks that cover the last ``seconds`` of a run (a few chunks more at most)."""

    def __init__(self, seconds: float):
        self.seconds = seconds
        self.parts: deque[Result] = deque()

    def add(self, chunk: Result) -> None:
        if not len(chunk.t):
            return
        self.parts.append(chunk)
        while len(self.parts) > 1 and chunk.t[-1] - self.parts[1].t[0] >= self.seconds:
            self.parts.popleft()

    def result(self, run: dict) -> Result:
        """The kept samples as one result, with the run's status."""
        return Result.joined(list(self.parts), **run)
