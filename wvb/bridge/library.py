"""Build bridge finite-element models and their modal bodies from scenario descriptions.

Geometry (global axes, SI): the girder axis (centroid line) runs along x at y = z = 0 from x = 0 to the
total length. Bearings sit ``bearings.offset`` below it (default: the girder's centroid height, i.e.
the soffit), each a rigid link down from a girder node and a six-component spring to the pier top (or
to the ground at abutments). Piers are beam elements fixed at their base. Track lines are rail-level
nodes rigidly linked to each girder node at (y, height).

Simply-supported spans have their own end nodes at each support; their left-end bearing is fixed
longitudinally and the right-end bearing slides (kx = 0). A continuous girder is fixed longitudinally
at the first abutment only. ``bearings.per_support`` overrides all of this with one full stiffness
vector per support line.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from wvb.bridge import sections as secmod
from wvb.bridge.fe import DOF_NAMES, FEModel, Section, assemble, constraint_transform
from wvb.bridge.modal import LineShapes, ModalBridge
from wvb.bridge.reduction import eigen_modes, guyan_reduce, rayleigh_coefficients, rayleigh_damping_ratios
from wvb.bridge.spec import GirderBridge, Material
from wvb.schema import ScenarioError


@dataclass
class BridgeModel:
    """A built bridge: FE model, full matrices, constraint map, and its modal body."""

    fe: FEModel
    K: sp.csr_matrix
    M: sp.csr_matrix
    T: sp.csr_matrix
    free: np.ndarray
    modal: ModalBridge
    phi_full: np.ndarray  # (n_dof, n_modes) mode shapes on all DOFs


def make_section(spec, material: Material, sdl: float = 0.0, sdl_r: float = 0.0, name: str = ""):
    """A :class:`Section` (with E, G) and its outline properties from a scenario section spec."""
    E = material.E
    G = E / (2 * (1 + material.poisson))
    try:
        if spec.type == "box":
            p = secmod.box_girder_section(spec.height, spec.top_width, spec.bottom_width, spec.top_slab,
                                          spec.bottom_slab, spec.web, material.density,
                                          web_top_spacing=spec.web_top_spacing, secondary_dead_load=sdl,
                                          sdl_gyration_radius=sdl_r, cantilever_thickness=spec.cantilever_thickness)
        elif spec.type == "rectangular":
            p = secmod.rectangular_section(spec.width, spec.depth, material.density)
        else:
            m = spec.mass_per_length if spec.mass_per_length is not None else material.density * spec.A
            p = secmod.general_section(spec.A, spec.Iy, spec.Iz, spec.J, m + sdl, spec.polar_mass_per_length,
                                       Ay=spec.Ay, Az=spec.Az)
    except ValueError as exc:
        raise ScenarioError(f"{name or 'section'}.{exc}") from None
    sec = Section(E=E, G=G, A=p.A, Iy=p.Iy, Iz=p.Iz, J=p.J, mass_per_length=p.mass_per_length,
                  polar_mass_per_length=p.polar_mass_per_length, Ay=p.Ay, Az=p.Az, name=name)
    return sec, p


def build_girder_model(spec: GirderBridge) -> FEModel:
    """FE model of a girder bridge described by the scenario (see module docstring)."""
    deck, props = make_section(spec.section, spec.material, spec.secondary_dead_load, spec.sdl_gyration_radius,
                               "bridge.section")
    sections = [deck]
    nodes: list[tuple[float, float, float]] = []
    beams, beam_sec, vecxz = [], [], []
    springs, spring_k, links, supports = [], [], [], []

    def add_node(x, y, z):
        nodes.append((x, y, z))
        return len(nodes) - 1

    xs = np.concatenate([[0.0], np.cumsum(spec.spans)])
    ne = spec.elements_per_span
    segments: list[list[int]] = []
    # support_ends[s] = list of (girder node, side) at support line s
    support_ends: list[list[tuple[int, str]]] = [[] for _ in xs]
    if spec.continuous:
        xg = np.concatenate([np.linspace(xs[s], xs[s + 1], ne + 1)[:-1] for s in range(len(spec.spans))] + [xs[-1:]])
        seg = [add_node(x, 0.0, 0.0) for x in xg]
        segments.append(seg)
        for s in range(len(xs)):
            support_ends[s].append((seg[s * ne], "fixed" if s == 0 else "sliding"))
    else:
        for s in range(len(spec.spans)):
            seg = [add_node(x, 0.0, 0.0) for x in np.linspace(xs[s], xs[s + 1], ne + 1)]
            segments.append(seg)
            support_ends[s].append((seg[0], "fixed"))
            support_ends[s + 1].append((seg[-1], "sliding"))
    for seg in segments:
        for a, b in zip(seg[:-1], seg[1:]):
            beams.append((a, b)), beam_sec.append(0), vecxz.append((0.0, 0.0, 1.0))

    # piers under interior supports, bearings at every support line
    z_b = -(spec.bearings.offset if spec.bearings.offset is not None else props.centroid_height)
    kb_all = np.asarray(spec.bearings.stiffness, float)
    per = spec.bearings.per_support
    if per is not None and len(per) != len(xs):
        raise ScenarioError(f"bridge.bearings.per_support: must list {len(xs)} supports, got {len(per)}")
    pier_nodes = []
    if spec.piers is not None:
        psec, _ = make_section(spec.piers.section, spec.piers.material, name="bridge.piers.section")
        sections.append(psec)
    for s, ends in enumerate(support_ends):
        top = -1
        interior = 0 < s < len(xs) - 1
        if spec.piers is not None and interior:
            zs = np.linspace(z_b - spec.piers.height, z_b, spec.piers.elements + 1)
            col = [add_node(xs[s], 0.0, z) for z in zs]
            pier_nodes += col
            supports.append([col[0], 1, 1, 1, 1, 1, 1])
            for a, b in zip(col[:-1], col[1:]):
                beams.append((a, b)), beam_sec.append(1), vecxz.append((1.0, 0.0, 0.0))
            top = col[-1]
        for g, side in ends:
            bnode = add_node(nodes[g][0], 0.0, z_b)
            links.append((g, bnode))
            k = np.array(per[s], float) if per is not None else kb_all.copy()
            if side == "sliding" and per is None:
                k[0] = 0.0
            springs.append((bnode, top)), spring_k.append(k)

    fe = FEModel(nodes=np.array(nodes, float), sections=sections,
                 beam_nodes=np.array(beams, int), beam_section=np.array(beam_sec, int),
                 beam_vecxz=np.array(vecxz, float), spring_nodes=np.array(springs, int),
                 spring_k=np.array(spring_k, float), supports=np.array(supports, int).reshape(-1, 7),
                 mass_model=spec.mass_model, shear_deformation=spec.shear_deformation,
                 girder_segments=[np.array(s, int) for s in segments], pier_nodes=np.array(pier_nodes, int),
                 rail_transition=spec.rail_transition)
    # track lines: rail-level slaves of each girder node
    link_rows = list(links)
    coords = list(map(tuple, fe.nodes))
    for tl in spec.track_lines:
        tnodes = []
        for seg in segments:
            for g in seg:
                coords.append((coords[g][0], tl.y, tl.height))
                link_rows.append((g, len(coords) - 1))
                tnodes.append(len(coords) - 1)
        fe.track_lines[tl.name] = {"nodes": np.array(tnodes, int), "y": tl.y, "height": tl.height}
    fe.nodes = np.array(coords, float)
    fe.rigid_links = np.array(link_rows, int)
    return fe


def modal_damping(damping, omega: np.ndarray) -> np.ndarray:
    """Damping ratio per mode from the scenario's damping block."""
    if damping.ratios is not None:
        r = np.asarray(damping.ratios, float)
        return np.concatenate([r, np.full(max(0, len(omega) - len(r)), r[-1])])[:len(omega)]
    if damping.rayleigh_frequencies is not None:
        a, b = rayleigh_coefficients(*damping.rayleigh_frequencies, damping.ratio)
        return rayleigh_damping_ratios(omega, a, b)
    return np.full(len(omega), damping.ratio)


