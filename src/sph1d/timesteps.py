"""Individual (block) time steps: the Python driver of :mod:`sph1d.sph.blocks`.

``time.stepping = "block"`` advances chunks of particles on their own
power-of-two steps (second-order kick-drift-kick, neighbouring steps within
a factor 2, slow neighbours woken when a fast one needs it), so that gas at
rest, or far from where something happens, costs next to nothing.  All
particles are synchronised at every output time (and every ``time.dt_max``),
where the state is the same kind of state the global steps produce.

:class:`BlockStepper` holds the arrays; ``advance(t0, t1)`` takes the
particles from a synchronised state at t0 to one at t1 and returns what it
did.  The differences from the global scheme are measured in
``docs/speed.md`` (Sod, Woodward-Colella, Sedov).
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

from sph1d.scheme import Rates, SPHScheme
from sph1d.sph import blocks
from sph1d.sph import step as fused
from sph1d.state import ParticleState

STEPPINGS = ("global", "block")
BATCH = 256  # substeps per compiled call where boundaries and EOS do not depend on time


class BlockError(RuntimeError):
    """A block step that went bad: ``kind`` is 'collapse' or 'check', ``particle`` and ``t`` say where."""

    def __init__(self, kind: str, t: float, particle: int, state: ParticleState):
        super().__init__(kind)
        self.kind = kind
        self.t = t
        self.particle = particle
        self.state = state


@dataclass
class Advance:
    """What one advance did: work of the ghosts, substeps, particle updates, finest level."""

    work_left: float
    work_right: float
    substeps: int
    particle_steps: int
    finest: int


def block_unsupported(scheme: SPHScheme, integrator_name: str) -> str:
    """Why block steps cannot run this scheme ('' if they can)."""
    from sph1d.stepper import fused_unsupported

    if integrator_name != "leapfrog":
        return f"integrator {integrator_name!r} (block steps: leapfrog)"
    return fused_unsupported(scheme, integrator_name)


class BlockStepper:
    """The arrays of the block steps of ``scheme`` for n particles, and the compiled substeps for ``threads`` threads."""

    name = "block"

    def __init__(self, scheme: SPHScheme, n: int, courant: float, force_factor: float, vector: bool = True,
                 chunk: int = blocks.CHUNK, threads: int = 1):
        why = block_unsupported(scheme, "leapfrog")
        if why:
            raise ValueError(f"block time steps do not support {why}")
        self.scheme = scheme
        self.n = n
        self.courant = float(courant)
        self.force_factor = float(force_factor)
        self.vector = bool(vector)
        if chunk < 1:
            raise ValueError(f"time.block_size = {chunk!r} must be >= 1")
        self.chunk = int(chunk)
        self.threads = int(threads)
        if self.threads > 1:  # the chunks' densities and rates side by side
            self._substep, self._run = blocks.block_substep_parallel, blocks.block_run_parallel
        else:
            self._substep, self._run = blocks.block_substep, blocks.block_run
        nc = (n + self.chunk - 1) // self.chunk
        self.S = np.zeros((fused.NS, n))
        self.Q = np.zeros((fused.NQ, n))
        self.H = np.zeros((2, n))
        self.D = np.zeros((2, n))
        self.E = np.zeros((fused.NS, n))
        self.QE = np.zeros((fused.NQ, n))
        self.C = np.zeros((4, nc), dtype=np.int64)
        self.levels = np.zeros(nc, dtype=np.int64)
        self.marks = np.zeros(nc, dtype=np.int64)
        self.out = np.zeros(9)
        self.ring = 1
        self._allocate(64)

    def _allocate(self, ghosts: int) -> None:
        width = self.n + 2 * ghosts
        self.X = np.zeros((fused.NX, width))
        self.reach = np.zeros(width, dtype=np.int64)

    def load(self, state: ParticleState, rates: Rates) -> None:
        """Take a synchronised state and its rates."""
        for row, name in enumerate(("r", "u", "e", "rho", "p", "c", "m", "h")):
            self.S[row] = getattr(state, name)
        for row, name in ((fused.QRHO, "compression"), (fused.QU, "du"), (fused.QE, "de"), (fused.QX, "drift"), (fused.QV, "vsig")):
            self.Q[row] = getattr(rates, name)
        self.Q[fused.QPL] = 0.0
        self.Q[fused.QPR] = 0.0
        self.E[:] = self.S

    def state(self, t: float) -> ParticleState:
        """The particles as they are now (synchronised after ``advance``; views of the arrays)."""
        return ParticleState(t, *self.S)

    def rates(self) -> Rates:
        Q = self.Q
        return Rates(np.zeros(self.n), Q[fused.QU], Q[fused.QE], Q[fused.QX], Q[fused.QV], Q[fused.QRHO],
                     float(Q[fused.QPL].sum()), float(Q[fused.QPR].sum()))

    def _raise_for(self, status: int, t: float) -> None:
        """Raise for a substep that did not end well."""
        if status == blocks.WALL_TOO_CLOSE:
            raise ValueError(
                f"the inner wall at r = {self.scheme.left.position(t):g} is too close to the axis for mirror ghosts "
                f"(an image falls at r <= 0); use r_min = 0 with boundaries.left = 'centre'"
            )
        if status == blocks.COLLAPSE:
            raise BlockError("collapse", t, int(self.out[2]), self.current_state(t))
        if status == blocks.SUSPECT:
            raise BlockError("check", t, -1, self.current_state(t))

    def current_state(self, t: float) -> ParticleState:
        """A copy of the particles where the last substep saw them (for error messages)."""
        state = ParticleState(t, *self.S.copy())
        marked = np.repeat(self.marks > 0, self.chunk)[: self.n]
        state.r[marked] = self.E[fused.SR][marked]
        return state

    def advance(self, t0: float, t1: float, dt_floor: float, on_substep=None) -> Advance:
        """From the synchronised state at t0 to the one at t1 (one top step of 2**LEVELS ticks)."""
        scheme = self.scheme
        left, right, eos = scheme.left, scheme.right, scheme.eos
        delta = t1 - t0
        dtick = delta / float(1 << blocks.LEVELS)
        finest = blocks.start_levels(0, dtick, delta, self.S, self.Q, self.H, self.D, self.C, self.levels,
                                     self.courant, self.force_factor, self.n, self.chunk)
        if finest > blocks.LEVELS:
            c = int(np.argmax(self.levels))
            raise BlockError("collapse", t0, c * self.chunk, self.state(t0))
        end = 1 << blocks.LEVELS
        tau = int(self.C[blocks.CT1].min())
        if self.threads > 1:
            numba.set_num_threads(self.threads)
        work_left = work_right = 0.0
        substeps = particle_steps = 0
        previous = 0
        if not (left.moving or right.moving or eos.name == "isothermal"):
            # nothing depends on time but the particles: batches of substeps in one compiled call
            return self._advance_in_batches(t0, t1, tau, end, dtick, delta, dt_floor, finest, on_substep)
        while True:
            t = t1 if tau == end else t0 + tau * dtick
            while True:
                status = self._substep(
                    tau, dtick, delta, dt_floor, self.S, self.Q, self.H, self.D, self.C, self.E, self.QE,
                    self.X, self.reach, self.levels, self.marks, self.out,
                    scheme.nu, scheme.kernel, scheme.formulation, self.vector, scheme.h_factor * 2.0,
                    scheme.alpha, scheme.beta, scheme.eta, scheme.axis_factor, scheme.xsph, eos.uses_energy,
                    left.ghosts, left.name == "centre", left.position(t), left.velocity(t),
                    right.ghosts, right.position(t), right.velocity(t),
                    eos.code, eos.params(t), self.courant, self.force_factor, self.ring, self.chunk,
                )
                if status != blocks.GROW:
                    break
                self._allocate(int(max(self.out[5], self.out[6]) * 1.5) + 16)
            out = self.out
            self._raise_for(status, t)
            self.ring = max(1, int(out[7]))
            substeps += 1
            particle_steps += int(out[1])
            work_left += out[3]
            work_right += out[4]
            if on_substep is not None:
                on_substep(self.state(t), (tau - previous) * dtick, substeps)
            previous = tau
            finest = max(finest, int(out[8]))
            if tau == end:
                break
            tau = int(out[0])
        return Advance(work_left, work_right, substeps, particle_steps, finest)

    def _advance_in_batches(self, t0, t1, tau, end, dtick, delta, dt_floor, finest, on_substep) -> Advance:
        """advance() in batches of BATCH substeps (walls, centre, free ends; an EOS without c(t))."""
        scheme = self.scheme
        left, right, eos = scheme.left, scheme.right, scheme.eos
        acc = np.zeros(7)
        work_left = work_right = 0.0
        substeps = particle_steps = 0
        previous = 0
        while True:
            status = self._run(
                BATCH, tau, end, dtick, delta, dt_floor, self.S, self.Q, self.H, self.D, self.C, self.E, self.QE,
                self.X, self.reach, self.levels, self.marks, self.out, acc,
                scheme.nu, scheme.kernel, scheme.formulation, self.vector, scheme.h_factor * 2.0,
                scheme.alpha, scheme.beta, scheme.eta, scheme.axis_factor, scheme.xsph, eos.uses_energy,
                left.ghosts, left.name == "centre", left.position(t0), left.velocity(t0),
                right.ghosts, right.position(t0), right.velocity(t0),
                eos.code, eos.params(t0), self.courant, self.force_factor, self.ring, self.chunk,
            )
            substeps += int(acc[1])
            particle_steps += int(acc[2])
            work_left += acc[3]
            work_right += acc[4]
            finest = max(finest, int(acc[5]))
            if acc[1] > 0:
                self.ring = int(acc[6])
            last = int(acc[0])
            t = t1 if last == end else t0 + last * dtick
            if status == blocks.GROW:  # more room for ghosts, then this substep again
                self._allocate(int(max(self.out[5], self.out[6]) * 1.5) + 16)
                tau = last
                continue
            self._raise_for(status, t)
            if on_substep is not None and acc[1] > 0:
                on_substep(self.state(t), (last - previous) * dtick, substeps)
            previous = last
            if last == end:
                return Advance(work_left, work_right, substeps, particle_steps, finest)
            tau = int(self.out[0])
