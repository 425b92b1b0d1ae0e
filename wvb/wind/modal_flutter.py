"""Multimode flutter of the modal bridge: Scanlan's self-excited deck forces projected on the bridge modes,
complex eigenvalues against the mean wind speed by the p-k method.

Self-excited forces per unit length along the deck (:mod:`wvb.wind.flutter_derivatives`, Scanlan's signs):
f(x) = ½ρU² D Q(iK) S η(x), η = (p, h, α) the deck axis's lateral, downward and nose-up motion, D =
diag(B, B, B²), S = diag(1/B, 1/B, 1), K = Bω/U. In the project's axes p = u_y, h = −u_z, α = −θ_x and
(D, L, M) = (F_y, −F_z, −M_x). With the mode shapes Φ_e(x) (e = p, h, α) of the mass-normalized modes
q, the modal self-excited forces are

    Q_se = A(iK; U) q,   A = ½ρU² Σ_{d,e} (D Q S)_de ∫ Φ_dᵀ Φ_e dx        (nm × nm, complex),

the integrals by the consistent deck load operator of the deck wind loads
(:class:`wvb.wind.loads.DeckLoadOperator`, Hermite shapes for v, w and linear for θ, the motion
interpolated linearly between the girder nodes). This is the multimode formulation of Jain, Jones &
Scanlan (1996, J. Struct. Eng. 122(7)) in the time-invariant modal basis of the structure.

p-k (Hassig 1971), per mode: with A frozen at the mode's current ω, q̈ + (2ζΩ − A_I/ω) q̇ + (Ω² − A_R) q = 0
(A = A_R + iA_I) is solved for its eigenvalue s = −ζ|s| + iω nearest the mode, until ω is consistent. The
flutter speed is the lowest U where a mode's damping ratio ζ (structural + aerodynamic) crosses zero.
Self-excited forces on the deck only (not on the train), the deck's derivatives uniform along it; the
coefficient switching under a train is not part of this frequency-domain analysis.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

# Scanlan's (p, h, α) from the project's (u_y, u_z, θ_x), and (D, L, M) from (F_y, F_z, M_x): one sign each
_SIGN = np.array([1.0, -1.0, -1.0])


@dataclass(frozen=True)
class ModalAero:
    """The modal bridge for flutter: ω [rad/s] and ζ [-] of the modes, deck width B [m], air density ρ
    [kg/m³], and W (3, 3, nm, nm) [m] = ∫ Φ_dᵀ Φ_e dx along the deck for d, e in (p, h, α)."""

    omega: np.ndarray
    zeta: np.ndarray
    B: float
    rho: float
    W: np.ndarray

    def aero_matrix(self, Q: np.ndarray, U: float) -> np.ndarray:
        """A (nm, nm) complex [1/s²]: modal self-excited force per unit modal coordinate for Q(iK) (3, 3) over
        (p, h, α), or (2, 2) over (h, α), at U [m/s]."""
        Q = np.asarray(Q, complex)
        if Q.shape == (2, 2):
            full = np.zeros((3, 3), complex)
            full[1:, 1:] = Q
            Q = full
        if Q.shape != (3, 3):
            raise ValueError(f"Q: must be (2, 2) over (h, alpha) or (3, 3) over (p, h, alpha), got {Q.shape}")
        C = 0.5 * self.rho * U**2 * np.diag([self.B, self.B, self.B**2]) @ Q @ np.diag([1 / self.B, 1 / self.B, 1.0])
        return np.einsum("de,deij->ij", C, self.W)


def modal_aero(modal, B: float, rho: float = 1.225, modes=None, element_weight=None) -> ModalAero:
    """The :class:`ModalAero` of a :class:`wvb.bridge.modal.ModalBridge` ``modal`` for a deck of width B [m]
    (``modes``: indices of the modes kept, default all; ``element_weight`` (ne,): the deck elements' share of
    the integrals, default 1). The motion is sampled at the girder nodes (one per distinct x) and
    interpolated linearly between them."""
    idx = np.arange(modal.n_modes) if modes is None else np.asarray(modes, int)
    op, shapes, eta = _deck_projection(modal, idx)
    G = op.modal_matrices(shapes, element_weight) * _SIGN[:, None, None]  # (3, nm, np): Scanlan's (D, L, M)
    W = np.einsum("dip,pje->deij", G, eta)
    return ModalAero(np.asarray(modal.omega, float)[idx], np.asarray(modal.zeta, float)[idx], float(B), float(rho), W)


def element_integrals(modal, modes=None) -> np.ndarray:
    """W_e (ne, 3, 3, nm, nm) [m]: each deck element's part of ∫ Φ_dᵀ Φ_e dx (:class:`ModalAero`), whose sum
    over the elements is the whole deck's (the operator is linear in the element weights)."""
    idx = np.arange(modal.n_modes) if modes is None else np.asarray(modes, int)
    op, shapes, eta = _deck_projection(modal, idx)
    Ge = op.element_modal_matrices(shapes) * _SIGN[None, :, None, None]
    return np.einsum("edip,pjf->edfij", Ge, eta)