def modal_body(fe: FEModel, K, M, n_modes: int, damping, reduction: str = "none",
               masters: tuple[str, ...] = ("ux", "uy", "uz", "rx")) -> BridgeModel:
    """Eigen-solve the constrained model (optionally Guyan-reduced onto girder DOFs) → ModalBridge."""
    T, free = constraint_transform(fe)
    if n_modes > len(free) - 1:
        raise ScenarioError(f"bridge.modes.count: must be <= {len(free) - 1} (the model's free DOFs less one), "
                            f"got {n_modes}")
    Kr = (T.T @ K @ T).tocsr()
    Mr = (T.T @ M @ T).tocsr()
    col_of = -np.ones(fe.n_dof, int)
    col_of[free] = np.arange(len(free))
    if reduction == "guyan":
        gdofs = (6 * fe.girder_nodes[:, None] + np.array([DOF_NAMES.index(m) for m in masters])).ravel()
        mcols = col_of[gdofs]
        mcols = np.unique(mcols[mcols >= 0])
        KG, MG, TG = guyan_reduce(Kr, Mr, mcols)
        omega, phi_m = eigen_modes(KG, MG, n_modes)
        phi_r = TG @ phi_m
    else:
        omega, phi_r = eigen_modes(Kr, Mr, n_modes)
    phi = np.asarray(T @ phi_r)
    zeta = modal_damping(damping, omega)
    modal = modal_from_shapes(fe, phi, omega, zeta, M)
    return BridgeModel(fe=fe, K=K, M=M, T=T, free=free, modal=modal, phi_full=phi)


