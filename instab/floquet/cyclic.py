"""Floquet multipliers of a cyclically symmetric system: modal form, split by phase index, over a fraction of the period.

A system with N identical sectors (a planetary gear's N equally spaced planets) has a symmetry operator ``R``
(``R^N = I``, commuting with M, G and K0); a mode of phase index d satisfies ``R u = e^{j 2 pi d / N} u``
(Wang & Parker 2021 Eq. 39). :func:`phase_index_blocks` splits the mean system into one block per d and
:func:`cyclic_modes` gives modes pure in d from those blocks.

**Modal form.** With the retained modes' A-normalized state vectors ``phi_k = [j w_k u_k; u_k]`` and their
conjugates (Wang & Parker 2021 Eqs. 31-34; ``(phi_l, A phi_k) = delta_lk``, ``(phi_l, B phi_k) = -j w_l delta_lk``),
``x = sum_a y_a v_a`` over ``v = [phi_1..phi_r, conj(phi_1)..conj(phi_r)]`` turns Eq. (31) into

    y_a' = j W_a y_a + eps j W_a sum_b conj(z_a)^T dK(t) z_b y_b,    W = (w, -w),  z = (u, conj u),

exact when every mode is kept, a Galerkin truncation otherwise (the retained band; check it by widening).

**Damping.** With a viscous damping matrix C (``M q'' + (G + C) q' + K q = 0``) Eq. (31) reads
``A x' + B x = -[C q' + eps dK q; 0]`` for ``x = [q'; q]``, ``A = diag(M, K0)``, ``B = [[G, K0], [-K0, 0]]``.
Projecting on ``conj(v_a)`` (``(v_a, A v_b) = delta_ab``, ``(v_a, B v_b) = -j W_a delta_ab``) with
``conj(v_a)^T [f; 0] = conj(j W_a z_a)^T f = -j W_a conj(z_a)^T f`` and ``q' = sum_b j W_b z_b y_b`` adds

    y_a' += j W_a conj(z_a)^T C (j W_b z_b) y_b = -W_a W_b conj(z_a)^T C z_b y_b,

the stiffness coupling's ``j W_a conj(z_a)^T (.) z_b`` with ``C`` times the velocity factor ``j W_b`` of column b.
The diagonal is the decay rate of each mode, ``W_a^2 conj(z_a)^T C z_a``: ``zeta_k w_k`` for modal damping of a
non-gyroscopic mode (``u^T M u = 1 / (2 w^2)``, ``C u = 2 zeta w M u``). The block is in general not diagonal
(Rayleigh ``alpha M + beta K0`` on gyroscopic modes, whose A-orthogonality ``W_a W_b conj(z_a)^T M z_b +
conj(z_a)^T K0 z_b = delta_ab`` does not make either term diagonal alone). When ``C R = R C`` (``R`` orthogonal),
``conj(z_a)^T C z_b = e^{j 2 pi (delta_b - delta_a) / N} conj(z_a)^T C z_b``, so C couples equal phase indices
only, like a harmonic L = 0: the phase-index structure below holds unchanged. The trace of the modal system is
``-sum_a W_a^2 conj(z_a)^T C z_a`` (``-tr(M^-1 C)`` when every mode is kept), the Liouville check's rate.

**Phase-index structure.** Column ``a`` has phase index ``delta_a`` (d of u_k, N - d of conj u_k; Eq. 39). With
the mesh phases of Eqs. (25)-(26) the L-th harmonic couples ``delta_b`` only to ``delta_a = delta_b + s L (mod N)``
with ``s = rotation * Z_r (mod N)`` (the planet sum of Eq. 42). So:

* ``s = 0`` (in-phase, Z_r/N integer): the system splits into N independent blocks, one per delta; blocks delta and
  N - delta are complex conjugates, so only ``delta <= N/2`` are integrated.
* ``gcd(s, N) = 1`` (sequential phasing): rotating by one planet and shifting time by ``T/N`` is a symmetry,
  ``J(t + T/N) = P J(t) P^-1`` with ``P = diag(e^{j 2 pi delta'_a / N})``, ``delta' = a delta`` (mod N), ``a s = 1``
  (mod N) (an allowed entry of harmonic L gains ``e^{j 2 pi L / N} = e^{j 2 pi (delta'_a - delta'_b)/N}``). Hence
  ``Phi(T) = (P^-1 Psi)^N`` with ``Psi = Phi(T/N)``: the multipliers are the N-th powers of the eigenvalues of
  ``P^-1 Psi``, one integration over a fifth of the period for five planets.
* otherwise the full modal system over T.

The integrator is the core's Gauss-Legendre Magnus scheme (:class:`instab.floquet.Magnus`, its step control)
applied to these first-order blocks; a mesh stiffness is a sum of rank-one springs, so a block's fluctuation has
low rank (:mod:`instab.floquet.lowrank`), and where the block's mean generator is diagonal (no damping matrix) the
steps run in its interaction picture (:mod:`instab.floquet.interaction`): two thin products per step.

**Hamiltonian form.** Without damping the modal system is ``y' = j W (I + eps Z^H dK(t) Z) y`` with ``Z^H dK Z``
Hermitian (``dK(t)`` is real symmetric), so it conserves ``y^H W^-1 y`` whatever the frequencies and shapes of its
columns; the Gauss-Legendre collocation conserves quadratic invariants (Hairer, Lubich & Wanner, Geometric Numerical
Integration, 2nd ed., Thm. IV.2.2), so its maps do to round-off, and so does the diagonal unitary ``P^-1``. In the
real coordinates ``(p, q)`` of a self-conjugate block the form is ``[[0, D], [-D, 0]]``, ``D = diag(1 / w)``: the
scaled map ``D^1/2 Q D^-1/2`` is symplectic, its multipliers come in reciprocal pairs, and its eigenvalues come from
the half-size problem of :mod:`instab.floquet.symplectic`. A complex block conserves the indefinite Hermitian form
``diag(1 / W)`` only: a multiplier on the unit circle is its own partner ``1 / conj(mu)``, so there is no half-size
problem, and its eigenvalues stay LAPACK's (the in-phase blocks are small). The static-correction Ritz columns
(:mod:`instab.floquet.static`) enter the stiffness coupling like modes, ``j W_a conj(z_a)^T dK z_b``. With their own
velocity parts in the left factor instead (``-conj(v_a)^T dK z_b``, the Galerkin projection of Eq. 31 on their
span; ``v_a`` differs from ``j w_a z_a`` by 10-18 % in the main job's gyroscopic blocks) the system is not
Hamiltonian: its maps miss the form by 4e-7. The growth rates of the two differ by at most 4e-7 of their value on
the main job's window (Cases I and II, band 16, 60 points at eps_0 / 2 and 1.5 eps_0, undamped, with modal and with
Rayleigh damping; measured), with the same verdicts. The damping block keeps their velocity parts, which carry the
dissipation.

**As a monodromy method.** :class:`CyclicSymmetryMethod` plugs the engine into :func:`instab.floquet.monodromy`,
:func:`instab.stability_chart` and :func:`instab.refine_boundaries`. With every mode of the system kept (from
``R``, or a complete mode list) the modal form is exact and the modal monodromy is mapped back to the state
``x = [q; q']`` (``x = X y``, ``X = [Z; j W Z]``); with a band of retained modes it is a Galerkin truncation,
available as modal multipliers and Floquet vectors only (:meth:`CyclicSymmetryMethod.modal_floquet`).
"""

