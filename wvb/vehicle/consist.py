"""A train as a list of axles: positions along the track and their static loads.

Cars follow each other from the front (the first car leads, at the largest x). In each car the two
bogie centres sit ±bogie_distance/2 from the car centre and the axles ±wheelbase/2 from each bogie
centre, unless the car lists its ``axles`` (positions from its front: one axle is a single moving force).
Positions are relative to the front of the train [m].
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from wvb.solver.coupled import G_ACC as G

if TYPE_CHECKING:  # the scenario's model, for the annotation only: builders do not import wvb.scenario
    from wvb.scenario import Train


def axle_layout(train: Train) -> dict[str, np.ndarray]:
    """Axle offsets from the train front [m] (≤ 0), car index, and per-axle data (SI).

    Returns dict with ``offset`` (na,), ``car`` (na,) int, ``P`` [N], ``m_w`` [kg], ``m_b`` [kg] (sprung
    mass per axle = P/g − m_w), ``k`` [N/m], ``c`` [N s/m], and ``length`` [m] of the train.
    """
    rows = []
    front = 0.0
    for i, name in enumerate(train.consist):
        car = train.cars[name]
        centre = front - car.length / 2
        if car.axles is not None:
            xs = [front - a for a in car.axles]
        else:
            xs = [centre + b * car.bogie_distance / 2 + a * car.wheelbase / 2 for b in (+1, -1) for a in (+1, -1)]
        mb = car.axle_load / G - car.unsprung_mass
        for x in xs:
            rows.append((x, i, car.axle_load, car.unsprung_mass, mb, car.suspension_stiffness,
                         car.suspension_damping))
        front -= car.length
    arr = np.array(rows, float)
    return {"offset": arr[:, 0], "car": arr[:, 1].astype(int), "P": arr[:, 2], "m_w": arr[:, 3],
            "m_b": arr[:, 4], "k": arr[:, 5], "c": arr[:, 6], "length": -front}
