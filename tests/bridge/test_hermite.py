"""The one set of cubic Hermite beam shape functions (wvb.bridge.hermite): compiled and array forms."""

import numpy as np
import pytest

from wvb.bridge.hermite import shape_functions, shape_functions_array, shape_slopes, shape_slopes_array


def test_shapes_and_slopes_reproduce_a_cubic_and_its_derivative():
    L = 2.5
    f = lambda x: 1 + 2 * x - 0.5 * x**2 + 0.3 * x**3  # noqa: E731
    df = lambda x: 2 - x + 0.9 * x**2  # noqa: E731
    nodal = np.array([f(0), df(0), f(L), df(L)])
    for xi in np.linspace(0, 1, 9):
        assert np.dot(shape_functions(xi, L), nodal) == pytest.approx(f(xi * L), rel=1e-13)
        assert np.dot(shape_slopes(xi, L), nodal) == pytest.approx(df(xi * L), rel=1e-13)


def test_end_values_are_the_nodal_degrees_of_freedom():
    L = 3.0
    np.testing.assert_array_equal(shape_functions(0.0, L), (1.0, 0.0, 0.0, 0.0))
    np.testing.assert_array_equal(shape_functions(1.0, L), (0.0, 0.0, 1.0, 0.0))
    np.testing.assert_array_equal(shape_slopes(0.0, L), (0.0, 1.0, 0.0, 0.0))
    np.testing.assert_array_equal(shape_slopes(1.0, L), (0.0, 0.0, 0.0, 1.0))


def test_array_form_is_the_compiled_form_bit_for_bit():
    xi = np.linspace(0.0, 1.0, 101)
    L = 1.7
    N, dN = shape_functions_array(xi, L), shape_slopes_array(xi, L)
    assert N.shape == dN.shape == (4, 101)
    for k, x in enumerate(xi):
        np.testing.assert_array_equal(N[:, k], shape_functions(x, L))
        np.testing.assert_array_equal(dN[:, k], shape_slopes(x, L))
    # the shapes sum to one (rigid translation), and their slopes to zero
    np.testing.assert_allclose(N[0] + N[2], 1.0, atol=1e-15)
    np.testing.assert_allclose(dN[0] + dN[2], 0.0, atol=1e-15)
