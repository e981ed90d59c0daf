"""The records and array layouts shared by the compiled loops and their Python drivers (no numba here).

Every compiled entry point takes a few records instead of a long list of
positional arguments:

- :class:`Scheme`: the constants of a run, built once from the
  configuration (:func:`sph1d.engine.scheme.scheme_record`), every integer
  code checked there against its registry;
- :class:`Ends`: the positions and velocities of the two ends at one time;
- the EOS parameters at one time (a float64 array, :mod:`sph1d.sph.eos`);
- the arrays, as a plain tuple that the compiled code turns back into the
  named tuple of its kind (``FusedWork(*work)`` of sph.fused, ``BlockWork``
  of sph.substeps): numba dispatches a plain tuple several times faster
  than a named one.

The rows of the two-dimensional arrays and the slots of the reports have
names here; nothing else indexes them by number.  (numba pitfall: inside a
``prange`` loop, write through a named tuple's field only in a called
function, never as ``A.Q[k, i] = ...`` in the loop body itself: the write is
lost.  Every parallel loop here calls a stage function.)
"""

from __future__ import annotations

from dataclasses import fields
from typing import NamedTuple


from sph1d.config import SPHSection


#: The [sph] parameters the loops read by name, P.alpha, P.beta, ...: every float of the section
#: (its docs in sph1d.config), so that a new parameter is a field there and its use in sph.physics.
SPH_PARAMETERS = tuple(f.name for f in fields(SPHSection) if f.type in ("float", float))

Scheme = NamedTuple("Scheme", [
    ("nu", int),  # symmetry index 0, 1, 2
    ("kernel", int),  # names.KERNELS code
    ("formulation", int),  # names.FORMULATIONS code
    ("viscosity", int),  # names.VISCOSITIES code
    ("energy", int),  # names.ENERGIES code
    ("switch", int),  # names.SWITCHES code
    ("integrator", int),  # names.INTEGRATORS code (the fused step: euler or leapfrog)
    ("eos", int),  # names.EOS code
    ("uses_energy", bool),  # False if P does not depend on E (E is then set to c^2)
    ("courant", float),  # Courant number of the signal-speed and compression limits
    ("force_factor", float),  # factor of the acceleration limit
    ("left", int),  # ghost kind of the left end (NO_GHOSTS, MIRROR, PERIODIC)
    ("right", int),  # ghost kind of the right end
    ("centre", bool),  # the left end is the symmetry centre
    ("vector", bool),  # sum the pairs offset-major (SIMD); False: the gather loops
    ("chunk", int),  # block time steps: particles per chunk
    *((name, float) for name in SPH_PARAMETERS),  # alpha, beta, eta, axis_factor, xsph, h_factor, ...
])
Scheme.__doc__ = """The constants of one run, as the compiled loops see them (built by sph1d.engine.scheme.SPHScheme)."""


class Ends(NamedTuple):
    """Where the two ends are and how fast they move, at one time."""

    x_left: float
    u_left: float
    x_right: float
    u_right: float


# ghost kinds of an end (sph.ghosts)
NO_GHOSTS = 0  # the symmetry centre, or a free (vacuum) end
MIRROR = 1  # a wall or a piston
PERIODIC = 2

# rows of a state array S: the fields of ParticleState, in its order
SR, SU, SE, SRHO, SP, SC, SM, SH, SS = range(9)
STATE_ROWS = ("r", "u", "e", "rho", "p", "c", "m", "h", "s")
# rows of a rates array Q (QRHO: the SPH estimate of drho/dt, eq. 2, also under summation density); the
# compatible energy update (sph.energy = "compatible", sph.fused) adds: QS, the coefficient s_i of u_i in de_i
# (sum_j s_ij); QEO, QEK: de_i of the next opening kick, QEO + (its centred-velocity shift) QEK; QKL, QKR:
# m_i (du_i + s_i) due to each end's ghosts (how the ghost power moves with u_i)
QRHO, QU, QE, QX, QV, QPL, QPR, QS, QEO, QEK, QKL, QKR = range(12)
RATE_ROWS = ("compression", "du", "de", "drift", "vsig", "power_left", "power_right",
             "de_du", "de_open", "de_kick", "kick_left", "kick_right")
# rows of the packed, ghost-extended array X (left ghosts, the real particles, right ghosts)
XR, XU, XRHO, XP, XC, XH, XM, XA, XRNU, XW, XMU, XE, XS = range(13)
NX = 13  # ... r, u, rho, p, c, h, m, a = p / rho^2, r^nu, w = r^nu u, mu = m / r^nu, e, s (the viscosity switch)
# rows of the half-step array H of the leapfrog
HU, HE = range(2)  # u and e after the opening kick
# rows of the time-step limits T, in the order of the criteria
LIMITS = ("signal speed", "acceleration", "compression")
TSIG, TACC, TCOMP = range(3)

# what a compiled step returns
OK = 0
GROW = 1  # more ghosts than X has room for: reallocate and call again
SUSPECT = 2  # a cheap check failed: the Python driver finds and reports it
WALL_TOO_CLOSE = 3  # nu > 0: the image of a particle in an inner wall falls at r <= 0
COLLAPSE = 4  # block steps: a time step below the floor
# the cheap checks, as bits of a flag word
NOT_FINITE = 1
NOT_POSITIVE = 2
NEGATIVE_ENERGY = 4
NOT_ORDERED = 8

# slots of the report of the fused step (the powers of the ghosts at the velocities of the rates; the compatible
# update: the power of the closing kick, and how the next opening kick's power grows with its step)
(POWER_LEFT, POWER_RIGHT, GHOSTS_LEFT, GHOSTS_RIGHT,
 DT_SIGNAL, AT_SIGNAL, DT_FORCE, AT_FORCE, DT_COMPRESSION, AT_COMPRESSION,
 CLOSE_LEFT, CLOSE_RIGHT, KICK_LEFT, KICK_RIGHT, OFFSETS_NEEDED) = range(15)
STEP_REPORT = 15
LIMIT_SLOTS = DT_SIGNAL  # the limits: (dt, particle) per criterion of LIMITS from here on


# rows of the per-chunk integers C of the block steps
CT0, CT1, CTB, CLEV = range(4)  # step start, step end, drift base (ticks), level
# rows of the per-particle drift D of the block steps
DR, DV = range(2)  # position at the drift base tick, drift velocity u_half + XSPH drift

# slots of the report of a block substep
(NEXT_TICK, ACTIVE, COLLAPSED_AT, WORK_LEFT, WORK_RIGHT, NEED_LEFT, NEED_RIGHT, RING, FINEST) = range(9)
SUBSTEP_REPORT = 9
# slots of the totals of a batch of substeps
(LAST_TICK, SUBSTEPS, UPDATES, TOTAL_LEFT, TOTAL_RIGHT, FINEST_LEVEL, LAST_RING) = range(7)
BATCH_TOTALS = 7


class Clock(NamedTuple):
    """Where a block substep stands: tick, tick length, top step, floor on dt, ring width."""

    tau: int  # the tick of this substep
    dtick: float  # the length of a tick
    delta: float  # the top step (2**LEVELS ticks)
    dt_floor: float  # a smaller step is a collapse
    ring: int  # width of the rings around the active chunks, in chunks