from __future__ import annotations

import hashlib
import math
import pickle
from collections import OrderedDict
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla

from ..modal import Modes
from .interaction import InteractionPicture, interaction_picture
from .lowrank import LowRankFluctuation, low_rank_fluctuation
from .methods import Magnus
from .result import FloquetResult
from .symplectic import reciprocal_pair_defect, symplectic_eigvals

__all__ = ["CyclicModalFloquet", "CyclicSymmetryMethod", "PhaseBlock", "check_damping_matrix", "cyclic_modal_floquet",
           "cyclic_modes", "phase_index_blocks"]


@dataclass(frozen=True, eq=False)
class PhaseBlock:
    """The system restricted to phase index d: ``q = Q_d p`` with ``Q_d`` orthonormal eigenvectors of R."""

    d: int
    basis: np.ndarray  # (n_dof, n_d) complex, orthonormal columns
    M: np.ndarray
    G: np.ndarray
    K0: np.ndarray


def phase_index_blocks(system, R: np.ndarray, n_planets: int) -> list[PhaseBlock]:
    """Split M, G, K0 into N Hermitian blocks, one per phase index d (exact when R is a symmetry).

    The union of the block spectra is the spectrum of the full mean system.
    """
    lam, Q = np.linalg.eig(R)
    d = np.mod(np.rint(np.angle(lam) * n_planets / (2 * np.pi)).astype(int), n_planets)
    if np.max(np.abs(lam - np.exp(2j * np.pi * d / n_planets)), initial=0.0) > 1e-8:
        raise ValueError("R is not an N-th root of identity: its eigenvalues are not e^{j 2 pi d / N}")
    blocks = []
    for di in range(n_planets):
        cols = np.flatnonzero(d == di)
        if cols.size == 0:
            continue
        Qd, _ = np.linalg.qr(Q[:, cols])
        blocks.append(PhaseBlock(di, Qd, *(Qd.conj().T @ X @ Qd for X in (system.M, system.G, system.K0))))
    return blocks


def cyclic_modes(system, R, n_planets: int):
    """Modes pure in phase index by construction: the Hermitian pencil of each block of
    :func:`phase_index_blocks` (``omega A phi = j B phi``, ``A = diag(M_d, K_d) > 0``, ``jB`` Hermitian;
    Wang & Parker 2021 Eqs. 31-34). Returns ``omega`` (r,), A-normalized shapes ``U`` (n, r), ``d`` (r,) for the
    positive frequencies of every block (the negative ones are the conjugates of block N - d), ascending.
    """
    ws, us, ds = [], [], []
    for blk in phase_index_blocks(system, R, n_planets):
        n = blk.M.shape[0]
        Z0 = np.zeros((n, n))
        A = np.block([[blk.M, Z0], [Z0, blk.K0]])
        jB = 1j * np.block([[blk.G, blk.K0], [-blk.K0, Z0]])
        om, Phi = sla.eigh(0.5 * (jB + jB.conj().T), 0.5 * (A + A.conj().T))
        pos = om > 0
        ws.append(om[pos])
        us.append(blk.basis @ Phi[n:, pos])
        ds.append(np.full(int(pos.sum()), blk.d))
    omega, U, d = np.concatenate(ws), np.concatenate(us, axis=1), np.concatenate(ds)
    order = np.argsort(omega, kind="stable")
    return omega[order], U[:, order], d[order]