def _deck_projection(modal, idx):
    """(operator, girder shapes (n_rows, nm, 6), η (np, nm, 3) in Scanlan's DOFs) of the deck."""
    from wvb.wind.loads import DeckLoadOperator

    x, rows = np.unique(np.asarray(modal.girder_x, float), return_index=True)
    op = DeckLoadOperator.build(modal.line("deck"), x, (x[0], x[-1]))
    shapes = modal.girder_shapes[:, idx]  # ux uy uz rx ry rz at the girder nodes
    eta = shapes[rows][:, :, [1, 2, 3]] * _SIGN[None, None, :]  # p, h, α at the points
    return op, shapes, eta


def _pk_eig(model: ModalAero, aero, U: float, omega: float) -> np.ndarray:
    K = model.B * omega / U
    A = model.aero_matrix(aero(np.array([K]))[0], U)
    n = len(model.omega)
    Kst = np.diag(model.omega**2) - A.real
    Cst = np.diag(2 * model.zeta * model.omega) - A.imag / omega
    sysm = np.block([[np.zeros((n, n)), np.eye(n)], [-Kst, -Cst]])
    return np.linalg.eigvals(sysm)


def modal_pk_mode(model: ModalAero, aero, U: float, omega_guess: float, tol: float = 1e-10, max_iter: int = 200):
    """(ω [rad/s], ζ [-]) of the p-k root followed from ``omega_guess`` at U [m/s]; ``aero(K)`` returns Q(iK)
    (nK, 2, 2) over (h, α) or (nK, 3, 3) over (p, h, α)."""
    from wvb.wind.flutter import follow_pk_root

    return follow_pk_root(lambda w: _pk_eig(model, aero, U, w), U, omega_guess, tol, max_iter)


def modal_pk_sweep(model: ModalAero, aero, U) -> tuple[np.ndarray, np.ndarray]:
    """ω (nU, nm) [rad/s] and ζ (nU, nm) [-] of every mode at ascending U [m/s], each followed from its
    still-air frequency (NaN once its root is lost or it lands on another mode's)."""
    U = np.asarray(U, float)
    if U.ndim != 1 or np.any(U <= 0) or np.any(np.diff(U) <= 0):
        raise ValueError("U: wind speeds must be > 0 m/s and strictly increasing")
    n = len(model.omega)
    guess = np.array(model.omega, float)
    om, ze = np.full((len(U), n), np.nan), np.full((len(U), n), np.nan)
    for i, u in enumerate(U):
        for j in range(n):
            if np.isfinite(guess[j]):
                try:
                    om[i, j], ze[i, j] = modal_pk_mode(model, aero, u, guess[j])
                except ValueError:
                    pass
        guess = om[i]
    return om, ze


def modal_flutter_speed(model: ModalAero, aero, U_max: float, n: int = 60, U_min: float | None = None):
    """(U_F [m/s], ω_F [rad/s], mode index): the lowest U in (U_min, U_max] where a mode's ζ crosses zero,
    bracketed on n speeds and solved with brentq."""
    U = np.linspace(U_min or U_max / n, U_max, n)
    om, ze = modal_pk_sweep(model, aero, U)
    best = None
    for j in range(om.shape[1]):
        for i in range(1, n):
            if ze[i - 1, j] > 0 >= ze[i, j]:
                g = om[i - 1, j]
                Uf = brentq(lambda u: modal_pk_mode(model, aero, u, g)[1], U[i - 1], U[i], xtol=1e-10 * U[i])
                if best is None or Uf < best[0]:
                    best = (Uf, modal_pk_mode(model, aero, Uf, g)[0], j)
                break
    if best is None:
        raise ValueError(f"p-k: no damping crossing below U_max = {U_max:g} m/s")
    return best
