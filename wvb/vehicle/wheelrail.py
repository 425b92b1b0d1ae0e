"""Contact models for the vehicle time loop: the kernel's contact table (see wvb.contact.kernel) built
from a contact-geometry table of real profiles, or from an equivalent-conicity (cone on knife-edge rail)
idealization used for linear analysis and verification.
"""

from __future__ import annotations

import numpy as np

from wvb.contact.kernel import CREEP_LAW_CODES, LAW_SHE, N_COLS, TABLE_COLUMNS, ContactModel, without_second_point

col = {name: i for i, name in enumerate(TABLE_COLUMNS)}


def conical_contact(r0: float, conicity: float, half_gauge: float, hertz_k: float, a_star: float, b_star: float,
                    kalker: tuple[float, float, float, float], y_max: float = 0.02, dy: float = 1.0e-4,
                    shear_modulus: float = 8.0e10, mu: float = 0.3, law: int = LAW_SHE) -> ContactModel:
    """Cone of half-angle atan(λ) on knife-edge rails: r_L,R = r0 ± λ y, δ = λ, contact at ±b.

    The wheelset rolls by φ0 = λ y / b so that both wheels touch; its centre height is unchanged. Hertz
    constant ``hertz_k`` [N/m^1.5], semi-axes per N^(1/3) [m/N^(1/3)], Kalker's (C11, C22, C23, C33).
    """
    y = np.arange(-y_max, y_max + 0.5 * dy, dy)
    t = np.zeros((len(y), N_COLS))
    t[:, col["r_L"]] = r0 + conicity * y
    t[:, col["r_R"]] = r0 - conicity * y
    t[:, col["delta_L"]] = t[:, col["delta_R"]] = np.arctan(conicity)
    t[:, col["yc_L"]], t[:, col["yc_R"]] = half_gauge, -half_gauge
    t[:, col["K_L"]] = t[:, col["K_R"]] = hertz_k
    t[:, col["a_L"]] = t[:, col["a_R"]] = a_star
    t[:, col["b_L"]] = t[:, col["b_R"]] = b_star
    for s in ("L", "R"):
        for c, v in zip(("C11", "C22", "C23", "C33"), kalker):
            t[:, col[f"{c}_{s}"]] = v
    t[:, col["phi0"]] = conicity * y / half_gauge
    return ContactModel(table=without_second_point(t), y0=float(y[0]), dy=dy, shear_modulus=shear_modulus, mu=mu, law=law,
                        half_gauge=half_gauge)


#: kernel tables already built in this process, by their geometry's content (the runs of a sweep worker share
#: one wheel–rail pair; each table takes ~0.3 s of exact Hertz solutions)
_KERNEL_TABLES: dict = {}


def kernel_table_from_geometry(geo, youngs_modulus: float, poisson: float) -> np.ndarray:
    """The kernel's contact table (ny, N_COLS) from the contact geometry of real profiles: a
    :class:`~wvb.contact.elastic.ContactPoints` (tread and flange point per wheel) or a rigid
    :class:`~wvb.contact.geometry.ContactTable` (one point per wheel, the second never touching).

    Per point: rolling radius, contact angle, contact-point arm from the wheelset centre, gap at the rigid
    pose, Hertz constant and semi-axes per N^(1/3) from the relative curvatures A = (k_wx + k_rx)/2,
    B = (k_wy + k_ry)/2 (Hertz; wvb.contact.normal), Kalker's coefficients at that a/b (wvb.contact.creep).
    A conformal contact (B ≤ 0) is clamped to B = 0.05 A, the flattest ellipse Hertz is used for here.
    """
    import hashlib

    key = (type(geo).__name__, hashlib.sha256(np.ascontiguousarray(geo.y).tobytes()
                                              + np.ascontiguousarray(geo.data).tobytes()).hexdigest(),
           float(youngs_modulus), float(poisson))
    if key not in _KERNEL_TABLES:
        if len(_KERNEL_TABLES) > 8:
            _KERNEL_TABLES.clear()
        _KERNEL_TABLES[key] = _kernel_table(geo, youngs_modulus, poisson)
    return _KERNEL_TABLES[key].copy()


