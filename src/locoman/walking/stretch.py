"""A stretch of samples of the pattern generator, computed at once: the CoM and ZMP arrays of
consecutive samples and the phase of each."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from locoman.walking.preview_run import PreviewRun
from locoman.walking.schedule import Phase

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Stretch:
    """Samples ``k[0] ... k[-1]`` of one ZMP reference (arrays read-only).

    Attributes:
        k: (n,) sample indices.
        com, com_velocity, com_acceleration: (n, 3) [m, m/s, m/s²]; z is the CoM height.
        zmp_ref, zmp: (n, 2) the reference and the cart-table ZMP [m].
        phase: (n,) index in ``phases`` of each sample's phase.
        phases: the schedule.
        state: (n, 4, 2) the closed loop's states (see `preview_run`).
    """

    k: NDArray[np.int_]
    com: FloatArray
    com_velocity: FloatArray
    com_acceleration: FloatArray
    zmp_ref: FloatArray
    zmp: FloatArray
    phase: NDArray[np.intp]
    phases: tuple[Phase, ...]
    state: FloatArray


def compute_stretch(
    run: PreviewRun,
    phases: tuple[Phase, ...],
    *,
    k0: int,
    s0: FloatArray,
    ticks: int,
    first_phase: int,
    com_height: float,
) -> Stretch:
    """The samples k0 ... k0 + ticks from the state ``s0`` (4, 2) at k0, in ``phases`` from
    ``first_phase`` (the phase of k0) on, the CoM at ``com_height`` [m]."""
    k = np.arange(k0, k0 + ticks + 1)
    s = run.states(k0, s0, ticks)
    n = len(k)
    planar = np.zeros((3, n, 3))
    planar[:, :, :2] = s[:, :3].transpose(1, 0, 2)
    planar[0, :, 2] = com_height
    lag = float(run.zmp_row[2])
    zmp = s[:, 0] + lag * s[:, 2]
    zref = run.zref[np.minimum(k - run.zbase, run.last)]
    starts = np.array([phase.start for phase in phases])
    phase = np.maximum(np.searchsorted(starts, k, side="right") - 1, first_phase)
    for array in (planar, zmp, zref, s):
        array.flags.writeable = False
    return Stretch(k, planar[0], planar[1], planar[2], zref, zmp, phase, phases, s)
