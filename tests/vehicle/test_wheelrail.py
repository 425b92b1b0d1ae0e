"""The kernel's contact table from real profiles (wvb.vehicle.wheelrail)."""

import numpy as np

from wvb.contact import builtin_table
from wvb.vehicle.wheelrail import _kernel_table, kernel_table_from_geometry


def test_the_kept_table_is_the_one_built_and_handed_out_as_a_copy():
    """Kept in the process by its geometry's content: the same values as built afresh, unchanged by what a
    caller did to an earlier copy; another material is another table."""
    geo = builtin_table()  # S1002 on 60E1, the default track
    a = kernel_table_from_geometry(geo, 2.1e11, 0.28)
    a[:] = 0.0
    b = kernel_table_from_geometry(geo, 2.1e11, 0.28)
    np.testing.assert_array_equal(b, _kernel_table(geo, 2.1e11, 0.28))
    assert np.any(b != 0.0)
    c = kernel_table_from_geometry(geo, 2.0e11, 0.28)
    assert not np.array_equal(b, c)
