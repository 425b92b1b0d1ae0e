"""The [wind] table: the built-in scenarios' tables, points and speeds, bad input."""

import numpy as np
import pytest

from wvb.scenario import builtin_text, load_scenario
from wvb.schema import ScenarioError
from wvb.wind.cli import load_scenario_with_wind
from wvb.wind.profiles import KARMAN
from wvb.wind.spec import parse_wind, require_wind, simulate_scenario_field, wind_setup


def test_wind_bridge_default_is_the_paper_section_4_2():
    sc, w = load_scenario_with_wind("wind-bridge")
    s = wind_setup(sc, w)
    x = s.points[:, 0]
    np.testing.assert_allclose(x, 43.0 + 2.0 * np.arange(21))  # 21 points at 2 m on the middle span
    assert s.deck_loaded == (42.0, 84.0) and w.deck.loads == ["drag"]
    # girder axis above ground: 10 m piers + the bearing-to-axis (centroid) height of the 3.6 m box
    assert 11.5 < s.deck_height < 12.9
    np.testing.assert_allclose(s.mean_speed, 20.0)
    assert s.u_star == pytest.approx(KARMAN * 20.0 / np.log(s.deck_height / 0.05))
    assert (s.deck_depth, s.deck_width) == (3.6, 12.0)


def test_case_study_tracks_at_car_body_height():
    sc, w = load_scenario_with_wind("case-study")
    s = wind_setup(sc, w)
    ww = s.line == "windward"
    assert np.allclose(s.points[ww, 1], -2.5) and np.allclose(s.points[ww, 2], 9.0 + 1.9 + 2.0)
    # log law above the deck, and the tracks cover the approach and the train on both sides of the bridge
    assert s.mean_speed[ww][0] == pytest.approx(20.0 * np.log(12.9 / 0.05) / np.log(9.0 / 0.05))
    assert s.points[ww, 0].min() <= -210.0 and s.points[ww, 0].max() >= 55.6 + 190.0
    assert load_scenario("vehicle-bridge").wind is None


def test_no_wind_is_picked_by_the_scenario_name(tmp_path):
    """A user's file named like a built-in scenario gets no wind from that name: only its own [wind]."""
    from tests.wind.test_cli import _without_wind

    p = tmp_path / "mine.toml"
    p.write_text(_without_wind(builtin_text("case-study")))
    sc = load_scenario(str(p))
    assert sc.name == "case-study" and sc.wind is None
    with pytest.raises(ScenarioError, match=r"^wind: scenario 'case-study' has no \[wind\] table"):
        require_wind(sc)
    with pytest.raises(ScenarioError, match=r"^wind: scenario 'case-study' has no \[wind\] table"):
        wind_setup(sc)


def test_turbulence_intensity_sets_the_friction_velocity():
    sc, w = load_scenario_with_wind("wind-bridge")
    s = wind_setup(sc, w.model_copy(update={"turbulence_intensity_u": 0.12}))
    assert np.sqrt(s.spectrum_u.variance()) / 20.0 == pytest.approx(0.12)


def test_a_wind_table_in_a_scenario_file(tmp_path):
    p = tmp_path / "s.toml"
    from tests.wind.test_cli import _without_wind

    p.write_text(_without_wind(builtin_text("wind-bridge")) + "\n[wind]\nmean_speed = 25.0\nspectrum_u = 'von-karman'\n"
                 "[wind.deck]\nx = [50.0, 52.0, 54.0]\n")
    sc, w = load_scenario_with_wind(str(p))
    assert w.mean_speed == 25.0 and w.spectrum_u == "von-karman"
    f = simulate_scenario_field(sc, w, duration=100.0, seed=1)
    assert f.u.shape == (3, 2000) and f.attrs["spectrum_u"].startswith("von-karman")


@pytest.mark.parametrize("data,field,hint", [
    ({"mean_speed": -5.0}, "wind.mean_speed", "> 0 m/s"),
    ({"mean_speed": 0.0}, "wind.mean_speed", "> 0 m/s"),
    ({"mean_speed": 20.0, "roughness_length": 0.0}, "wind.roughness_length", "> 0 m"),
    ({"mean_speed": 20.0, "coherence_decay_u": 0.0}, "wind.coherence_decay_u", "> 0"),
    ({"mean_speed": 20.0, "coherence_decay_w": -8.0}, "wind.coherence_decay_w", "> 0"),
    ({"mean_speed": 20.0, "dt": 0.5}, "wind.dt", "Nyquist"),
    ({"mean_speed": 20.0, "duration": 60.0}, "wind.duration", ">= 1/band[0] = 100 s"),
    ({"mean_speed": 20.0, "deck": {"x": [1.0, 3.0, 3.0]}}, "wind.deck.x", "distinct"),
    ({"mean_speed": 20.0, "mean_sped": 3}, "wind.mean_sped", "did you mean 'mean_speed'"),
    ({"mean_speed": 20.0, "spectrum_u": "karman"}, "wind.spectrum_u", "kaimal"),
    ({"mean_speed": 20.0, "vehicle": {"relative_wind": True}}, "wind.vehicle.yaw_table", "required"),
])
def test_bad_wind_tables_name_the_field(data, field, hint):
    with pytest.raises(ScenarioError) as e:
        parse_wind(data)
    msg = str(e.value)
    assert msg.startswith(field + ":") and hint in msg and "\n" not in msg


def test_points_must_be_distinct_and_lines_known():
    sc, w = load_scenario_with_wind("case-study")
    bad = w.model_copy(update={"tracks": w.tracks.model_copy(update={"lines": ["windwards"]})})
    with pytest.raises(ScenarioError, match=r"wind.tracks.lines\[0\]: unknown track line 'windwards' "
                                            r"\(did you mean 'windward'\?\)"):
        wind_setup(sc, bad)
    # a track line moved onto the girder axis puts its car-body points onto deck points
    sc.bridge.track_lines[0].y, sc.bridge.track_lines[0].height = 0.0, -2.0
    onto = w.model_copy(update={"deck": w.deck.model_copy(update={"x": [0.0, 10.0]})})
    with pytest.raises(ScenarioError, match="points must be distinct; two points at x = 0 m"):
        wind_setup(sc, onto)
    with pytest.raises(ScenarioError, match=r"wind.duration \(--duration\): must be >= 1/band\[0\] = 100 s"):
        simulate_scenario_field(sc, w, duration=20.0)