def _kernel_table(geo, youngs_modulus: float, poisson: float) -> np.ndarray:
    """:func:`kernel_table_from_geometry`, built."""
    from wvb.contact import effective_modulus, hertz_ellipse, kalker_coefficients
    from wvb.contact.elastic import ContactPoints

    Es = effective_modulus(youngs_modulus, poisson)
    ny = len(geo.y)
    t = np.zeros((ny, N_COLS))
    points = ("", "2") if isinstance(geo, ContactPoints) else ("",)
    for p in points:
        for side, S in (("left", "L"), ("right", "R")):
            src = f"{p}_{side}"
            t[:, col[f"r{p}_{S}"]] = geo[f"r{src}"]
            t[:, col[f"delta{p}_{S}"]] = geo[f"delta{src}"]
            t[:, col[f"yc{p}_{S}"]] = geo[f"ytrack{src}"] - geo.y
            t[:, col[f"g{p}_{S}"]] = geo[f"gap{src}"] if isinstance(geo, ContactPoints) else 0.0
            A = 0.5 * (geo[f"kwx{src}"] + geo[f"krx{src}"])
            B = np.maximum(0.5 * (geo[f"kwy{src}"] + geo[f"kry{src}"]), 0.05 * A)
            for k in range(ny):
                h = hertz_ellipse(float(A[k]), float(B[k]), 1.0, Es)
                t[k, col[f"K{p}_{S}"]] = h.stiffness
                t[k, col[f"a{p}_{S}"]] = h.a
                t[k, col[f"b{p}_{S}"]] = h.b
                c = kalker_coefficients(h.a / h.b, poisson)
                for name, v in zip(("C11", "C22", "C23", "C33"), c):
                    t[k, col[f"{name}{p}_{S}"]] = v
    t[:, col["z0"]] = geo["z"]
    t[:, col["phi0"]] = geo["roll"]
    return t if len(points) == 2 else without_second_point(t)


def contact_model(spec, r0: float, base_dir=None) -> ContactModel:
    """The ContactModel of a scenario's ``train.wheel_rail`` table for wheels of nominal radius r0 [m]; profile
    CSV files are read from ``base_dir`` (the scenario's folder; None: the current folder)."""
    from wvb.contact import builtin_table, effective_modulus, hertz_ellipse, kalker_coefficients
    from wvb.contact.elastic import builtin_points

    G = spec.youngs_modulus / (2 * (1 + spec.poisson))
    law = CREEP_LAW_CODES[spec.creep_law]
    half = 0.5 * (spec.back_to_back + 0.14)  # rolling circles 70 mm outside the flange backs
    if spec.geometry == "conical":
        # cone on a rail crown of R300: curvatures A = 1/(2 r0), B = 1/(2·0.3)
        h = hertz_ellipse(0.5 / r0, 0.5 / 0.3, 1.0, effective_modulus(spec.youngs_modulus, spec.poisson))
        return conical_contact(r0, spec.conicity, half, h.stiffness, h.a, h.b,
                               kalker_coefficients(h.a / h.b, spec.poisson), shear_modulus=G, mu=spec.friction,
                               law=law)
    table_of = builtin_points if spec.contact_point == "penetration-weighted" else builtin_table
    geo = table_of(spec.wheel, spec.rail, spec.inclination, spec.gauge, spec.back_to_back, r0,
                   base_dir=None if base_dir is None else str(base_dir))
    table = kernel_table_from_geometry(geo, spec.youngs_modulus, spec.poisson)
    # the wheels spin at V / r_c, r_c the rolling radius of the centred wheelset (not exactly r0)
    return ContactModel(table=table, y0=float(geo.y[0]), dy=geo.dy, shear_modulus=G, mu=spec.friction, law=law,
                        half_gauge=half)
