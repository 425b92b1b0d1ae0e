"""Modal aerodynamic integrals (wvb.wind.modal_flutter)."""

import numpy as np

from tests.wind.test_loads import beam
from wvb.wind.modal_flutter import element_integrals, modal_aero


def test_each_elements_integrals_sum_to_the_weighted_decks():
    fe, K, M, bm = beam()
    We = element_integrals(bm.modal)
    w = np.random.default_rng(5).uniform(0.0, 2.0, We.shape[0])
    W = modal_aero(bm.modal, B=10.0, element_weight=w).W
    assert np.abs(W).max() > 0
    np.testing.assert_allclose(np.tensordot(w, We, axes=1), W, rtol=1e-12, atol=1e-14 * np.abs(W).max())
