"""Vehicle files (wvb.vehicle.library): each load is the file's own spec, whatever was loaded before."""

from wvb.vehicle.library import load_vehicle


def test_a_vehicle_loaded_again_is_unchanged_by_what_was_done_to_the_first():
    """Specs are validated once per process (by the file's text) and handed out as copies: changing one
    changes no later load."""
    a = load_vehicle("crh-motor")
    mass = a.bodies[0].mass
    a.bodies[0].mass = 1.0
    a.elements.clear()
    b = load_vehicle("crh-motor")
    assert b.bodies[0].mass == mass and b.elements and b is not a