def modal_from_shapes(fe: FEModel, phi: np.ndarray, omega, zeta, M) -> ModalBridge:
    """Assemble the ModalBridge (girder and track-line shapes, classification) from full-DOF modes."""
    from wvb.bridge.classify import classify_modes

    gn = fe.girder_nodes
    gshape = phi[(6 * gn[:, None] + np.arange(6)).ravel()].reshape(len(gn), 6, -1).transpose(0, 2, 1)
    # per girder node and mode: v, dv/dx = rz, w, dw/dx = −ry, θx
    node_shapes = np.stack([gshape[..., 1], gshape[..., 5], gshape[..., 2], -gshape[..., 4], gshape[..., 3]],
                           axis=-1)
    ex0, elen, ea, eb = [], [], [], []
    row = {int(g): i for i, g in enumerate(gn)}
    for seg in fe.girder_segments:
        for a, b in zip(seg[:-1], seg[1:]):
            ex0.append(fe.nodes[a, 0]), elen.append(fe.nodes[b, 0] - fe.nodes[a, 0])
            ea.append(row[int(a)]), eb.append(row[int(b)])
    order = np.argsort(ex0, kind="stable")
    arr = lambda v, t=float: np.asarray(v, t)[order]  # noqa: E731
    x0s, lens = arr(ex0), arr(elen)
    # joints: where one girder segment ends and the next begins (simply-supported spans)
    joints = _joints(fe, x0s, lens)
    kw = dict(joints=np.array(joints, int).reshape(-1, 2), transition=fe.rail_transition)
    lines = {"deck": LineShapes("deck", x0s, lens, arr(ea, int), arr(eb, int), node_shapes, 0.0, 0.0, **kw)}
    for name, tl in fe.track_lines.items():
        lines[name] = LineShapes(name, x0s, lens, arr(ea, int), arr(eb, int), node_shapes,
                                 float(tl["y"]), float(tl["height"]), **kw)
    types, sym = classify_modes(fe, phi, M)
    return ModalBridge(omega=omega, zeta=zeta, lines=lines, mode_types=types, mode_symmetry=sym,
                       girder_x=fe.nodes[gn, 0], girder_shapes=gshape)


def _joints(fe: FEModel, x0s: np.ndarray, lens: np.ndarray) -> list[tuple[int, int]]:
    """(last element of a girder segment, first element of the next) in the x-sorted element order."""
    out = []
    ends = sorted((float(fe.nodes[s[0], 0]), float(fe.nodes[s[-1], 0])) for s in fe.girder_segments)
    for (_, e1), (s2, _) in zip(ends[:-1], ends[1:]):
        if abs(s2 - e1) < 1e-9:
            left = int(np.flatnonzero(np.isclose(x0s + lens, e1))[0])
            right = int(np.flatnonzero(np.isclose(x0s, s2))[0])
            out.append((left, right))
    return out


def build_bridge(spec, base_dir=".") -> BridgeModel:
    """Build the FE model and modal body of a scenario's ``bridge`` block."""
    if spec.type == "matrices":
        from wvb.bridge.io import import_matrix_bridge

        fe, K, M = import_matrix_bridge(spec, base_dir)
        x = fe.nodes[fe.girder_nodes, 0]
        for i, m in enumerate(spec.monitors or []):
            if not x.min() <= m.x <= x.max():
                raise ScenarioError(f"bridge.monitors[{i}].x: must lie on the girder, {x.min():g} <= x <= "
                                    f"{x.max():g} m, got {m.x}")
        return modal_body(fe, K, M, spec.modes.count, spec.damping, spec.modes.reduction, tuple(spec.modes.masters))
    fe = build_girder_model(spec)
    K, M = assemble(fe)
    return modal_body(fe, K, M, spec.modes.count, spec.damping, spec.modes.reduction, tuple(spec.modes.masters))


def default_monitors(spec) -> list[tuple[str, float, str]]:
    """(name, x [m], line) monitors: the scenario's, or mid-span of every span on the deck axis."""
    if spec.monitors:
        return [(m.name, m.x, m.line) for m in spec.monitors]
    if spec.type != "girder":
        return []
    xs = np.concatenate([[0.0], np.cumsum(spec.spans)])
    return [(f"span{i + 1}_mid", float(0.5 * (xs[i] + xs[i + 1])), "deck") for i in range(len(spec.spans))]


def straight_beam(spans, section: Section, elements_per_span: int = 20, mass_model: str = "consistent",
                  shear_deformation: bool = False) -> FEModel:
    """A continuous beam along x on ideal point supports (for verification against beam theory).

    Every support holds uy, uz and the twist rx; the first also holds ux. Spans [m].
    """
    xs = np.concatenate([[0.0], np.cumsum(spans)])
    xg = np.concatenate([np.linspace(xs[s], xs[s + 1], elements_per_span + 1)[:-1] for s in range(len(spans))]
                        + [xs[-1:]])
    n = len(xg)
    nodes = np.column_stack([xg, np.zeros(n), np.zeros(n)])
    beams = np.column_stack([np.arange(n - 1), np.arange(1, n)])
    sup = [[s * elements_per_span, 1 if s == 0 else 0, 1, 1, 1, 0, 0] for s in range(len(xs))]
    return FEModel(nodes=nodes, sections=[section], beam_nodes=beams, beam_section=np.zeros(n - 1, int),
                   beam_vecxz=np.tile([0.0, 0.0, 1.0], (n - 1, 1)), supports=np.array(sup, int),
                   mass_model=mass_model, shear_deformation=shear_deformation,
                   girder_segments=[np.arange(n)])