@dataclass(frozen=True, eq=False)
class _Block:
    """One first-order block ``y' = [J0 + eps D(phase)] y`` integrated over ``T / nu``.

    The Magnus scheme sees the phase ``phase = nu w_m t`` running over ``[0, 2 pi]``; ``coeffs`` maps a rate
    ``L / nu`` to the matrix of ``e^{j (L/nu) phase}`` (``L`` negative for the conjugate terms). The block's
    multipliers are the eigenvalues of ``(P^-1 Psi)^nu`` with ``P = diag(phase_factor)``.

    A block that holds every column's conjugate (columns ``c`` and ``c + r``; the sequential-phasing block, and the
    in-phase blocks delta = 0 and N/2) is integrated in real coordinates ``y_k = p_k + j q_k``,
    ``conj(y_k) = p_k - j q_k`` (``y = T xi``): its generator is real, so each step costs real instead of complex
    arithmetic, a quarter of the flops, with the same multipliers. ``T`` is None for a complex block.

    ``low_rank`` factors the fluctuation when its rank is small (:mod:`instab.floquet.lowrank`: a mesh is a
    rank-one spring), so the Magnus exponents cost a fraction of a matrix product.

    ``form_scale`` is set on a real block of an undamped engine: its maps conserve ``[[0, D], [-D, 0]]`` with
    ``D = diag(1 / w)`` (module docstring, *Hamiltonian form*), so ``s_i Q_ij / s_j`` (``s = form_scale``, the
    square root of ``D`` on both halves) is symplectic in the standard form and its eigenvalues come from
    :func:`instab.floquet.symplectic.symplectic_eigvals`.
    """

    columns: np.ndarray
    J0: np.ndarray
    coeffs: dict
    nu: int
    phase_factor: np.ndarray
    rho0: float
    fluct_norm: float
    T: np.ndarray | None = None
    low_rank: LowRankFluctuation | None = None
    interaction: InteractionPicture | None = None
    form_scale: np.ndarray | None = None

    def fluctuation(self, phase):
        phase = np.asarray(phase, dtype=float)
        D = np.zeros(phase.shape + self.J0.shape, dtype=complex)
        for rate, C in self.coeffs.items():
            D += C * np.exp(1j * rate * phase)[..., None, None]
        return D if self.T is None else 2.0 * D.real  # real block: coeffs hold the positive rates only

    def spectral_bound(self, eps=0.0):
        """Bound on ``|eig J(t)|`` (steps of :meth:`instab.floquet.Magnus.n_steps`)."""
        return self.rho0 + np.asarray(eps, dtype=float) * self.fluct_norm

    def unshift(self, Psi):
        """``P^-1 Psi`` in the block's coordinates (done by the interaction picture's last rotation when it has
        one, :func:`_make_block`; nothing to do for ``P = I``)."""
        if (self.interaction is not None and self.interaction.exit_phases is not None) or np.all(self.phase_factor == 1):
            return Psi
        if self.T is None:
            return Psi / self.phase_factor[:, None]
        m = self.phase_factor.size // 2
        c, s = self.phase_factor[:m].real, self.phase_factor[:m].imag  # P^-1: rotate (p_k, q_k) by -theta_k
        out = np.empty_like(Psi)
        out[..., :m, :] = c[:, None] * Psi[..., :m, :] + s[:, None] * Psi[..., m:, :]
        out[..., m:, :] = -s[:, None] * Psi[..., :m, :] + c[:, None] * Psi[..., m:, :]
        return out

    def eigvals(self, Q, structured: bool = True) -> np.ndarray:
        """Eigenvalues of the maps ``Q = P^-1 Psi`` (P, m, m): by the structure-preserving step where the block's
        maps are symplectic (``form_scale``) and ``structured``, else LAPACK's."""
        if structured and self.form_scale is not None:
            return symplectic_eigvals(Q, scale=self.form_scale)
        return np.linalg.eigvals(Q)

    def modal(self, X, right: bool = True):
        """Block-coordinate vectors (``right=False``) or matrices (``right=True``) in the modal coordinates y."""
        if self.T is None:
            return X
        Y = self.T @ X
        return Y @ np.linalg.inv(self.T) if right else Y


def _make_block(cols, J0, coeffs, nu, phase_factor, r):
    """A block on modal columns ``cols``; real coordinates when ``cols`` holds every column's conjugate."""
    cols = np.asarray(cols)
    norm = float(sum(np.linalg.norm(C, 2) for C in coeffs.values()))
    rho0 = float(np.linalg.norm(J0, 2))  # |jW - decay| for a diagonal J0; bounds the damping block's spectrum too
    mode_cols = cols[cols < r]
    if not np.array_equal(np.sort(cols), np.sort(np.concatenate([mode_cols, mode_cols + r]))):
        lr = low_rank_fluctuation(J0, coeffs, real=False)
        pf = np.asarray(phase_factor)
        return _Block(cols, J0, coeffs, int(nu), pf, rho0, norm, low_rank=lr,
                      interaction=interaction_picture(J0, lr, real=False, exit_phases=_exit(1.0 / pf)))
    # y = T xi with xi = (p, q): y_k = p_k + j q_k, conj(y_k) = p_k - j q_k (T / sqrt 2 unitary: same norms)
    order = np.concatenate([np.flatnonzero(cols < r), [int(np.flatnonzero(cols == c + r)[0]) for c in mode_cols]])
    m = mode_cols.size
    eye = np.eye(m)
    T = np.block([[eye, 1j * eye], [eye, -1j * eye]])
    Tinv = 0.5 * np.block([[eye, eye], [-1j * eye, 1j * eye]])

    def real_form(C):
        return Tinv @ C[np.ix_(order, order)] @ T

    J0r = real_form(J0)
    real = {rate: real_form(C) for rate, C in coeffs.items() if rate > 0}
    scale = max(norm, np.abs(J0).max(), np.finfo(float).tiny)
    defect = max([np.abs(J0r.imag).max()] + [np.abs(real_form(coeffs[-rate]) - A.conj()).max()
                                             for rate, A in real.items()]) / scale
    if defect > 1e-9:
        raise ValueError(f"the conjugate columns of a modal block are not conjugate (defect {defect:.3g}): the "
                         "system is not real")
    lr = low_rank_fluctuation(J0r.real, real, real=True)
    pf = np.asarray(phase_factor)[order]
    ip = interaction_picture(J0r.real, lr, real=True, exit_phases=_exit(pf[:m].conj()))  # P^-1 rotates (p_k, q_k) by -theta_k
    # undamped (mean rotations only, no damping block): the Hamiltonian form's scale (module docstring)
    hamiltonian = ip is not None and not np.any(ip.lam.real) and np.all(ip.lam.imag > 0)
    form = np.tile(1.0 / np.sqrt(ip.lam.imag), 2) if hamiltonian else None
    return _Block(cols[order], J0r.real, real, int(nu), pf, rho0, norm, T, lr, ip, form)


