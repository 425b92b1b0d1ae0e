"""Track irregularities: spectra, spectral-representation samples, CSV import, scenario table, CLI."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from wvb.cli import main
from wvb.results import read_results
from wvb.scenario import ScenarioError, load_scenario
from wvb.track.irregularity import (CHINESE_BALLASTLESS, COMPONENTS, GERMAN_HIGH, GERMAN_LOW, band_variance,
                                    estimate_psd, generate_irregularity, irregularity_at, read_irregularity_csv,
                                    target_psd)
from wvb.track.spec import (IrregularitySpec, TrackSpec, irregularity_for_scenario, irregularity_range,
                            parse_track_spec, track_spec_of)
from wvb.verify.contact import psd_band_checks


# ------------------------------------------------------------------------------------------------ spectra

def test_german_constants_as_published():
    # REFERENCE-DATA §2, confirmed against independent public transcriptions (see wvb.track.irregularity)
    assert (GERMAN_LOW.A_v, GERMAN_LOW.A_a, GERMAN_LOW.A_g) == (4.032e-7, 2.119e-7, 0.532e-7)
    assert (GERMAN_HIGH.A_v, GERMAN_HIGH.A_a, GERMAN_HIGH.A_g) == (10.80e-7, 6.125e-7, 1.032e-7)
    for s in (GERMAN_LOW, GERMAN_HIGH):
        assert (s.omega_c, s.omega_r, s.omega_s) == (0.8246, 0.0206, 0.4380)


def test_band_variance_against_closed_form():
    """∫ A Ωc²/((Ω²+Ωr²)(Ω²+Ωc²)) dΩ = A Ωc²/(Ωc²−Ωr²) [atan(Ω/Ωr)/Ωr − atan(Ω/Ωc)/Ωc] (partial fractions)."""
    for s in (GERMAN_LOW, GERMAN_HIGH):
        c, r = s.omega_c, s.omega_r
        F = lambda w, A: A * c * c / (c * c - r * r) * (math.atan(w / r) / r - math.atan(w / c) / c)  # noqa: E731
        lo, hi = 2 * math.pi / 120, 2 * math.pi / 1
        assert band_variance(s, "vertical", (1, 120)) == pytest.approx(F(hi, s.A_v) - F(lo, s.A_v), rel=1e-9)
        assert band_variance(s, "alignment", (1, 120)) == pytest.approx(F(hi, s.A_a) - F(lo, s.A_a), rel=1e-9)


def test_crosslevel_spectrum_is_an_angle():
    w = np.array([0.1, 1.0])
    b = 0.75
    ref = GERMAN_LOW.A_v / b ** 2 * GERMAN_LOW.omega_c ** 2 * w ** 2 / (
        (w ** 2 + GERMAN_LOW.omega_r ** 2) * (w ** 2 + GERMAN_LOW.omega_c ** 2) * (w ** 2 + GERMAN_LOW.omega_s ** 2))
    np.testing.assert_allclose(GERMAN_LOW.psd("crosslevel", w, b), ref, rtol=1e-14)


def test_chinese_spectrum_fit_is_continuous_and_converted():
    # a transcription error in A or n would break the continuity of the published piecewise fit
    for comp, (fb, A, n) in CHINESE_BALLASTLESS.segments.items():
        for i in range(1, len(A)):
            assert A[i] / fb[i] ** n[i] == pytest.approx(A[i - 1] / fb[i] ** n[i - 1], rel=5e-3), comp
    f = 0.1  # 1/m
    s_f = CHINESE_BALLASTLESS.psd_f("vertical", f)  # mm²/(1/m)
    assert CHINESE_BALLASTLESS.psd("vertical", 2 * math.pi * f) == pytest.approx(1e-6 * s_f / (2 * math.pi), rel=1e-14)
    # cross-level: height difference h = 2bθ → S_θ = S_h/(2b)²
    sh = 1e-6 * CHINESE_BALLASTLESS.psd_f("crosslevel", f) / (2 * math.pi)
    assert CHINESE_BALLASTLESS.psd("crosslevel", 2 * math.pi * f, 0.75) == pytest.approx(sh / 1.5 ** 2, rel=1e-14)
    assert CHINESE_BALLASTLESS.psd("vertical", 2 * math.pi * 0.001) == 0.0  # outside the fit


# ------------------------------------------------------------------------------------------------ samples

def test_same_seed_same_track_and_generator_accepted():
    a = generate_irregularity("german-low", 500.0, 0.25, seed=42)
    b = generate_irregularity("german-low", 500.0, 0.25, seed=42)
    c = generate_irregularity("german-low", 500.0, 0.25, seed=43)
    d = generate_irregularity("german-low", 500.0, 0.25, seed=np.random.default_rng(42))
    for comp in COMPONENTS:
        np.testing.assert_array_equal(getattr(a, comp), getattr(b, comp))
        np.testing.assert_array_equal(getattr(a, comp), getattr(d, comp))
        assert not np.allclose(getattr(a, comp), getattr(c, comp))
    assert a.x[0] == 0.0 and a.x[-1] == pytest.approx(500.0) and a.vertical.size == 2001


@pytest.mark.parametrize("spectrum, band", [("german-high", (1.0, 120.0)), ("chinese-ballastless", (2.0, 200.0))])
def test_variance_over_one_period_equals_band_integral(spectrum, band):
    period = 2 * band[1] * 10  # L_p = length when length > 2 λ_max
    irr = generate_irregularity(spectrum, period - 0.2, 0.2, band, seed=9)
    assert irr.attrs["period_m"] == pytest.approx(period)
    for comp in COMPONENTS:
        assert np.var(getattr(irr, comp)) == pytest.approx(band_variance(spectrum, comp, band), rel=2e-3)


def test_psd_per_band_within_ten_percent_german_high():
    checks = psd_band_checks("german-high", seeds=(1, 2, 3))
    assert len(checks) == 20
    bad = [(c.metric, c.value, c.reference) for c in checks if not c.passed]
    assert not bad


def test_band_limits_are_respected():
    irr = generate_irregularity("german-low", 2000.0 - 0.5, 0.5, (10.0, 20.0), seed=1)
    for comp in ("vertical", "gauge"):
        X = np.fft.rfft(getattr(irr, comp))
        w = 2 * math.pi * np.fft.rfftfreq(irr.vertical.size, irr.dx)
        dw = w[1]
        outside = (w < 2 * math.pi / 20 - dw) | (w > 2 * math.pi / 10 + dw)
        assert np.max(np.abs(X[outside])) < 1e-9 * np.max(np.abs(X))


def test_rails_from_components_and_signs():
    irr = generate_irregularity("german-low", 300.0, 0.1, seed=3)
    np.testing.assert_allclose(irr.z_left - irr.z_right, 2 * irr.b * irr.crosslevel, atol=1e-15)
    np.testing.assert_allclose(0.5 * (irr.z_left + irr.z_right), irr.vertical, atol=1e-15)
    np.testing.assert_allclose(irr.y_left - irr.y_right, irr.gauge, atol=1e-15)
    np.testing.assert_allclose(0.5 * (irr.y_left + irr.y_right), irr.alignment, atol=1e-15)
    ds = irr.to_dataset()
    assert ds.rail_irregularity_z.dims == ("rail", "x") and list(ds.rail.values) == ["left", "right"]
    assert ds.track_crosslevel.attrs["units"] == "rad" and ds.rail_irregularity_y.attrs["units"] == "m"
    assert ds.attrs["rms_vertical"] == pytest.approx(np.std(irr.vertical))


def test_interpolation_kernel():
    irr = generate_irregularity("german-low", 50.0, 0.25, seed=4, x0=-10.0)
    tab = irr.rail_table()
    out = np.empty(8)
    for x in (-10.0, -3.33, 12.7, 40.0):
        irregularity_at(irr.x0, irr.dx, tab, x, out)
        for k in range(4):
            assert out[k] == pytest.approx(np.interp(x, irr.x, tab[:, k]), abs=1e-15)
    irregularity_at(irr.x0, irr.dx, tab, 1000.0, out)
    assert np.all(out == 0.0)


def test_bad_generation_arguments():
    with pytest.raises(ValueError, match="spacing: must be <= half the shortest wavelength"):
        generate_irregularity("german-low", 100.0, 0.8, (1.0, 120.0))
    with pytest.raises(ValueError, match="wavelength_band: the chinese-ballastless spectrum is defined for 2–200 m"):
        generate_irregularity("chinese-ballastless", 100.0, 0.1, (1.0, 120.0))
    with pytest.raises(ValueError, match="spectrum: must be one of"):
        generate_irregularity("german-medium", 100.0)


def test_target_psd_band_cut():
    w = np.array([0.01, 1.0, 10.0])
    s = target_psd("german-low", "vertical", w, band=(1.0, 120.0))
    assert s[0] == 0.0 and s[2] == 0.0 and s[1] > 0


def test_psd_estimator_recovers_a_sine():
    dx, lam, amp = 0.25, 8.0, 2e-3
    x = dx * np.arange(8192)
    w, S = estimate_psd(amp * np.sin(2 * math.pi * x / lam), dx, 512.0)
    assert np.sum(S) * (w[1] - w[0]) == pytest.approx(amp ** 2 / 2, rel=0.02)  # variance a²/2


# --------------------------------------------------------------------------------------------------- CSV

def test_csv_import_in_mm(tmp_path):
    x = np.array([0.0, 0.5, 1.0, 1.5, 2.5])  # last step irregular: resampled on 0.5 m
    zl, zr, yl, yr = 1.0 + x, 1.0 - x, 0.2 * x, -0.2 * x
    p = tmp_path / "m.csv"
    p.write_text("x,z_left,z_right,y_left,y_right\n" + "\n".join(
        f"{a},{b},{c},{d},{e}" for a, b, c, d, e in zip(x, zl, zr, yl, yr)))
    irr = read_irregularity_csv(p, unit="mm", b=0.75)
    assert irr.dx == 0.5 and irr.x[-1] == pytest.approx(2.5)
    np.testing.assert_allclose(irr.z_left, 1e-3 * (1.0 + irr.x))
    np.testing.assert_allclose(irr.vertical, 1e-3)
    np.testing.assert_allclose(irr.crosslevel, 1e-3 * irr.x / 0.75)
    np.testing.assert_allclose(irr.gauge, 0.4e-3 * irr.x)
    np.testing.assert_allclose(irr.alignment, 0.0, atol=1e-18)


@pytest.mark.parametrize("text, message", [
    ("0,0,0,0,0\n1,0,0,0\n", "line 2: expected 5 columns"),
    ("0,0,0,0,0\n0,1,1,1,1\n", "line 2: x must increase strictly"),
    ("x,a,b,c,d\n0,0,0,0,0\n1,zz,0,0,0\n", "line 3: expected 5 numbers"),
    ("0,0,0,0,0\n", "needs at least 2 data rows"),
])
def test_csv_errors_name_the_line(tmp_path, text, message):
    p = tmp_path / "bad.csv"
    p.write_text(text)
    with pytest.raises(ValueError, match=message):
        read_irregularity_csv(p)


# ------------------------------------------------------------------------------------- scenario table

def test_spec_defaults_and_toml_table():
    assert track_spec_of(load_scenario("wind-bridge")) == TrackSpec()  # no [track] table: the default
    spec = track_spec_of(load_scenario("case-study"))
    assert spec.irregularity.spectrum == "german-low"
    assert spec.irregularity.band == (1.0, 120.0) and spec.irregularity.spacing == 0.1
    assert IrregularitySpec(spectrum="chinese-ballastless").band == (2.0, 120.0)
    t = parse_track_spec({"irregularity": {"spectrum": "german-high", "wavelength_band": [2.0, 80.0],
                                           "spacing": 0.2, "length": 900.0}})
    assert t.irregularity.band == (2.0, 80.0) and t.irregularity.length == 900.0


@pytest.mark.parametrize("table, message", [
    ({"spacing": -1.0}, "track.irregularity.spacing: must be > 0 m, got -1"),
    ({"spectrum": "german-medium"}, "track.irregularity.spectrum: must be one of"),
    ({"wavelength_band": [50.0, 10.0]}, "track.irregularity.wavelength_band[1]: must be > the shortest wavelength"),
    ({"wavelength_band": [1.0]}, "track.irregularity.wavelength_band: must list exactly 2 values"),
    ({"spectrum": "chinese-ballastless", "wavelength_band": [1.0, 120.0]},
     "track.irregularity.wavelength_band: the chinese-ballastless spectrum is fitted for 2–200 m"),
    ({"spacing": 0.8}, "track.irregularity.spacing: must be <= half the shortest wavelength (0.5 m), got 0.8 m"),
    ({"spectrum": "csv"}, "track.irregularity.csv: required when spectrum = 'csv'"),
    ({"csv": "a.csv"}, "track.irregularity.csv: only used with spectrum = 'csv'"),
    ({"csv_unit": "cm", "spectrum": "csv", "csv": "a.csv"}, "track.irregularity.csv_unit: must be one of"),
    ({"lenght": 3.0}, "track.irregularity.lenght: unknown key (did you mean 'length'?)"),
    ({"half_gauge": float("nan")}, "track.irregularity.half_gauge: must be a finite number in m"),
])
def test_spec_errors_name_the_field(table, message):
    with pytest.raises(ScenarioError) as exc:
        parse_track_spec({"irregularity": table})
    assert str(exc.value).startswith(message), str(exc.value)


def test_default_range_covers_the_whole_run():
    sc = load_scenario("case-study")
    spec = IrregularitySpec()
    x0, length = irregularity_range(sc, spec)
    tr = sc.train
    train_len = sum(tr.cars[c].length for c in tr.consist)
    assert x0 == pytest.approx(-tr.approach - train_len - spec.margin)
    assert x0 + length == pytest.approx(sc.bridge.length + train_len + tr.speed * sc.analysis.tail + spec.margin)
    assert irregularity_range(sc, IrregularitySpec(start=-5.0, length=100.0)) == (-5.0, 100.0)
    matrices = SimpleNamespace(bridge=SimpleNamespace(), train=None, seed=0)
    with pytest.raises(ScenarioError, match="track.irregularity.length: required for a bridge given as matrices"):
        irregularity_range(matrices, spec)


def test_scenario_track_table_is_used(tmp_path):
    p = tmp_path / "meas.csv"
    p.write_text("0,1,1,0,0\n10,1,1,0,0\n")
    csv_spec = TrackSpec(irregularity=IrregularitySpec(spectrum="csv", csv="meas.csv", csv_unit="mm", spacing=1.0))
    sc = SimpleNamespace(track=csv_spec, base_dir=tmp_path, seed=0, bridge=SimpleNamespace(length=30.0), train=None)
    irr = irregularity_for_scenario(sc)
    assert irr.source == "csv:meas.csv" and irr.vertical.size == 11 and np.allclose(irr.vertical, 1e-3)
    none = SimpleNamespace(track=TrackSpec(irregularity=IrregularitySpec(spectrum="none")), seed=1,
                           bridge=SimpleNamespace(length=30.0), train=None)
    irr = irregularity_for_scenario(none)
    assert irr.x[0] == -20.0 and irr.x[-1] == pytest.approx(50.0) and not np.any(irr.z_left)
    sc.track = TrackSpec(irregularity=IrregularitySpec(spectrum="csv", csv="missing.csv"))
    with pytest.raises(ScenarioError, match=r"track.irregularity.csv \(missing.csv\): file not found"):
        irregularity_for_scenario(sc)


# ---------------------------------------------------------------------------------------------------- CLI

def test_cli_writes_netcdf_figure_and_rms(tmp_path, capsys):
    out = tmp_path / "irr.nc"
    assert main(["track", "irregularity", "case-study", "--out", str(out), "--plot"]) == 0
    text = capsys.readouterr().out
    assert "RMS vertical" in text and "RMS gauge" in text and "seed 2024" in text
    assert out.is_file() and out.with_suffix(".png").is_file()
    ds = read_results(out)
    assert ds.rail_irregularity_z.attrs["units"] == "m" and ds.attrs["seed"] == 2024
    sc = load_scenario("case-study")  # starts behind the last axle: approach + 8 cars + 20 m margin
    assert ds.x.values[0] == pytest.approx(-(sc.train.approach + 200.0 + 20.0))
    ref = irregularity_for_scenario(sc)  # same seed → same track
    np.testing.assert_array_equal(ds.rail_irregularity_z.values[0], ref.z_left)
    rms_mm = float(text.split("RMS vertical")[1].split("mm")[0])
    assert rms_mm == pytest.approx(1e3 * np.std(ref.vertical), abs=1e-3)


def test_cli_bad_input_exit_2_and_no_file(tmp_path, capsys):
    bad = tmp_path / "irr.txt"
    assert main(["track", "irregularity", "case-study", "--out", str(bad)]) == 2
    assert "--out: must be a NetCDF file name ending in .nc" in capsys.readouterr().err
    assert not bad.exists()
    out = tmp_path / "x.nc"
    assert main(["track", "irregularity", "no-such-scenario", "--out", str(out)]) == 2
    assert capsys.readouterr().err.startswith("error: scenario: unknown built-in")
    assert not out.exists() and list(tmp_path.iterdir()) == []
