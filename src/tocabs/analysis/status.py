"""How an analysis ended: a run's :class:`Status` (returned) and :class:`SimulationError` (raised).

A dynamic run that cannot go on stops, keeps every output computed so far and says why in its
status: ``result.status.outcome`` is an :class:`Outcome`; for a failure ``result.status.failure``
is a :class:`Failure`, whose message says what to try. ``str(status)`` is the text written in the
results file's ``status`` attribute: "completed", "failed at t=... s: reason", "interrupted at t=... s:
stopped by a signal (Ctrl-C: SIGINT, or SIGTERM)", or, in the file of a run still going (or killed),
"incomplete: ...".

A failure with no results to keep is raised instead, as :class:`SimulationError` (for instance
:class:`tocabs.SteadyStateError`, a subclass, when a run that starts from the steady state has none).
Bad arguments raise TypeError or ValueError before any work, bad model values
:class:`tocabs.ModelError`, bad case files :class:`tocabs.case.CaseError`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

from tocabs.core.stepper import CONSTRAINT_BLOWUP, DRIFT_LIMIT, NONFINITE, STEP_TOO_SMALL


class Outcome(Enum):
    """How a run ended."""

    COMPLETED = "completed"  # every output step was computed
    FAILED = "failed"  # the run could not go on: the status's failure says why and what to try
    INTERRUPTED = "interrupted"  # by SIGINT (Ctrl-C) or SIGTERM; simulate(system, initial=result.final_state)
    # starts a new run from where it stopped (its clock and schedules at t = 0)
    INCOMPLETE = "incomplete"  # the file of a run still going, or of one killed or crashed: rerun to finish


class Failure(Enum):
    """Why a run failed; each value is the message, which says what to try."""

    NONFINITE = "the state became non-finite (NaN or infinite); try a smaller step or tolerance"
    STEP_TOO_SMALL = (
        "the step fell below 1e-10 s; the motion is too violent or stiff to follow: look for jumps in "
        "the inputs (speed, heading, pay-out rate, tow-point motion) and for links far shorter than their neighbours"
    )
    CONSTRAINT_BLOWUP = (
        f"link lengths drifted by more than {DRIFT_LIMIT:.0%} within one step (constraint blow-up); reduce the step"
    )
    CONTROLLER = "a controller raised an exception; its name, the time and its message follow"
    OUTPUT = "the results file could not be written (disk full?); the path and the reason follow"


FAILURE_BY_CODE = {
    NONFINITE: Failure.NONFINITE,
    STEP_TOO_SMALL: Failure.STEP_TOO_SMALL,
    CONSTRAINT_BLOWUP: Failure.CONSTRAINT_BLOWUP,
}  # the stepper's integer status codes (tocabs.core.stepper) that end a run
INTERRUPTED_REASON = "stopped by a signal (Ctrl-C: SIGINT, or SIGTERM)"
INCOMPLETE_REASON = "the run stopped without finishing (killed or crashed)"


@dataclass(frozen=True)
class Status:
    """How a run ended: ``outcome``; ``time`` (s) where it stopped (None when completed); ``reason``,
    the text after the time ("" when completed); ``failure`` (a :class:`Failure`) when it failed.

    Build one with :meth:`completed`, :meth:`failed`, :meth:`from_code`, :meth:`interrupted` or
    :meth:`incomplete`. ``str(status)`` is the text of the results' ``status`` attribute.
    """

    outcome: Outcome
    time: float | None = None
    reason: str = ""
    failure: Failure | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.outcome, Outcome):
            raise TypeError(f"outcome: got {self.outcome!r}, expected a tocabs.analysis.status.Outcome")
        timed = self.outcome is not Outcome.COMPLETED
        if timed != (self.time is not None and math.isfinite(self.time)):
            expected = "a finite time in s" if timed else "None for a completed run"
            raise ValueError(f"time: got {self.time!r}, expected {expected}")
        if (self.failure is not None) != (self.outcome is Outcome.FAILED):
            raise ValueError(f"failure: got {self.failure!r}, expected a Failure exactly when the run failed")

    @classmethod
    def completed(cls) -> Status:
        return cls(Outcome.COMPLETED)

    @classmethod
    def failed(cls, time: float, failure: Failure, detail: str = "") -> Status:
        """Failed at ``time`` s for ``failure``; ``detail`` replaces the failure's message in the reason
        (a controller's name and error)."""
        return cls(Outcome.FAILED, float(time), detail or failure.value, failure)

    @classmethod
    def from_code(cls, code: int, time: float) -> Status:
        """Failed at ``time`` s with the stepper's status ``code`` (a key of FAILURE_BY_CODE)."""
        return cls.failed(time, FAILURE_BY_CODE[code])

    @classmethod
    def interrupted(cls, time: float) -> Status:
        return cls(Outcome.INTERRUPTED, float(time), INTERRUPTED_REASON)

    @classmethod
    def incomplete(cls, time: float) -> Status:
        """The status of a results file while the run goes on: every output up to ``time`` s is in it."""
        return cls(Outcome.INCOMPLETE, float(time), INCOMPLETE_REASON)

    @property
    def ok(self) -> bool:
        """True when the run completed."""
        return self.outcome is Outcome.COMPLETED

    def __str__(self) -> str:
        if self.outcome is Outcome.COMPLETED:
            return "completed"
        if self.outcome is Outcome.INCOMPLETE:
            return f"incomplete: {self.reason} after the output at t={self.time:g} s"
        return f"{self.outcome.value} at t={self.time:.6g} s: {self.reason}"


class SimulationError(RuntimeError):
    """An analysis failed at run time with no results to keep, so it raises rather than returns a
    status. ``time``: when (s), where it happened during a run, else None."""

    def __init__(self, message: str, time: float | None = None) -> None:
        self.time = time
        super().__init__(message)
