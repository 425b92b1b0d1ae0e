"""Bridge model exchange: export the built FE model as JSON, import external M and K matrices.

The JSON schema is documented in docs/bridge-export.md. Imported matrices are Matrix Market
(``scipy.io.mmread``) or Harwell–Boeing (``scipy.io.hb_read``, as written by ANSYS HBMAT), with a node
map (CSV or JSON) giving each node's coordinates and the matrix row of each of its six DOFs (−1 where
the DOF is not in the matrices).
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import scipy.io
import scipy.sparse as sp

from wvb.bridge.fe import FEModel
from wvb.schema import ScenarioError

SCHEMA_VERSION = 1


def export_model(fe: FEModel) -> dict:
    """The FE model as a JSON-ready dict (SI units, global axes; see docs/bridge-export.md)."""
    nodes = [{"id": int(i), "x": float(x), "y": float(y), "z": float(z)} for i, (x, y, z) in enumerate(fe.nodes)]
    secs = [{"id": i, "name": s.name, "E": s.E, "G": s.G, "A": s.A, "Iy": s.Iy, "Iz": s.Iz, "J": s.J,
             "Ay": s.Ay, "Az": s.Az, "mass_per_length": s.mass_per_length,
             "polar_mass_per_length": s.polar_mass_per_length} for i, s in enumerate(fe.sections)]
    elems = [{"id": i, "type": "beam", "nodes": [int(a), int(b)], "section": int(s), "vecxz": [float(v) for v in vx]}
             for i, ((a, b), s, vx) in enumerate(zip(fe.beam_nodes, fe.beam_section, fe.beam_vecxz))]
    springs = [{"id": i, "nodes": [int(a), None if b < 0 else int(b)], "k": [float(v) for v in k]}
               for i, ((a, b), k) in enumerate(zip(fe.spring_nodes, fe.spring_k))]
    links = [{"master": int(m), "slave": int(s)} for m, s in fe.rigid_links]
    masses = [{"node": int(r[0]), "m": [float(v) for v in r[1:]]} for r in fe.nodal_masses]
    sups = [{"node": int(r[0]), "fixed": [int(v) for v in r[1:]]} for r in fe.supports]
    tls = [{"name": n, "nodes": [int(v) for v in tl["nodes"]], "y": float(tl["y"]), "height": float(tl["height"])}
           for n, tl in fe.track_lines.items()]
    return {
        "schema": "wvb-bridge", "schema_version": SCHEMA_VERSION, "units": "SI (m, kg, s, N, Pa, rad)",
        "mass_model": fe.mass_model, "shear_deformation": fe.shear_deformation,
        "nodes": nodes, "sections": secs, "elements": elems, "rigid_links": links, "springs": springs,
        "nodal_masses": masses, "supports": sups, "track_lines": tls,
        "girder_segments": [[int(v) for v in s] for s in fe.girder_segments],
        "pier_nodes": [int(v) for v in fe.pier_nodes],
    }


def write_export(fe: FEModel, path: str | Path) -> Path:
    """Write :func:`export_model` to ``path`` atomically."""
    from wvb.results import atomic_write_text

    return atomic_write_text(path, json.dumps(export_model(fe), indent=1))


# ------------------------------------------------------------------------------------------- import


def read_matrix(path: Path, field: str) -> sp.csr_matrix:
    """A square sparse matrix from Matrix Market or Harwell–Boeing; ScenarioError naming ``field``."""
    if not path.is_file():
        raise ScenarioError(f"{field}: file '{path}' not found")
    try:
        if path.suffix.lower() in (".mtx", ".mm"):
            A = scipy.io.mmread(str(path))
        elif path.suffix.lower() in (".hb", ".rb", ".rsa", ".hbmat"):
            A = scipy.io.hb_read(str(path))
        else:
            raise ScenarioError(f"{field}: unknown matrix format '{path.suffix}'; expected .mtx (Matrix Market) "
                                f"or .hb/.rb (Harwell-Boeing)")
    except ScenarioError:
        raise
    except Exception as exc:  # parse errors of the readers
        raise ScenarioError(f"{field}: cannot read '{path.name}': {exc}") from None
    A = sp.csr_matrix(A, dtype=float)
    if A.shape[0] != A.shape[1]:
        raise ScenarioError(f"{field}: matrix must be square, got {A.shape[0]} x {A.shape[1]}")
    if not np.all(np.isfinite(A.data)):
        raise ScenarioError(f"{field}: matrix has non-finite entries")
    asym = abs(A - A.T).max() if A.nnz else 0.0
    scale = abs(A).max() if A.nnz else 1.0
    if asym > 1e-8 * scale:
        raise ScenarioError(f"{field}: matrix must be symmetric, max |A - A^T| = {asym:.3g} "
                            f"(relative {asym / scale:.2g})")
    return A


def check_definite(A: sp.csr_matrix, field: str, strictly: bool) -> None:
    """Refuse a matrix that is not positive (semi-)definite: its lowest eigenvalue, relative to the largest."""
    import scipy.linalg as sla
    import scipy.sparse.linalg as spla

    if A.shape[0] <= 2000:
        ev = sla.eigvalsh(A.toarray())
        lo, hi = float(ev[0]), float(np.max(np.abs(ev)))
    else:
        lo = float(spla.eigsh(A, k=1, which="SA", return_eigenvectors=False, tol=1e-8)[0])
        hi = float(spla.eigsh(A, k=1, which="LM", return_eigenvectors=False, tol=1e-6)[0])
    if hi <= 0 or lo < -1e-9 * hi or (strictly and lo <= 1e-12 * hi):
        kind = "positive definite" if strictly else "positive semi-definite"
        raise ScenarioError(f"{field}: matrix must be {kind}, lowest eigenvalue {lo:.3g} "
                            f"(largest {hi:.3g})")


def read_dof_map(path: Path, field: str = "bridge.dof_map") -> tuple[np.ndarray, np.ndarray]:
    """Node coordinates (n, 3) [m] and DOF rows (n, 6) int (−1 = absent) from CSV or JSON.

    CSV columns: node, x, y, z, ux, uy, uz, rx, ry, rz (header row required). JSON: a list of
    {"node", "x", "y", "z", "dofs": [6 ints]}.
    """
    if not path.is_file():
        raise ScenarioError(f"{field}: file '{path}' not found")
    try:
        if path.suffix.lower() == ".json":
            rows = [(r["node"], r["x"], r["y"], r["z"], *r["dofs"]) for r in json.loads(path.read_text())]
        else:
            with open(path, newline="") as fh:
                rd = csv.DictReader(fh)
                need = ["node", "x", "y", "z", "ux", "uy", "uz", "rx", "ry", "rz"]
                missing = [c for c in need if c not in (rd.fieldnames or [])]
                if missing:
                    raise ScenarioError(f"{field}: missing column(s) {', '.join(missing)}; expected {', '.join(need)}")
                rows = [tuple(r[c] for c in need) for r in rd]
        arr = np.array(rows, float)
    except ScenarioError:
        raise
    except Exception as exc:
        raise ScenarioError(f"{field}: cannot read '{path.name}': {exc}") from None
    if arr.ndim != 2 or arr.shape[1] != 10:
        raise ScenarioError(f"{field}: expected 10 values per node (node, x, y, z, 6 DOF rows)")
    if not np.all(np.isfinite(arr)):
        r = int(np.flatnonzero(~np.all(np.isfinite(arr), axis=1))[0])
        raise ScenarioError(f"{field}: row {r + 1} has a non-finite value (nan or inf); expected numbers")
    ids = arr[:, 0].astype(int)
    if not np.array_equal(ids, np.arange(len(ids))):
        raise ScenarioError(f"{field}: node ids must be 0, 1, 2, … in order")
    return arr[:, 1:4], arr[:, 4:].astype(int)


def import_matrix_bridge(spec, base_dir=".") -> tuple[FEModel, sp.csr_matrix, sp.csr_matrix]:
    """An FEModel shell (nodes, girder, track lines) and K, M expanded onto 6 DOFs per node.

    DOFs absent from the matrices are held fixed, so the modal body sees only the imported ones.
    """
    base = Path(base_dir)
    K = read_matrix(base / spec.stiffness, "bridge.stiffness")
    M = read_matrix(base / spec.mass, "bridge.mass")
    if K.shape != M.shape:
        raise ScenarioError(f"bridge.mass: must be the size of the stiffness matrix {K.shape[0]} x {K.shape[1]}, "
                            f"got {M.shape[0]} x {M.shape[1]}")
    check_definite(M, "bridge.mass", strictly=True)
    check_definite(K, "bridge.stiffness", strictly=False)
    xyz, dofs = read_dof_map(base / spec.dof_map)
    n = K.shape[0]
    used = dofs[dofs >= 0]
    if used.size and (used.max() >= n):
        raise ScenarioError(f"bridge.dof_map: DOF row {used.max()} outside the matrices of size {n}")
    if len(np.unique(used)) != len(used):
        raise ScenarioError("bridge.dof_map: a matrix row is assigned to two DOFs")
    if len(used) != n:
        raise ScenarioError(f"bridge.dof_map: maps {len(used)} DOFs, the matrices have {n}")
    nn = len(xyz)
    P = sp.coo_matrix((np.ones(len(used)), (np.flatnonzero(dofs.ravel() >= 0), used)), shape=(6 * nn, n)).tocsr()
    K6 = (P @ K @ P.T).tocsr()
    M6 = (P @ M @ P.T).tocsr()
    absent = dofs < 0
    supports = np.column_stack([np.arange(nn), absent.astype(int)])
    fe = FEModel(nodes=np.asarray(xyz, float), supports=supports[absent.any(axis=1)])
    seg = None
    for i, tl in enumerate(spec.track_lines):
        nodes = np.asarray(tl.nodes, int)
        if nodes.min() < 0 or nodes.max() >= nn:
            raise ScenarioError(f"bridge.track_lines[{i}].nodes: node ids must be in 0..{nn - 1}")
        if np.any(np.diff(xyz[nodes, 0]) <= 0):
            raise ScenarioError(f"bridge.track_lines[{i}].nodes: must be in increasing x")
        fe.track_lines[tl.name] = {"nodes": nodes, "y": tl.y, "height": tl.height}
        seg = nodes if seg is None else seg
    fe.girder_segments = [seg]
    return fe, K6, M6