def _exit(factors):
    """The interaction picture's exit rotation for ``P^-1`` (None when ``P = I``)."""
    return None if np.all(factors == 1) else factors


@dataclass(frozen=True, eq=False)
class CyclicModalFloquet:
    """Modal, phase-index-split Floquet engine (module docstring). Build with :func:`cyclic_modal_floquet`.

    Attributes
    ----------
    omega : (r,) float
        Retained mode frequencies, rad/s.
    delta : (2r,) int
        Phase index of each modal column (modes, then conjugates).
    shift : int
        ``s`` of the module docstring.
    strategy : str
        ``"blocks"``, ``"shifted"`` or ``"full"``.
    structure_defect : float
        Largest coupling entry that the phase-index structure says is zero, relative to the largest entry.
    n_corrections : int
        The last ``n_corrections`` of the ``r`` columns are static-correction Ritz modes
        (:mod:`instab.floquet.static`), left out of the modal shares (which then sum to the true modes' share).
    """

    omega: np.ndarray
    delta: np.ndarray
    n_planets: int
    shift: int
    strategy: str
    blocks: tuple
    structure_defect: float
    method: Magnus
    n_harmonics: int
    decay_sum: float = 0.0
    n_corrections: int = 0

    @property
    def name(self) -> str:
        extra = f" + {self.n_corrections} static-correction" if self.n_corrections else ""
        steps = self.method.name
        if any(b.interaction is not None for b in self.blocks):  # instab.floquet.interaction: same nodes and counts
            steps += ", Gauss-Legendre collocation in the interaction picture"
        return f"cyclic-modal[{self.strategy}, {self.omega.size - self.n_corrections} modes{extra}]({steps})"

    def _propagators(self, w, e):
        """Per block: ``Q = P^-1 Psi`` over ``T / nu`` for the 1-D points (w, e), and its cost: exponentials
        (``expm``) and matrix products of the block's size (``products``), summed over the points."""
        for blk in self.blocks:
            S = self.method.n_steps(blk, blk.nu * w, max(1, self.n_harmonics // blk.nu), e)
            Psi = np.empty((w.size,) + blk.J0.shape, dtype=blk.J0.dtype)
            cost = {"expm": int(S.sum()), "products": 0.0}
            for count in np.unique(S):
                idx = np.flatnonzero(S == count)
                Psi[idx] = self.method.period_product(blk, blk.nu * w[idx], e[idx], int(count), cost)
            yield blk, blk.unshift(Psi), cost

    def modal_monodromy(self, omega_m, eps) -> np.ndarray:
        """Monodromy in the modal coordinates y (columns: modes, then conjugates), shape ``(P, 2r, 2r)``."""
        w, e = (np.ravel(a) for a in np.broadcast_arrays(np.asarray(omega_m, float), np.asarray(eps, float)))
        r = self.omega.size
        Phi = np.zeros((w.size, 2 * r, 2 * r), dtype=complex)
        for blk, Q, _ in self._propagators(w, e):
            c = blk.columns
            Phi[:, c[:, None], c[None, :]] = blk.modal(np.linalg.matrix_power(Q, blk.nu))
            if self.strategy == "blocks":
                d0 = self.delta[c[0]]
                if (self.n_planets - d0) % self.n_planets != d0:  # conjugate block on the conjugate columns
                    cc = (c + r) % (2 * r)
                    Phi[:, cc[:, None], cc[None, :]] = np.linalg.matrix_power(Q, blk.nu).conj()
        return Phi

    def multipliers(self, omega_m, eps, participation: bool = False, shares: bool = False,
                    structured: bool = True) -> FloquetResult:
        """Floquet multipliers at the points (broadcast), sorted by decreasing modulus.

        The eigenvalues of a block whose maps are symplectic (a real block of an undamped engine, module docstring)
        come from the structure-preserving step (:mod:`instab.floquet.symplectic`: reciprocal pairs exact, half the
        size), unless ``structured`` is False or ``shares`` asks for every eigenvector; the other blocks' from LAPACK.

        Returns a :class:`~instab.floquet.result.FloquetResult` whose ``block`` gives, per multiplier, the phase
        index delta of the block it came from (-1 in the shifted frame, which has a single block);
        ``liouville_defect`` is ``|prod(mu) exp(2 T sum(decay)) - 1|`` (the modal system's trace is ``-2 sum(decay)``; a
        structured block's reciprocal pairs multiply to 1 by construction, so it checks the other blocks);
        ``symplectic_defect``, for an undamped engine (``decay_sum == 0``: a Hamiltonian modal system), is the
        multipliers' departure from a spectrum closed under ``mu -> 1 / conj(mu)``
        (:func:`~instab.floquet.symplectic.reciprocal_pair_defect`; exact by construction on the structured blocks, so
        again a check of the others), None for a damped one. With ``participation`` it holds, per retained mode k, ``|y_k|^2 + |y_k*|^2`` of the
        dominant Floquet vector at t = 0 (A-norm shares summing to 1; Eq. 34), shape ``sweep + (r,)``; with
        ``shares`` those of every Floquet vector, ``sweep + (2r, r)``. ``cost`` holds the exponentials (``expm``) and,
        per block, the matrix products of the block's size (``products``), summed over the points.
        """
        omega_m, eps = np.broadcast_arrays(np.asarray(omega_m, float), np.asarray(eps, float))
        w, e = omega_m.ravel(), eps.ravel()
        r = self.omega.size
        kept = r - self.n_corrections  # shares of the true modes only
        mus, tags, expm = [], [], 0
        best = np.full(w.size, -np.inf)
        share = np.zeros((w.size, kept)) if participation else None
        all_shares = []
        products = []
        for blk, Q, cost in self._propagators(w, e):
            expm += cost["expm"]
            products.append(cost["products"])
            lam, V = np.linalg.eig(Q) if shares else (blk.eigvals(Q, structured), None)
            if shares:
                pv = self._shares(blk, V)
                d0 = self.delta[blk.columns[0]]
                paired = self.strategy == "blocks" and (self.n_planets - d0) % self.n_planets != d0
                all_shares += [pv, pv] if paired else [pv]  # the conjugate block has the same shares
            if participation:
                top = lam[np.arange(w.size), np.argmax(np.abs(lam), axis=-1)]
                upd = np.abs(top) > best
                best = np.where(upd, np.abs(top), best)
                vec = V[np.arange(w.size), :, np.argmax(np.abs(lam), axis=-1)] if shares else \
                    dominant_vector(Q, top)
                share[upd] = self._shares(blk, vec[..., None])[:, 0][upd]
            mu = lam ** blk.nu  # (P^-1 Psi)^nu
            if self.strategy == "blocks":
                d = int(self.delta[blk.columns[0]])
                partner = (self.n_planets - d) % self.n_planets
                tag = [d] * mu.shape[-1]
                if partner != d:  # the conjugate block: conjugate multipliers
                    mu = np.concatenate([mu, mu.conj()], axis=-1)
                    tag += [partner] * (mu.shape[-1] - len(tag))
            else:
                tag = [-1] * mu.shape[-1]
            mus.append(mu)
            tags += tag
        mu = np.concatenate(mus, axis=-1)
        order = np.argsort(-np.abs(mu), axis=-1, kind="stable")
        mu = np.take_along_axis(mu, order, axis=-1)
        tags = np.asarray(tags)[order]
        sh = None
        if shares:
            sh = np.take_along_axis(np.concatenate(all_shares, axis=1), order[..., None], axis=1)
            sh = sh.reshape(omega_m.shape + sh.shape[1:])
        shape = omega_m.shape
        mu = mu.reshape(shape + mu.shape[-1:])
        return FloquetResult(omega_m=omega_m.copy(), eps=eps.copy(), multipliers=mu,
                             liouville_defect=np.abs(np.prod(mu, axis=-1) * np.exp(4 * np.pi * self.decay_sum / omega_m)
                                                     - 1.0),
                             symplectic_defect=reciprocal_pair_defect(mu) if self.decay_sum == 0.0 else None,
                             method=self.name,
                             cost={"expm": expm, "strategy": self.strategy, "products": tuple(products)},
                             block=tags.reshape(shape + mu.shape[-1:]),
                             participation=None if share is None else share.reshape(shape + (kept,)), shares=sh)

    def spectral_radius(self, omega_m, eps) -> np.ndarray:
        return self.multipliers(omega_m, eps).spectral_radius

    def _shares(self, blk, V):
        """A-norm shares ``|y_k|^2 + |y_k*|^2`` of the retained modes in block vectors ``V`` (P, m, k): (P, k, r),
        ``r`` the true modes (static-correction columns count in the total, not as modes)."""
        V = blk.modal(V, right=False)
        pv = np.zeros((V.shape[0], V.shape[-1], self.omega.size))
        np.add.at(np.moveaxis(pv, -1, 0), blk.columns % self.omega.size, np.moveaxis(np.abs(V) ** 2, 1, 0))
        return pv[..., :self.omega.size - self.n_corrections] / pv.sum(axis=-1, keepdims=True)


def dominant_vector(Q, lam, iterations: int = 2) -> np.ndarray:
    """Eigenvectors of the stack ``Q`` (P, m, m) for its eigenvalues ``lam`` (P,), by inverse iteration
    (Golub & Van Loan, Matrix Computations, 4th ed., Sec. 7.6.1): one LU factorization per matrix and a solve per
    iteration instead of all eigenvectors of ``numpy.linalg.eig``. The shift is moved off ``lam`` by
    ``2^-40 |lam|`` so the shifted matrix is not singular to working precision; each iteration shrinks the other
    eigenvectors' parts by ``|lam - shift| / |lam_j - shift|``. Returns unit vectors, shape (P, m)."""
    m = Q.shape[-1]
    shift = lam * (1.0 + 2.0**-40) + np.finfo(float).tiny
    start = 1.0 / np.sqrt(np.arange(1.0, m + 1.0))
    out = np.empty((Q.shape[0], m), dtype=np.result_type(Q, shift))
    for p in range(Q.shape[0]):  # scipy's LU is per matrix: one factorization for all the iterations
        lu = sla.lu_factor(Q[p] - shift[p] * np.eye(m), check_finite=False)
        x = start.astype(out.dtype)
        for _ in range(iterations):
            x = sla.lu_solve(lu, x, check_finite=False)
            x /= np.linalg.norm(x)
        out[p] = x
    return out


def _group_blocks(delta, N, strategy):
    if strategy == "blocks":
        return [np.flatnonzero(delta == d) for d in range(N // 2 + 1) if np.any(delta == d)]
    return [np.arange(delta.size)]


def cyclic_modal_floquet(system, omega, shapes, d, n_planets: int, shift: int, method: Magnus | None = None,
                         structure_tol: float = 1e-8, decay=None, damping=None, velocities=None,
                         n_corrections: int = 0) -> CyclicModalFloquet:
    """Build the engine from a system's retained modes.

    Parameters
    ----------
    system : PeriodicSystem
        Mean matrices and harmonics K_L per unit eps (only the harmonics are used beyond the modes).
    omega, shapes, d : arrays
        Retained modes: frequencies (r,), A-normalized shapes (n_dof, r) (:class:`instab.modal.Modes`), phase
        indices (r,) (pure to ``structure_tol``).
    n_planets : int
    shift : int
        ``rotation * Z_r`` (mod N is taken): how harmonic L moves the phase index (module docstring).
    method : Magnus, optional
        Step control (default order 6, ``h_rho = 0.5``, ``min_steps = 8``).
    structure_tol : float
        Largest relative coupling allowed outside the phase-index pattern (raises ``ValueError`` above it).
    decay : (r,) float, optional
        Modal damping: decay rate ``zeta_k w_k`` (1/s) of each retained mode, ``y_k' = (j w_k - zeta_k w_k) y_k``
        (:mod:`instab.damping`).
    damping : (n_dof, n_dof) real array, optional
        Viscous damping matrix C (e.g. Rayleigh ``alpha M + beta K0``, :func:`instab.damping.rayleigh_damping_matrix`)
        commuting with the symmetry operator; it enters as the block ``-W_a W_b conj(z_a)^T C z_b`` (module
        docstring), on top of ``decay``. Couplings of different phase indices above ``structure_tol`` raise
        ``ValueError`` (C does not commute with R).
    velocities : (n_dof, r) complex, optional
        Velocity parts of the columns' A-normalized state vectors ``[v; z]`` (default ``j w z``, a mode's). Ritz
        vectors of the pencil that are not modes of the system (:mod:`instab.floquet.static`) have their own,
        which enter the damping block ``-conj(v_a)^T C v_b`` (module docstring); the stiffness coupling of every
        column is a mode's, ``j W_a conj(z_a)^T K_L z_b``, which keeps the undamped modal system Hamiltonian
        (module docstring, *Hamiltonian form*).
    n_corrections : int
        How many of the last columns are such Ritz vectors (their share is left out of the modal shares).

    Examples
    --------
    A 3-sector ring of unit masses and springs whose grounding stiffness is modulated in travelling-wave phases
    (sector n lags by ``2 pi n / 3``, shift 1): the split engine (one integration over T/3) and the core's Magnus
    monodromy agree inside the ``w_0 + w_1`` tongue.

    >>> import numpy as np
    >>> from instab import PeriodicSystem, monodromy
    >>> K0 = 3 * np.eye(3) - np.roll(np.eye(3), 1, 0) - np.roll(np.eye(3), -1, 0)
    >>> K1 = 0.25 * np.diag(np.exp(-2j * np.pi * np.arange(3) / 3))
    >>> R = np.roll(np.eye(3), 1, 0)  # sector n -> n + 1
    >>> s = PeriodicSystem(M=np.eye(3), K0=K0, harmonics=(K1,))
    >>> w, U, d = cyclic_modes(s, R, 3)
    >>> w.round(12).tolist(), d.tolist()
    ([1.0, 2.0, 2.0], [0, 1, 2])
    >>> eng = cyclic_modal_floquet(s, w, U, d, 3, shift=1)
    >>> eng.strategy
    'shifted'
    >>> fast, core = eng.multipliers(3.0, 0.3), monodromy(s, 3.0, 0.3)
    >>> bool(fast.spectral_radius > 1.01), bool(np.isclose(fast.spectral_radius, core.spectral_radius, rtol=1e-8))
    (True, True)
    """
    N = int(n_planets)
    s = int(shift) % N
    method = Magnus(order=6, min_steps=8) if method is None else method
    w = np.asarray(omega, float)
    U = np.asarray(shapes)
    r = w.size
    Z = np.concatenate([U, U.conj()], axis=1)
    W = np.concatenate([w, -w])
    V = 1j * W * Z if velocities is None else np.concatenate([velocities, np.conj(velocities)], axis=1)
    delta = np.concatenate([np.mod(d, N), np.mod(-np.asarray(d), N)]).astype(int)
    H = system.n_harmonics
    # C_L[a, b] = j W_a conj(z_a)^T K_L z_b (coefficient of e^{+jL w_m t}), the conjugate part with conj(K_L).
    # The left factor is a mode's j W z for every column (module docstring), so with G_L = Z^H K_L Z that is
    # C_L = j W G_L; and as conj(Z) = Z P (P swaps the two halves),
    # Z^H conj(K_L) Z = conj(P G_L P): the conjugate part costs no product (a real K_L gives C_L itself)
    swap = np.concatenate([np.arange(r, 2 * r), np.arange(r)])
    G = [Z.conj().T @ (KL @ Z) for KL in system.harmonics]
    Cp = [1j * W[:, None] * GL for GL in G]
    Cm = [C if np.isrealobj(KL) else 1j * W[:, None] * GL[np.ix_(swap, swap)].conj()
          for C, GL, KL in zip(Cp, G, system.harmonics)]
    big = max(max(np.abs(C).max() for C in Cp), max(np.abs(C).max() for C in Cm), np.finfo(float).tiny)
    allowed_p = [np.mod(delta[:, None] - delta[None, :] - s * L, N) == 0 for L in range(1, H + 1)]
    allowed_m = [np.mod(delta[:, None] - delta[None, :] + s * L, N) == 0 for L in range(1, H + 1)]
    defect = max(max(np.abs(np.where(a, 0, C)).max() for a, C in zip(allowed_p, Cp)),
                 max(np.abs(np.where(a, 0, C)).max() for a, C in zip(allowed_m, Cm))) / big
    if defect > structure_tol:
        raise ValueError(f"couplings outside the phase-index pattern reach {defect:.3g} of the largest "
                         f"(structure_tol={structure_tol:g}): shift={shift} or the phase indices d do not fit "
                         "this system (mesh phases, rotation direction?)")
    strategy = "blocks" if s == 0 else "shifted" if math.gcd(s, N) == 1 else "full"
    mu = np.zeros(r) if decay is None else np.broadcast_to(np.asarray(decay, float), (r,))
    J0 = np.diag(1j * W - np.concatenate([mu, mu])) + _damping_block(damping, V, delta, structure_tol)
    blocks = []
    if strategy == "shifted":
        dp = np.mod(pow(s, -1, N) * delta, N)  # delta' of each column
        coeffs = {}
        for L in range(1, H + 1):
            coeffs[L / N], coeffs[-L / N] = Cp[L - 1], Cm[L - 1]
        blocks.append(_make_block(np.arange(2 * r), J0, coeffs, N, np.exp(2j * np.pi * dp / N), r))
    else:
        for cols in _group_blocks(delta, N, strategy):
            coeffs = {}
            for L in range(1, H + 1):
                coeffs[float(L)] = Cp[L - 1][np.ix_(cols, cols)]
                coeffs[-float(L)] = Cm[L - 1][np.ix_(cols, cols)]
            blocks.append(_make_block(cols, J0[np.ix_(cols, cols)], coeffs, 1, np.ones(cols.size), r))
    return CyclicModalFloquet(w, delta, N, s, strategy, tuple(blocks), float(defect), method, H,
                              float(-0.5 * np.trace(J0).real), int(n_corrections))


def check_damping_matrix(C, n_dof: int, R=None, tol: float = 1e-8, name: str = "damping") -> np.ndarray:
    """``C`` as a real ``(n_dof, n_dof)`` float array; with ``R``, ``|C R - R C| <= tol |C|`` (else ValueError)."""
    C = np.asarray(C)
    if C.shape != (n_dof, n_dof):
        raise ValueError(f"{name} must be a ({n_dof}, {n_dof}) matrix (one row and column per DOF); got shape "
                         f"{C.shape}")
    if np.iscomplexobj(C) or not np.all(np.isfinite(C)):
        raise ValueError(f"{name} must be a real, finite matrix (a viscous damping matrix C)")
    C = C.astype(float)
    if R is not None:
        defect = np.abs(C @ R - R @ C).max() / max(np.abs(C).max(), np.finfo(float).tiny)
        if defect > tol:
            raise ValueError(f"{name} does not commute with the symmetry operator R (|C R - R C| / |C| = "
                             f"{defect:.3g} > {tol:g}): its modal block would couple phase indices, which the "
                             "cyclic-symmetry split cannot represent")
    return C


def _damping_block(C, V, delta, structure_tol):
    """``D[a, b] = -conj(v_a)^T C v_b`` over the columns' velocity parts ``v = j W z`` (module docstring), zero
    without C; refuses phase-index mixing."""
    if C is None:
        return 0.0
    C = check_damping_matrix(C, V.shape[0])
    D = -(V.conj().T @ C @ V)
    mixed = np.abs(np.where(delta[:, None] == delta[None, :], 0, D)).max(initial=0.0)
    defect = mixed / max(np.abs(D).max(initial=0.0), np.finfo(float).tiny)
    if defect > structure_tol:
        raise ValueError(f"damping couples different phase indices (relative size {defect:.3g} > structure_tol="
                         f"{structure_tol:g}): the damping matrix does not commute with the symmetry operator R")
    return D


#: Engine caches of the methods unpickled in this process (a worker's), by the method's pickled state; the
#: least recently unpickled are dropped beyond :data:`_SHARED_CACHE_METHODS` methods.
_SHARED_CACHES: OrderedDict = OrderedDict()
_SHARED_CACHE_METHODS = 4


def _check_symmetry(system, R, tol: float) -> None:
    """Raise ValueError unless R commutes with M, G and K0 to ``tol`` (relative): a mistuned gear (unequal planets or
    spacing) has no phase-index blocks, and projecting it on them would drop its couplings silently."""
    for name, X in (("M", system.M), ("G", system.G), ("K0", system.K0)):
        nx = np.linalg.norm(X)
        defect = float(np.linalg.norm(R.conj().T @ X @ R - X) / nx) if nx > 0 else 0.0
        if defect > tol:
            raise ValueError(f"the symmetry operator R is not a symmetry of the system: |R^H {name} R - {name}| / "
                             f"|{name}| = {defect:.3g} > {tol:g} (mistuned or unequally spaced planets?); use the "
                             "general engine (instab.mistuning.symmetry.floquet_method chooses)")


@dataclass(frozen=True, eq=False)
class CyclicSymmetryMethod:
    """Monodromy method by the system's cyclic symmetry (module docstring; :class:`~instab.floquet.MonodromyMethod`).

    Parameters
    ----------
    R : (n, n) array or None
        Symmetry operator in the system's coordinates; the retained modes are then all modes of each system
        given, pure in phase index by construction (:func:`cyclic_modes`), so the method is exact.
    n_planets : int
        Number of sectors N.
    shift : int
        ``s``: how harmonic L moves the phase index (``rotation * Z_r`` for a planetary's mesh phases).
    magnus : Magnus
        Step control of the blocks (default order 6, ``min_steps = 8``).
    structure_tol : float
        Largest coupling outside the phase-index pattern, relative to the largest, that may be dropped (a
        band-reduced model is cyclic to ~1e-9, its couplings to ~1e-7).
    modes : Modes, optional
        Instead of ``R``: the retained modes (A-normalized, pure in phase index ``d``). Fewer modes than DOF make
        the method a Galerkin truncation on them: it then gives modal multipliers and Floquet vectors only
        (:meth:`modal_floquet`; ``full_state`` is False), which :func:`instab.stability_chart` and
        :func:`instab.refine_boundaries` use.
    d : (r,) int, optional
        Phase indices of ``modes``.
    decay : (r,) float, optional
        Modal damping of the retained ``modes``: decay rate ``zeta_k w_k`` (1/s) of each (:func:`cyclic_modal_floquet`).
    damping : (n_dof, n_dof) array, optional
        Viscous damping matrix commuting with R (Rayleigh ``alpha M + beta K0``...), added to each system's own
        ``C``; both enter the modal form as its damping block (:func:`cyclic_modal_floquet`), so a damped system
        (:func:`instab.damping.with_damping`) is integrated with its damping.
    correction : StaticCorrection, optional
        Static-correction Ritz vectors added to the retained ``modes`` (:func:`instab.floquet.static.static_correction`):
        the truncated modes' quasi-static compliance where the excitation acts. They take no modal ``decay`` and no
        share in the Floquet vectors' modal shares.
    """

    R: np.ndarray | None
    n_planets: int
    shift: int
    magnus: Magnus = field(default_factory=lambda: Magnus(order=6, min_steps=8))
    structure_tol: float = 1e-6
    modes: Modes | None = None
    d: np.ndarray | None = None
    decay: np.ndarray | None = None
    damping: np.ndarray | None = None
    correction: object | None = None

    def __post_init__(self):
        if (self.R is None) == (self.modes is None):
            raise ValueError("CyclicSymmetryMethod needs exactly one of R (all modes) and modes (retained ones)")
        if self.modes is not None and (self.d is None or np.shape(self.d) != (self.modes.n_modes,)):
            raise ValueError(f"d must give the phase index of each of the {self.modes.n_modes} retained modes")
        if self.correction is not None and self.modes is None:
            raise ValueError("a static correction completes a band of retained modes: give the modes (modes=, d=)")
        if self.decay is not None and self.modes is None:
            raise ValueError("decay is one rate per retained mode: give the modes (modes=, d=), or a damping matrix "
                             "(damping=) with R")
        if self.damping is not None:
            n = self.R.shape[0] if self.modes is None else self.modes.shapes.shape[0]
            object.__setattr__(self, "damping", check_damping_matrix(self.damping, n, self.R))

    def __getstate__(self):
        """The method without its engine caches: a pickle sent to a worker process stays the size of the method's
        data (not of its engines and the last system), and its bytes do not depend on what was computed before
        (sweep stores key their chunks by them, :func:`instab.sweep.fingerprint`)."""
        return {k: v for k, v in self.__dict__.items() if k not in ("_cache", "_last")}

    def __setstate__(self, state):
        """Unpickled copies of one method in a process share one engine cache (:data:`_SHARED_CACHES`), so a
        worker builds each engine once, not once per task."""
        self.__dict__.update(state)
        key = hashlib.sha256(pickle.dumps(state, protocol=4)).digest()
        cache = _SHARED_CACHES.pop(key, None)
        _SHARED_CACHES[key] = {} if cache is None else cache
        while len(_SHARED_CACHES) > _SHARED_CACHE_METHODS:
            _SHARED_CACHES.popitem(last=False)
        self.__dict__["_cache"] = _SHARED_CACHES[key]

    @property
    def name(self) -> str:
        kept = "all modes" if self.modes is None else f"{self.modes.n_modes} modes"
        if self.correction is not None and self.correction.size:
            kept += f" + {self.correction.size} static-correction Ritz vectors"
        return f"cyclic-symmetry(N={self.n_planets}, shift={self.shift}, {kept}, {self.magnus.name})"

    @property
    def full_state(self) -> bool:
        """True when every mode is kept, so the monodromy of the state ``[q; q']`` exists (:meth:`compute`)."""
        return self.modes is None or self.modes.n_modes == self.modes.shapes.shape[0]

    def _engine(self, system):
        """The engine and the modal-to-state map of ``system``, built once per system (cached)."""
        cache = self.__dict__.setdefault("_cache", {})
        last = self.__dict__.get("_last")
        if last is not None and last[0] is system:  # the same object again: skip hashing its matrices
            return last[1:]
        key = hash((system.K0.tobytes(), system.G.tobytes(), system.C.tobytes(),
                    *(h.tobytes() for h in system.harmonics)))
        if key not in cache:
            if self.modes is None:
                _check_symmetry(system, self.R, self.structure_tol)
                omega, U, d = cyclic_modes(system, self.R, self.n_planets)
            else:
                if self.modes.shapes.shape[0] != system.n_dof:
                    raise ValueError(f"the retained modes have {self.modes.shapes.shape[0]} DOF, the system "
                                     f"{system.n_dof}")
                omega, U, d = self.modes.omega, self.modes.shapes, np.asarray(self.d)
            C = system.C if self.damping is None else system.C + self.damping
            if self.R is not None and np.any(system.C):
                check_damping_matrix(system.C, system.n_dof, self.R, name="the system's damping C")
            decay, V, n_corr = self.decay, None, 0
            if self.correction is not None and self.correction.size:
                sc, n_corr = self.correction, self.correction.size
                V = np.concatenate([1j * omega * U, sc.velocities], axis=1)
                omega, U, d = (np.concatenate([omega, sc.omega]), np.concatenate([U, sc.shapes], axis=1),
                               np.concatenate([d, sc.d]))
                decay = None if decay is None else np.concatenate([np.broadcast_to(decay, (omega.size - n_corr,)),
                                                                   np.zeros(n_corr)])
            eng = cyclic_modal_floquet(system, omega, U, d, self.n_planets, self.shift, self.magnus,
                                       self.structure_tol, decay=decay, damping=C if np.any(C) else None,
                                       velocities=V, n_corrections=n_corr)
            X = None
            if self.full_state:
                Z = np.concatenate([U, U.conj()], axis=1)
                W = np.concatenate([omega, -omega])
                X = np.concatenate([Z, 1j * W * Z], axis=0)  # x = [q; q'] = X y
            cache[key] = (system, eng, X, None if X is None else np.linalg.inv(X))
        self.__dict__["_last"] = (system,) + cache[key][1:]
        return cache[key][1:]

    def modal_floquet(self, system, omega_m, eps, participation: bool = False, shares: bool = False,
                      structured: bool = True) -> FloquetResult:
        """Multipliers (and modal shares of the Floquet vectors) of the retained modes' modal system
        (:meth:`CyclicModalFloquet.multipliers`, whose ``structured`` this passes on); shares index the retained
        modes in their given order."""
        eng, _, _ = self._engine(system)
        return eng.multipliers(omega_m, eps, participation=participation, shares=shares, structured=structured)

    def compute(self, system, omega_m, eps, scaling):
        """Monodromy matrices in the core's scaled state, ``(P, 2n, 2n)``, and the cost (needs ``full_state``)."""
        if not self.full_state:
            raise ValueError(f"{self.name} keeps {self.modes.n_modes} of {self.modes.shapes.shape[0]} modes (a "
                             "Galerkin truncation): it has no monodromy of the full state; use modal_floquet, "
                             "instab.stability_chart or instab.refine_boundaries")
        eng, X, Xinv = self._engine(system)
        Phi = np.real(X @ eng.modal_monodromy(omega_m, eps) @ Xinv)
        return Phi * (scaling.s[:, None] / scaling.s[None, :]), {"expm": 0}
