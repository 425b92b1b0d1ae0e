"""Cubic Hermite shape functions of a two-node beam element (bending in one plane).

At ξ = (x − x₀)/L ∈ [0, 1] in an element of length L [m], the transverse displacement is
w(x) = N1 w_a + N2 θ_a + N3 w_b + N4 θ_b from the end displacements w_a, w_b [m] and end slopes
θ_a, θ_b = dw/dx [-], with (Przemieniecki, *Theory of Matrix Structural Analysis*, 1968, §5.3;
Cook, Malkus, Plesha & Witt, *Concepts and Applications of Finite Element Analysis*, 4th ed., §2.4)

    N1 = 1 − 3ξ² + 2ξ³,    N2 = L (ξ − 2ξ² + ξ³),    N3 = 3ξ² − 2ξ³,    N4 = L (ξ³ − ξ²)

N1, N3 [-], N2, N4 [m], and their x-derivatives (d/dx = (1/L) d/dξ)

    N1' = (−6ξ + 6ξ²)/L,   N2' = 1 − 4ξ + 3ξ²,   N3' = (6ξ − 6ξ²)/L,   N4' = 3ξ² − 2ξ

N1', N3' [1/m], N2', N4' [-]. The one definition of these functions in wvb: the rail shapes of the modal
body (:mod:`wvb.bridge.modal`, in the compiled per-step kernels), the consistent deck wind loads
(:mod:`wvb.wind.loads`) and the FE interpolation at monitors (:mod:`wvb.wind.deck`).

:func:`shape_functions` and :func:`shape_slopes` are compiled scalar functions, always inlined into the
numba kernels that call them (a call per wheel per step would cost more than the arithmetic);
:func:`shape_functions_array` and :func:`shape_slopes_array` evaluate the same Python code on numpy
arrays of ξ (one formula for both).
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, inline="always")
def shape_functions(xi, L):
    """(N1, N2, N3, N4) at ξ [-] of an element of length L [m]: N1, N3 [-], N2, N4 [m] (module doc)."""
    x2 = xi * xi
    x3 = x2 * xi
    return 1.0 - 3.0 * x2 + 2.0 * x3, L * (xi - 2.0 * x2 + x3), 3.0 * x2 - 2.0 * x3, L * (x3 - x2)


@njit(cache=True, inline="always")
def shape_slopes(xi, L):
    """(dN1/dx, dN2/dx, dN3/dx, dN4/dx) at ξ [-] of an element of length L [m]: [1/m, -, 1/m, -]."""
    x2 = xi * xi
    return (-6.0 * xi + 6.0 * x2) / L, 1.0 - 4.0 * xi + 3.0 * x2, (6.0 * xi - 6.0 * x2) / L, 3.0 * x2 - 2.0 * xi


def shape_functions_array(xi, L) -> np.ndarray:
    """N (4, *ξ.shape): N1…N4 at an array of ξ [-] (L [m] a scalar or broadcasting with ξ)."""
    xi = np.asarray(xi, float)
    return np.stack(np.broadcast_arrays(*shape_functions.py_func(xi, L)))


def shape_slopes_array(xi, L) -> np.ndarray:
    """dN/dx (4, *ξ.shape) at an array of ξ [-] (L [m] a scalar or broadcasting with ξ)."""
    xi = np.asarray(xi, float)
    return np.stack(np.broadcast_arrays(*shape_slopes.py_func(xi, L)))
