"""Compile vehicle descriptions into the flat arrays of the time loop.

Small-rotation rigid-body kinematics: a marker at arm p from a body's CG moves by
u = u_cg + θ × p = [I | −[p]×] q_body (q_body = x, y, z, φ, θ, ψ). A force element between markers of
bodies A and B sees the relative motion e = (u_A − u_B, θ_A − θ_B) = G [q_A; q_B] with the 6 × 12 map
G = [[I, −[p_A]×, −I, [p_B]×], [0, I, 0, −I]]; its force f (6) acts as −Gᵀ f on the generalized coordinates.

Element components (one per loaded axis) carry a law code:

    LINEAR   f = k e + c ė
    BUMP     f = k e + c ė + k_s (e − g) for e > g, k_s (e + g) for e < −g (free play g)
    TABLE    f = F_table(e) + c ė (piecewise linear, extrapolated with the end slopes)
    MAXWELL  series spring k_s with a bilinear damper (c1 up to the blow-off force, c2 beyond);
             internal damper elongation s: f = k_s (e − s), ṡ = damper velocity at force f
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from wvb.vehicle.spec import AXES, BODY_DOFS, VehicleSpec

LINEAR, BUMP, TABLE, MAXWELL = 1, 2, 3, 4


def skew(p) -> np.ndarray:
    """[p]× such that [p]× v = p × v."""
    return np.array([[0.0, -p[2], p[1]], [p[2], 0.0, -p[0]], [-p[1], p[0], 0.0]])


def _unskew(S) -> np.ndarray:
    """p of a skew-symmetric [p]×."""
    return np.array([S[2, 1], S[0, 2], S[1, 0]])


def marker_map(p) -> np.ndarray:
    """3 × 6 map from body coordinates (x, y, z, φ, θ, ψ) to the small displacement of a marker at arm p."""
    return np.hstack([np.eye(3), -skew(p)])


@dataclass
class TrainArrays:
    """Flat arrays of all cars of a train (SI). Vehicle state indices start at ``offset``.

    Bodies: ``body_dof`` (nb, 6) state index or −1, ``body_mass`` (nb,), ``body_inertia`` (nb, 3),
    ``body_x`` (nb,) CG x from the train front [m], ``body_pos`` (nb, 3) CG in its car frame, ``body_car``,
    ``body_kind`` (0 car body, 1 bogie, 2 wheelset), ``body_name``.
    Elements: ``el_idx`` (ne, 12) state indices (−1 = none), ``el_G`` (ne, 6, 12); components ``comp_el``,
    ``comp_axis``, ``comp_law``, ``comp_par`` (nc, 6) [k, c, k_s/g…], ``comp_tab`` (nc, 2) offset/length in
    ``table`` (nt, 2), ``comp_state`` index of the internal state (Maxwell) or −1.
    Wheelsets: ``ws_dof`` (nw, 4) state indices of y, z, φ, ψ; ``ws_x`` from the train front [m]; ``ws_r0``;
    ``ws_car``; ``ws_load`` static wheelset load [N] (its share of the car weight); ``ws_body`` body row.
    """

    n_dof: int
    offset: int
    minv: np.ndarray
    mass_diag: np.ndarray
    body_dof: np.ndarray
    body_mass: np.ndarray
    body_inertia: np.ndarray
    body_x: np.ndarray
    body_pos: np.ndarray
    body_car: np.ndarray
    body_kind: np.ndarray
    body_name: list
    el_idx: np.ndarray
    el_G: np.ndarray
    el_name: list
    comp_el: np.ndarray
    comp_axis: np.ndarray
    comp_law: np.ndarray
    comp_par: np.ndarray
    comp_tab: np.ndarray
    comp_state: np.ndarray
    table: np.ndarray
    n_internal: int
    ws_dof: np.ndarray
    ws_x: np.ndarray
    ws_r0: np.ndarray
    ws_car: np.ndarray
    ws_load: np.ndarray
    ws_body: np.ndarray
    car_names: list = field(default_factory=list)
    car_kinds: list = field(default_factory=list)
    car_mass: np.ndarray = field(default_factory=lambda: np.zeros(0))
    car_front: np.ndarray = field(default_factory=lambda: np.zeros(0))
    car_length: np.ndarray = field(default_factory=lambda: np.zeros(0))
    comp_nl: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    # the linear components summed into stiffness and damping over the state (:func:`linear_matrices`):
    # within cars, the nonzeros of each distinct car type's blocks, for the kernel's sums over all cars of a
    # type at once (:func:`car_type_entries`); CSR (``lin_indptr`` …) for whatever couples different cars
    lin_type_cars: np.ndarray = field(default_factory=lambda: np.zeros((0, 4), np.int64))
    lin_type_n: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    lin_type_m: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    lin_ent: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 2), np.int64))
    lin_kc: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 2)))
    lin_nnz: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    #: the P-delta stiffness of the suspension preloads (scipy CSR over the state, :func:`geometric_stiffness`),
    #: included in the linear blocks above
    lin_geometric: object = None
    # the nonlinear components' G rows compacted to their nonzeros (:func:`nonlinear_rows`)
    nl_idx: np.ndarray = field(default_factory=lambda: np.zeros((0, 1), np.int64))
    nl_g: np.ndarray = field(default_factory=lambda: np.zeros((0, 1)))
    lin_indptr: np.ndarray = field(default_factory=lambda: np.zeros(1, int))
    lin_indices: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    lin_K: np.ndarray = field(default_factory=lambda: np.zeros(0))
    lin_C: np.ndarray = field(default_factory=lambda: np.zeros(0))
    car_dof: list = field(default_factory=list)

    @property
    def n_cars(self) -> int:
        return len(self.car_names)

    def dof_labels(self) -> list[str]:
        """'car0.carbody.y' style labels of the vehicle DOFs, in state order."""
        labels = [""] * self.n_dof
        for b, name in enumerate(self.body_name):
            for k, ax in enumerate(AXES):
                i = self.body_dof[b, k]
                if i >= 0:
                    labels[i - self.offset] = f"car{self.body_car[b]}.{name}.{ax}"
        return labels


def compile_train(cars: list[VehicleSpec], offset: int = 0, gap: float = 0.0) -> TrainArrays:
    """Flat arrays for cars coupled front to back (the first car leads, at the train front x = 0).

    ``gap`` [m] extra distance between cars; car frames sit at x = −(Σ previous lengths + gap) − length/2.
    """
    body_rows, el_rows, comps, tables, ws_rows = [], [], [], [], []
    n = offset
    front = 0.0
    car_front, car_dof, car_mass = [], [], []
    n_int = 0
    for c, spec in enumerate(cars):
        centre = front - spec.length / 2
        car_front.append(front)
        first = n
        rows_of = {}
        for b in spec.bodies:
            dof = -np.ones(6, int)
            for ax in BODY_DOFS[b.kind]:
                dof[AXES.index(ax)] = n
                n += 1
            rows_of[b.name] = len(body_rows)
            body_rows.append(dict(dof=dof, mass=b.mass, inertia=b.inertia, x=centre + b.position[0],
                                  pos=np.array(b.position, float), car=c, kind=("carbody", "bogie", "wheelset").index(b.kind),
                                  name=b.name, radius=b.radius))
        car_dof.append((first, n))
        car_mass.append(spec.mass)
        for e in spec.elements:
            for at, suffix in ([(e.at, "")] + ([([e.at[0], -e.at[1], e.at[2]], "-R")] if e.mirror_y else [])):
                A, B = body_rows[rows_of[e.between[0]]], body_rows[rows_of[e.between[1]]]
                pA = np.asarray(at, float) - A["pos"]
                pB = np.asarray(at, float) - B["pos"]
                G = np.zeros((6, 12))
                G[:3, :6] = marker_map(pA)
                G[:3, 6:] = -marker_map(pB)
                G[3:, 3:6] = np.eye(3)
                G[3:, 9:] = -np.eye(3)
                idx = np.concatenate([A["dof"], B["dof"]])
                G[:, idx < 0] = 0.0
                ei = len(el_rows)
                # the lower body (its CG lower) takes the element's P-delta moment (geometric_stiffness)
                lower = 0 if A["pos"][2] <= B["pos"][2] else 1
                el_rows.append((idx, G, f"car{c}.{e.name}{suffix}", lower))
                comps_e, n_int = _components(e, ei, tables, n_int)
                comps += comps_e
        for b in spec.bodies:
            if b.kind == "wheelset":
                r = body_rows[rows_of[b.name]]
                ws_rows.append((r["dof"][[1, 2, 3, 5]], r["x"], b.radius, c, rows_of[b.name]))
        front -= spec.length + gap
    nb = len(body_rows)
    n_dof = n - offset
    mass_diag = np.zeros(n_dof)
    for r in body_rows:
        for k in range(6):
            i = r["dof"][k]
            if i >= 0:
                mass_diag[i - offset] = r["mass"] if k < 3 else r["inertia"][k - 3]
    tab = np.array(tables, float).reshape(-1, 2) if tables else np.zeros((0, 2))
    comp_arr = np.array([c[:4] for c in comps], float) if comps else np.zeros((0, 4))
    ws_car = np.array([w[3] for w in ws_rows], int)
    car_mass = np.array(car_mass)
    ws_per_car = np.bincount(ws_car, minlength=len(cars))
    lin = linear_matrices(el_rows, comps, n, car_dof, body_rows)
    arrays = TrainArrays(
        n_dof=n_dof, offset=offset, minv=1.0 / mass_diag, mass_diag=mass_diag,
        body_dof=np.array([r["dof"] for r in body_rows], int).reshape(nb, 6),
        body_mass=np.array([r["mass"] for r in body_rows]),
        body_inertia=np.array([r["inertia"] for r in body_rows], float).reshape(nb, 3),
        body_x=np.array([r["x"] for r in body_rows]), body_pos=np.array([r["pos"] for r in body_rows]).reshape(nb, 3),
        body_car=np.array([r["car"] for r in body_rows], int), body_kind=np.array([r["kind"] for r in body_rows], int),
        body_name=[r["name"] for r in body_rows],
        el_idx=np.array([r[0] for r in el_rows], int).reshape(-1, 12),
        el_G=np.array([r[1] for r in el_rows], float).reshape(-1, 6, 12), el_name=[r[2] for r in el_rows],
        comp_el=comp_arr[:, 0].astype(int), comp_axis=comp_arr[:, 1].astype(int), comp_law=comp_arr[:, 2].astype(int),
        comp_par=np.array([c[4] for c in comps], float).reshape(-1, 6),
        comp_tab=np.array([c[5] for c in comps], int).reshape(-1, 2),
        comp_state=np.array([c[6] for c in comps], int), table=tab, n_internal=n_int,
        ws_dof=np.array([w[0] for w in ws_rows], int).reshape(-1, 4), ws_x=np.array([w[1] for w in ws_rows]),
        ws_r0=np.array([w[2] for w in ws_rows]), ws_car=ws_car,
        ws_load=car_mass[ws_car] * 9.81 / ws_per_car[ws_car], ws_body=np.array([w[4] for w in ws_rows], int),
        car_names=[s.name for s in cars], car_kinds=[s.kind for s in cars], car_mass=car_mass,
        car_front=np.array(car_front), car_length=np.array([s.length for s in cars]), car_dof=car_dof,
        comp_nl=np.array([i for i, c in enumerate(comps) if c[2] != LINEAR], int), **lin)
    arrays.nl_idx, arrays.nl_g = nonlinear_rows(arrays)
    return arrays


def car_type_entries(lin_car: np.ndarray, TK: np.ndarray, TC: np.ndarray, lanes: int = 4):
    """The per-type dense blocks TK, TC (n_types, m, m) of the cars lin_car (rows [first state index, size,
    type]) as their nonzeros, for sums over all cars of a type at
    once (the kernel's innermost loop runs over the cars, which vectorizes; the blocks are ~87 % zeros).

    Returns type_cars (n_types, P) the first state index of each car of a type (P, the most cars of a type
    rounded up to ``lanes``; padding −1), type_n (n_types,) their number, type_m (n_types,) the block
    size, ent (n_types, M, 2) the (row, column) of each nonzero of K or C in column-major order (successive
    entries update different rows: no chain through memory), kc (n_types, M, 2) their (k [N/m …],
    c [N s/m …]) and nnz (n_types,) their number (padding: row 0, column 0, zeros)."""
    nt = TK.shape[0]
    cars = [lin_car[lin_car[:, 2] == t] for t in range(nt)]
    P = max((len(c) for c in cars), default=1)
    P = -(-P // lanes) * lanes
    type_cars = np.full((nt, P), -1, np.int64)
    type_n = np.zeros(nt, np.int64)
    type_m = np.zeros(nt, np.int64)
    pats = []
    for t in range(nt):
        type_cars[t, :len(cars[t])] = cars[t][:, 0]
        type_n[t] = len(cars[t])
        type_m[t] = cars[t][0, 1] if len(cars[t]) else 0
        col, row = np.nonzero(((TK[t] != 0.0) | (TC[t] != 0.0)).T)
        pats.append((row, col))
    M = max((len(r) for r, _ in pats), default=0)
    ent = np.zeros((nt, M, 2), np.int64)
    kc = np.zeros((nt, M, 2))
    nnz = np.zeros(nt, np.int64)
    for t, (row, col) in enumerate(pats):
        nnz[t] = len(row)
        ent[t, :len(row), 0], ent[t, :len(row), 1] = row, col
        kc[t, :len(row), 0], kc[t, :len(row), 1] = TK[t, row, col], TC[t, row, col]
    return type_cars, type_n, type_m, ent, kc, nnz


def nonlinear_rows(tr: TrainArrays) -> tuple[np.ndarray, np.ndarray]:
    """(nl_idx, nl_g) (n_nl, m): each nonlinear component's nonzero G-row entries (state index, weight), padded
    to the longest with index 0 and weight 0, so that the kernel's loops need no test per entry."""
    rows = []
    for c in tr.comp_nl:
        e, a = tr.comp_el[c], tr.comp_axis[c]
        keep = (tr.el_idx[e] >= 0) & (tr.el_G[e, a] != 0.0)
        rows.append((tr.el_idx[e][keep], tr.el_G[e, a][keep]))
    m = max((len(r[0]) for r in rows), default=1)
    idx = np.zeros((len(rows), m), np.int64)
    g = np.zeros((len(rows), m))
    for k, (i, w) in enumerate(rows):
        idx[k, :len(i)] = i
        g[k, :len(w)] = w
    return idx, g


def geometric_stiffness(el_rows, comps, body_rows, Km, n: int):
    """The P-delta stiffness of the suspension's static preloads [N m/m, N m/rad], as a sparse (n, n) matrix.

    A force element acts at one point of the car frame on both bodies; the linear model applies its force
    f (on body A) at A's displaced material point and −f at B's, so a deformation Δ = u_A − u_B between them
    leaves an internal couple Δ × f. Under the static preload f0 this couple is first order (the car body's
    weight times its lateral shift on the air springs) and breaks the car's moment balance: its wheels miss
    the load transfer of the shifted weights (the crosswind-quasi-static verification case). The consistent
    linearization adds the pure moment −Δ × f0 = f0 × Δ to the element's lower body (the one with the lower
    CG: the force then acts where the upper body's point is, as a column carrying its load; a choice), so
    that every element is couple-free to first order.

    f0: each linear component's force under gravity with the wheelsets held (a linear static solve of the
    cars on the linear components' stiffness Km; nonlinear components carry no preload here).
    """
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla

    g = np.zeros(n)
    fixed = np.zeros(n, bool)
    for r in body_rows:
        if r["dof"][2] >= 0:
            g[r["dof"][2]] = -9.81 * r["mass"]
        if r["kind"] == 2:  # wheelset: held
            fixed[r["dof"][r["dof"] >= 0]] = True
    used = np.zeros(n, bool)
    for r in body_rows:
        used[r["dof"][r["dof"] >= 0]] = True
    free = np.flatnonzero(used & ~fixed)
    if free.size == 0:
        return sp.csr_matrix((n, n))
    K = Km.tocsr()
    u = np.zeros(n)
    Kff = K[free][:, free]
    with np.errstate(all="ignore"):
        uf = spla.spsolve(Kff.tocsc(), g[free])
    if not np.all(np.isfinite(uf)):  # a DOF without stiffness (e.g. no longitudinal element): least squares
        uf = np.linalg.lstsq(Kff.toarray(), g[free], rcond=None)[0]
    u[free] = uf
    rows, cols, vals = [], [], []
    f0s = np.zeros((len(el_rows), 3))  # force of each element on its body A under gravity
    for c in comps:
        if c[2] == LINEAR and c[1] < 3:
            idx, G = el_rows[c[0]][0], el_rows[c[0]][1]
            m = idx >= 0
            f0s[c[0], c[1]] -= c[4][0] * float(G[c[1]][m] @ u[idx[m]])
    for el, (idx, G, _name, lower) in enumerate(el_rows):
        f0 = f0s[el]
        if not np.any(np.abs(f0) > 1e-9 * 9.81 * max(r["mass"] for r in body_rows)):
            continue
        # the Hessian of the preload's work, V = −f0 · d_L, with the element's deformation d_L measured in the
        # lower body L's frame (a rotation-invariant element, so the pair is couple-free) and the exact
        # rotations of the arms p_A, p_B:
        #   K1: V1 = −f0 · [½ θ_A × (θ_A × p_A) − ½ θ_B × (θ_B × p_B)]
        #   K2: V2 = f_O · (θ_L × Δ_OL) = θ_Lᵀ S Δ_OL, S = −[f_O]×, O the other body, Δ_OL = x_O − x_L
        # skew(p_A) = −G[:3, 3:6], skew(p_B) = G[:3, 9:12] (marker_map); d = x_A − x_B = G[:3] q
        pA, pB = _unskew(-G[:3, 3:6]), _unskew(G[:3, 9:12])
        Kd = np.zeros((12, 12))
        Kd[3:6, 3:6] = -0.5 * (np.outer(f0, pA) + np.outer(pA, f0)) + float(f0 @ pA) * np.eye(3)
        Kd[9:12, 9:12] = 0.5 * (np.outer(f0, pB) + np.outer(pB, f0)) - float(f0 @ pB) * np.eye(3)
        sgn = 1.0 if lower == 1 else -1.0  # Δ_OL = ±d, f_O = ±f0 (O = A when L = B)
        S = -skew(sgn * f0)
        P = np.zeros((3, 12))
        P[:, 6 * lower + 3:6 * lower + 6] = np.eye(3)
        D = sgn * G[:3]
        Kd += P.T @ S @ D + D.T @ S.T @ P
        for i in range(12):
            if idx[i] < 0:
                continue
            for j in range(12):
                if idx[j] >= 0 and Kd[i, j] != 0.0:
                    rows.append(idx[i]), cols.append(idx[j]), vals.append(Kd[i, j])
    return sp.csr_matrix((vals, (rows, cols)), shape=(n, n))


def linear_matrices(el_rows, comps, n: int, car_dof: list, body_rows=None) -> dict:
    """Stiffness K = Σ Gᵀ k G (+ the preloads' P-delta stiffness, :func:`geometric_stiffness`, when the
    bodies are given) and damping C = Σ Gᵀ c G [N/m, N s/m …] of the linear components over state
    indices 0 … n − 1: the diagonal block of each car (state range car_dof[c] = (first, end)) shared by all
    cars with identical blocks (a train has few car types), as :func:`car_type_entries`; the rest (elements
    between cars) as CSR."""
    import scipy.sparse as sp

    rows, cols, kv, cv = [], [], [], []
    for c in comps:
        if c[2] != LINEAR:
            continue
        idx, G = el_rows[c[0]][0], el_rows[c[0]][1]
        g = G[c[1]]
        m = idx >= 0
        ii, gg = idx[m], g[m]
        rr, cc = np.meshgrid(ii, ii, indexing="ij")
        outer = np.outer(gg, gg)
        rows.append(rr.ravel()), cols.append(cc.ravel())
        kv.append((c[4][0] * outer).ravel()), cv.append((c[4][1] * outer).ravel())
    if not rows:
        return {}
    r, q = np.concatenate(rows), np.concatenate(cols)
    Km = sp.csr_matrix((np.concatenate(kv), (r, q)), shape=(n, n))
    Kg = geometric_stiffness(el_rows, comps, body_rows, Km, n) if body_rows is not None else sp.csr_matrix((n, n))
    Km = Km + Kg
    Km = Km.tolil()
    Cm = sp.csr_matrix((np.concatenate(cv), (r, q)), shape=(n, n)).tolil()
    size = max((b - a for a, b in car_dof), default=1)
    types, keys, lin_car = [], {}, []
    for a, b in car_dof:
        blk = (Km[a:b, a:b].toarray(), Cm[a:b, a:b].toarray())
        key = (b - a, blk[0].tobytes(), blk[1].tobytes())
        if key not in keys:
            keys[key] = len(types)
            types.append(blk)
        lin_car.append((a, b - a, keys[key]))
        Km[a:b, a:b] = 0.0
        Cm[a:b, a:b] = 0.0
    TK = np.zeros((len(types), size, size))
    TC = np.zeros_like(TK)
    for t, (k, c) in enumerate(types):
        TK[t, :len(k), :len(k)] = k
        TC[t, :len(c), :len(c)] = c
    # the remainder, on the union of both patterns
    Kr, Cr = Km.tocsr(), Cm.tocsr()
    Kr.eliminate_zeros(), Cr.eliminate_zeros()
    pat = (abs(Kr) + abs(Cr)).tocsr()
    pat.sort_indices()
    rr = np.repeat(np.arange(n), np.diff(pat.indptr))
    entries = car_type_entries(np.array(lin_car, np.int64).reshape(-1, 3), TK, TC)
    return {"lin_indptr": pat.indptr.astype(np.int64), "lin_indices": pat.indices.astype(np.int64),
            "lin_K": Kr.toarray()[rr, pat.indices], "lin_C": Cr.toarray()[rr, pat.indices],
            "lin_geometric": Kg.tocsr(),
            **dict(zip(("lin_type_cars", "lin_type_n", "lin_type_m", "lin_ent", "lin_kc", "lin_nnz"), entries))}


def suspension_forces(tr: TrainArrays, X: np.ndarray, V: np.ndarray, F: np.ndarray) -> np.ndarray:
    """All component forces (n_t, n_comp) [N or N m]: the kernel's nonlinear ones from F, the linear ones
    k e + c ė with the elongation e = X G (X, V (n_t, n_state) [m, rad, m/s, rad/s]); one sparse product for
    all linear components."""
    import scipy.sparse as sp

    out = np.array(F, float, copy=True)
    lin = np.flatnonzero(tr.comp_law == LINEAR)
    if not lin.size:
        return out
    idx = tr.el_idx[tr.comp_el[lin]]  # (nl, 12) state indices of each component's element
    g = tr.el_G[tr.comp_el[lin], tr.comp_axis[lin]]  # (nl, 12) its elongation's row
    keep = idx >= 0
    col = np.broadcast_to(np.arange(lin.size)[:, None], idx.shape)[keep]
    G = sp.csc_matrix((g[keep], (idx[keep], col)), shape=(X.shape[1], lin.size))
    out[:, lin] = tr.comp_par[lin, 0] * (G.T @ X.T).T + tr.comp_par[lin, 1] * (G.T @ V.T).T
    return out


def _components(e, ei: int, tables: list, n_int: int):
    """Component rows (el, axis, law, -, params (6), table (off, len), internal state) of one element."""
    rows = []
    zero6 = [0.0] * 6
    if e.type == "bushing":
        k = e.stiffness or zero6
        c = e.damping or zero6
        for a in range(6):
            if k[a] or c[a]:
                rows.append((ei, a, LINEAR, 0, [k[a], c[a], 0, 0, 0, 0], (0, 0), -1))
    elif e.type == "torsion-bar":
        rows.append((ei, AXES.index("rx"), LINEAR, 0, [e.stiffness[0], 0, 0, 0, 0, 0], (0, 0), -1))
    elif e.type == "bump-stop":
        k = e.stiffness[0] if e.stiffness else 0.0
        c = e.damping[0] if e.damping else 0.0
        rows.append((ei, AXES.index(e.axis), BUMP, 0, [k, c, e.stop_stiffness, e.clearance, 0, 0], (0, 0), -1))
    elif e.type == "characteristic":
        c = e.damping[0] if e.damping else 0.0
        off = len(tables)
        tables += [list(r) for r in e.table]
        rows.append((ei, AXES.index(e.axis), TABLE, 0, [0, c, 0, 0, 0, 0], (off, len(e.table)), -1))
    elif e.type == "series-damper":
        v_b = e.blowoff_force / e.damping_1
        rows.append((ei, AXES.index(e.axis), MAXWELL, 0,
                     [e.series_stiffness, e.damping_1, e.damping_2, e.blowoff_force, v_b, 0], (0, 0), n_int))
        n_int += 1
    return rows, n_int
