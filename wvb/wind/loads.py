"""Aerodynamic loads on the deck (per unit length, consistent nodal loads) and on vehicles (per car).

Static loads, Xu & Li Eq. 1–3 (per unit length; ρ air density [kg/m³], U mean speed [m/s], H, B the
reference height and width [m] of the deck or the vehicle):

    F_D = ½ρU² C_D H,   F_L = ½ρU² C_L B,   F_M = ½ρU² C_M B².

Quasi-steady buffeting loads, Eq. 4–6 with admittances γ = 1 (paper form; u, w [m/s] the along-wind and
vertical turbulence):

    F_D,b = ½ρU²B [2 C_D (H/B) u/U]                       = ρU H C_D u
    F_L,b = ½ρU²B [2 C_L u/U + (C_L' + (H/B) C_D) w/U]    = ρU B C_L u + ½ρU (B C_L' + H C_D) w
    F_M,b = ½ρU²B² [2 C_M u/U + C_M' w/U]                 = ρU B² C_M u + ½ρU B² C_M' w

The fuller quasi-steady form of Scanlan (Scanlan 1978; Simiu & Scanlan 1996 Eq. 6.3.2) adds the drag
slope term ½ρU²B (H/B) C_D' w/U = ½ρU H C_D' w to the drag (``form="scanlan"``). Drag along +y, lift +z,
moment about +x (DESIGN.md). An aerodynamic admittance filters u and w before they enter (see
:mod:`wvb.wind.admittance`).

Deck loads act on the girder axis; along the deck the load per length is interpolated linearly between
the wind points (constant beyond the end points) over the loaded stretch, and turned into consistent
nodal loads of the beam elements with their own shape functions (cubic Hermite for the lateral and
vertical forces with their end moments, linear for the torque), integrated exactly (3-point Gauss on
each piece between wind points). The modal forces are Φᵀ F with the same shapes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wvb.bridge.hermite import shape_functions_array
from wvb.wind.coefficients import Coefficients, YawTable

AIR_DENSITY = 1.225  # kg/m³


def _coef(c) -> np.ndarray:
    return c.as_array() if isinstance(c, Coefficients) else np.asarray(c, float)


def static_loads(U, coef, H: float, B: float, rho: float = AIR_DENSITY):
    """(F_D [N/m], F_L [N/m], F_M [N m/m]) of Eq. 1–3; U [m/s], coef (C_D, C_L, C_M, …), H, B [m]."""
    c = _coef(coef)
    qd = 0.5 * rho * np.asarray(U, float) ** 2
    return qd * c[0] * H, qd * c[1] * B, qd * c[2] * B * B


def buffeting_gains(U, coef, H: float, B: float, rho: float = AIR_DENSITY, form: str = "paper"):
    """Quasi-steady gains (a_u, a_w), each (3, …) [N s/m² per length]: F_b = a_u u + a_w w (Eq. 4–6).

    Rows: drag, lift, moment. ``form`` 'paper' (Eq. 4–6) or 'scanlan' (adds ½ρU H C_D' w to the drag).
    """
    if form not in ("paper", "scanlan"):
        raise ValueError(f"buffeting: must be 'paper' or 'scanlan', got {form!r}")
    c = _coef(coef)
    CD, CL, CM, dCD, dCL, dCM = (c.tolist() + [0.0, 0.0, 0.0])[:6]
    rU = rho * np.asarray(U, float)
    a_u = np.stack([rU * H * CD, rU * B * CL, rU * B * B * CM])
    drag_w = 0.5 * rU * H * dCD if form == "scanlan" else 0.0 * rU
    a_w = np.stack([drag_w, 0.5 * rU * (B * dCL + H * CD), 0.5 * rU * B * B * dCM])
    return a_u, a_w


def buffeting_loads(U, u, w, coef, H: float, B: float, rho: float = AIR_DENSITY, form: str = "paper"):
    """(F_D, F_L, F_M) buffeting loads per length [N/m, N/m, N m/m] of Eq. 4–6 (``form`` see gains)."""
    a_u, a_w = buffeting_gains(U, coef, H, B, rho, form)
    u = np.asarray(u, float)
    w = np.asarray(w, float)
    return tuple(a_u[i] * u + a_w[i] * w for i in range(3))


def section_loads(U, u, w, coef, H: float, B: float, rho: float = AIR_DENSITY, form: str = "paper",
                  static: bool = True, buffeting: bool = True) -> np.ndarray:
    """Static plus buffeting loads per length, stacked (3, …): drag [N/m], lift [N/m], moment [N m/m]."""
    u = np.asarray(u, float)
    out = np.zeros((3,) + np.broadcast(np.asarray(U, float), u, np.asarray(w, float)).shape)
    if static:
        s = static_loads(U, coef, H, B, rho)
        for i in range(3):
            out[i] += s[i]
    if buffeting:
        b = buffeting_loads(U, u, w, coef, H, B, rho, form)
        for i in range(3):
            out[i] += b[i]
    return out


# ------------------------------------------------------------------------------------------- vehicles


def vehicle_loads(U, u, w, coef, height: float, width: float, length: float, marker_height: float = 0.0,
                  moment_height: float | None = None, rho: float = AIR_DENSITY, form: str = "paper",
                  static: bool = True, buffeting: bool = True):
    """Wind loads on one car at its wind marker: (F_y [N], F_z [N], M_x [N m]).

    U [m/s] mean speed at car-body height, u, w [m/s] turbulence there (scalars or time arrays); coef the
    car's (C_D, C_L, C_M, slopes); height H, width B [m] the reference dimensions, length [m] of the car
    (reference area H·length, B·length); marker_height [m] above the rail of the point where the loads
    act; moment_height [m] above the rail of the point the moment coefficient refers to (default: the
    marker). The moment at the marker is M = M_aero + (marker_height − moment_height) F_y.
    """
    q = section_loads(U, u, w, coef, height, width, rho, form, static, buffeting) * length
    Fy, Fz, M = q[0], q[1], q[2]
    if moment_height is not None:
        M = M + (marker_height - moment_height) * Fy
    return Fy, Fz, M


def relative_wind(U, u, V):
    """Relative wind seen by a vehicle at speed V [m/s] along +x in a wind U + u [m/s] along +y.

    Returns (speed [m/s], yaw angle β [rad]) with speed² = (U + u)² + V² and β = atan2(U + u, V), the
    angle between the relative wind and the direction of travel (β = 90° for a vehicle at rest).
    """
    c = np.asarray(U, float) + np.asarray(u, float)
    return np.hypot(c, V), np.arctan2(c, V)


def relative_wind_vehicle_loads(U, u, V, table: YawTable, height: float, width: float, length: float,
                                marker_height: float = 0.0, moment_height: float | None = None,
                                rho: float = AIR_DENSITY):
    """Wind loads on one car [N, N, N m] from the relative wind and yaw-dependent coefficients.

    F_y = ½ρ V_r² C_D(β) H ℓ, F_z = ½ρ V_r² C_L(β) B ℓ, M_x = ½ρ V_r² C_M(β) B² ℓ (+ moment transfer as in
    :func:`vehicle_loads`), V_r and β from :func:`relative_wind` (u along the wind; the vertical
    turbulence does not enter this form).
    """
    Vr, beta = relative_wind(U, u, V)
    CD, CL, CM = table.at(beta)
    qd = 0.5 * rho * Vr ** 2 * length
    Fy, Fz, M = qd * CD * height, qd * CL * width, qd * CM * width ** 2
    if moment_height is not None:
        M = M + (marker_height - moment_height) * Fy
    return Fy, Fz, M


# ------------------------------------------------------------------------------------------- deck


_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(3)


def _element_shapes(xi, L):
    """(6, len(ξ)): the Hermite N1…N4 (:mod:`wvb.bridge.hermite`) and the linear 1 − ξ, ξ at ξ [-]."""
    return np.concatenate([shape_functions_array(xi, L), np.stack([1 - xi, xi])])


def _interp_weights(x_pts: np.ndarray, x) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Indices (i0, i1) and weight t of linear interpolation between sorted points, flat beyond the ends."""
    x = np.clip(x, x_pts[0], x_pts[-1])
    if len(x_pts) == 1:
        z = np.zeros(len(x), int)
        return z, z, np.zeros(len(x))
    i1 = np.clip(np.searchsorted(x_pts, x, side="right"), 1, len(x_pts) - 1)
    i0 = i1 - 1
    t = (x - x_pts[i0]) / (x_pts[i1] - x_pts[i0])
    return i0, i1, t


#: where each row r of ``DeckLoadOperator.T`` goes, per load d (drag F_y, lift F_z, moment M_x): the element's
#: end node ("a" or "b"), the DOF (ux…rz = 0…5) and the sign. Lateral: v, rz = dv/dx; vertical: w,
#: ry = −dw/dx; torque: linear.
_PLACEMENT = ((0, 0, "a", 1, 1.0), (0, 1, "a", 5, 1.0), (0, 2, "b", 1, 1.0), (0, 3, "b", 5, 1.0),
              (1, 0, "a", 2, 1.0), (1, 1, "a", 4, -1.0), (1, 2, "b", 2, 1.0), (1, 3, "b", 4, -1.0),
              (2, 4, "a", 3, 1.0), (2, 5, "b", 3, 1.0))


@dataclass
class DeckLoadOperator:
    """Consistent nodal loads of deck loads per length given at wind points.

    ``T`` (ne, 6, np): ∫ N_i(x) φ_j(x) dx over each element's loaded part, with N = (N1…N4 Hermite,
    linear a, linear b) of the element and φ_j the interpolation function of wind point j [m].
    Element geometry as in :class:`wvb.bridge.modal.LineShapes` (elem_a, elem_b: girder node rows).
    """

    x_points: np.ndarray
    elem_x0: np.ndarray
    elem_len: np.ndarray
    elem_a: np.ndarray
    elem_b: np.ndarray
    n_rows: int
    loaded: tuple[float, float]
    T: np.ndarray

    @classmethod
    def build(cls, line, x_points, loaded) -> "DeckLoadOperator":
        """From a LineShapes ``line`` (the deck), sorted wind-point positions [m] and the loaded range [m]."""
        xp = np.asarray(x_points, float)
        if np.any(np.diff(xp) <= 0):
            raise ValueError("wind points along the deck must be distinct and sorted by x")
        a, b = float(loaded[0]), float(loaded[1])
        ne = len(line.elem_x0)
        T = np.zeros((ne, 6, len(xp)))
        for e in range(ne):
            x0, L = float(line.elem_x0[e]), float(line.elem_len[e])
            lo, hi = max(x0, a), min(x0 + L, b)
            if hi <= lo:
                continue
            brk = np.concatenate([[lo], xp[(xp > lo) & (xp < hi)], [hi]])
            mid, half = 0.5 * (brk[1:] + brk[:-1]), 0.5 * (brk[1:] - brk[:-1])
            xg = (mid[:, None] + half[:, None] * _GAUSS_X[None, :]).ravel()
            wg = (half[:, None] * _GAUSS_W[None, :]).ravel()
            N = _element_shapes((xg - x0) / L, L)  # (6, ng)
            i0, i1, t = _interp_weights(xp, xg)
            for r in range(6):
                np.add.at(T[e, r], i0, N[r] * wg * (1 - t))
                np.add.at(T[e, r], i1, N[r] * wg * t)
        n_rows = int(max(line.elem_a.max(), line.elem_b.max())) + 1
        return cls(xp, np.asarray(line.elem_x0), np.asarray(line.elem_len), np.asarray(line.elem_a),
                   np.asarray(line.elem_b), n_rows, (a, b), T)

    def assemble(self, element_weight=None) -> np.ndarray:
        """A (3, n_rows, 6, np): nodal loads (rows, DOF ux…rz) per unit load per length at each wind point,
        for drag (F_y), lift (F_z) and moment (M_x); elements weighted by ``element_weight`` (ne,) (1)."""
        we = np.ones(len(self.elem_x0)) if element_weight is None else np.asarray(element_weight, float)
        Tw = self.T * we[:, None, None]
        A = np.zeros((3, self.n_rows, 6, self.T.shape[2]))
        for d, r, end, dof, sign in _PLACEMENT:
            np.add.at(A[d], (self.elem_a if end == "a" else self.elem_b, dof), sign * Tw[:, r])
        return A

    def modal_matrices(self, girder_shapes: np.ndarray, element_weight=None) -> np.ndarray:
        """G (3, n_modes, np): modal force per unit load per length at each wind point, Q = Σ_d G_d q_d.

        girder_shapes (n_rows, n_modes, 6): mode shapes at the girder nodes (ModalBridge.girder_shapes).
        """
        A = self.assemble(element_weight)
        return np.einsum("rmk,drkp->dmp", girder_shapes, A)

    def element_modal_matrices(self, girder_shapes: np.ndarray) -> np.ndarray:
        """Ge (ne, 3, n_modes, np): each element's part of :meth:`modal_matrices`, which is linear in the
        element weights: G(w) = Σ_e w_e Ge[e] (the shape coefficients placed as :meth:`assemble` does)."""
        S = np.asarray(girder_shapes, float)
        C = np.zeros((3, len(self.elem_a), 6, S.shape[1]))  # (load, element, row of T, mode)
        for d, r, end, dof, sign in _PLACEMENT:
            C[d, :, r] = sign * S[self.elem_a if end == "a" else self.elem_b, :, dof]
        return np.einsum("dern,erp->ednp", C, self.T)

    def global_matrices(self, girder_nodes: np.ndarray, n_dof: int, element_weight=None) -> np.ndarray:
        """(3, n_dof, np): the nodal loads on the FE model's global DOFs (girder node ``girder_nodes[row]``)."""
        A = self.assemble(element_weight)
        out = np.zeros((3, n_dof, A.shape[-1]))
        dofs = (6 * np.asarray(girder_nodes)[:, None] + np.arange(6)).ravel()
        out[:, dofs] = A.reshape(3, -1, A.shape[-1])
        return out


def deck_modal_forces(G: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Q (n_modes, nt) = Σ_d G_d q_d for loads per length q (3, np, nt) at the wind points."""
    return np.einsum("dmp,dpt->mt", G, q)


def deck_modal_forces_switching(op: DeckLoadOperator, girder_shapes, q_by_class, classes) -> np.ndarray:
    """Modal forces (n_modes, nt) when the deck coefficients switch element by element over time.

    q_by_class (3 classes, 3, np, nt): loads per length at the points computed with each class's
    coefficients (:data:`wvb.wind.coefficients.DECK_CLASSES`); classes (nt, ne) the class of each element
    at each time (:func:`wvb.wind.coefficients.deck_class_history`).
    """
    classes = np.asarray(classes)
    nt = classes.shape[0]
    nm = girder_shapes.shape[1]
    out = np.zeros((nm, nt))
    patterns, inverse = np.unique(classes, axis=0, return_inverse=True)
    inverse = inverse.ravel()
    Ge = op.element_modal_matrices(girder_shapes)  # once: each pattern's G is then a weighted sum
    for p, pat in enumerate(patterns):
        steps = np.flatnonzero(inverse == p)
        for c in range(3):
            mask = (pat == c).astype(float)
            if not mask.any():
                continue
            G = np.tensordot(mask, Ge, axes=1)
            out[:, steps] += np.einsum("dmp,dpt->mt", G, q_by_class[c][:, :, steps])
    return out
