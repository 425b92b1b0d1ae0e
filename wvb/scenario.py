"""Scenario files: TOML validated by pydantic models.

Every field is SI (m, kg, s, N, Pa, rad) except speeds in km/h, whose names end in ``_kmh``. Each field
carries its unit in ``json_schema_extra["unit"]`` so that error messages can name it. Unknown keys are
errors with a "did you mean" suggestion; all errors surface as a one-line :class:`ScenarioError`.
"""

from __future__ import annotations

import difflib
import math
from contextvars import ContextVar
import tomllib
from importlib import resources
from pathlib import Path
from typing import Annotated, Literal, Union

from pydantic import BaseModel, Field, PrivateAttr, ValidationError, model_validator

from wvb.schema import F, FieldProblem, ScenarioError, Strict  # noqa: F401  (re-exported)
from wvb.track.spec import TrackSpec
from wvb.wind.spec import Wind


# ---------------------------------------------------------------------------------------------- bridge


class Material(Strict):
    E: float = F(..., "Pa", gt=0, description="Young's modulus")
    poisson: float = F(0.2, "-", ge=0, lt=0.5, description="Poisson's ratio (G = E / 2(1+ν))")
    density: float = F(2600.0, "kg/m^3", gt=0)


class BoxSection(Strict):
    """Single-cell box girder from its outline (see wvb.bridge.sections.box_girder_section)."""

    type: Literal["box"] = "box"
    height: float = F(..., "m", gt=0)
    top_width: float = F(..., "m", gt=0)
    bottom_width: float = F(..., "m", gt=0)
    top_slab: float = F(..., "m", gt=0)
    bottom_slab: float = F(..., "m", gt=0)
    web: float = F(..., "m", gt=0)
    web_top_spacing: float | None = F(None, "m", gt=0)
    cantilever_thickness: float | None = F(None, "m", gt=0)


class RectangularSection(Strict):
    """Solid rectangle: ``width`` along the member's local y, ``depth`` along local z."""

    type: Literal["rectangular"] = "rectangular"
    width: float = F(..., "m", gt=0)
    depth: float = F(..., "m", gt=0)


class GeneralSection(Strict):
    type: Literal["general"] = "general"
    A: float = F(..., "m^2", gt=0)
    Iy: float = F(..., "m^4", gt=0)
    Iz: float = F(..., "m^4", gt=0)
    J: float = F(..., "m^4", gt=0)
    mass_per_length: float | None = F(None, "kg/m", gt=0, description="default density·A")
    polar_mass_per_length: float | None = F(None, "kg m^2/m", gt=0)
    Ay: float = F(0.0, "m^2", ge=0)
    Az: float = F(0.0, "m^2", ge=0)


SectionSpec = Annotated[Union[BoxSection, RectangularSection, GeneralSection], Field(discriminator="type")]


class TrackLine(Strict):
    name: str = F(..., "-", min_length=1)
    y: float = F(..., "m", description="lateral offset of the track centre from the girder axis")
    height: float = F(0.0, "m", description="rail level above the girder axis")


class Bearings(Strict):
    stiffness: list[float] = F([5e9, 5e9, 5e9, 4e10, 0.0, 0.0], "N/m, N m/rad", min_length=6, max_length=6,
                               description="kx, ky, kz, krx, kry, krz of one bearing line (global axes)")
    offset: float | None = F(None, "m", ge=0, description="bearing level below the girder axis "
                                                          "(default: the girder's centroid height)")
    per_support: list[list[float]] | None = F(None, "N/m, N m/rad", description="one six-component stiffness "
                                              "per support line (overrides `stiffness`), from x = 0")

    @model_validator(mode="after")
    def _nonneg(self):
        for i, k in enumerate(self.stiffness):
            if not (k >= 0) or not math.isfinite(k):
                raise FieldProblem(f"stiffness[{i}]", f"must be >= 0 N/m (N m/rad), got {k}")
        if self.stiffness[2] <= 0:
            raise FieldProblem("stiffness[2]", f"vertical bearing stiffness must be > 0 N/m, got {self.stiffness[2]}")
        for s, row in enumerate(self.per_support or []):
            if len(row) != 6:
                raise FieldProblem(f"per_support[{s}]", f"must have 6 components (kx, ky, kz, krx, kry, krz), "
                                                        f"got {len(row)}")
            for i, k in enumerate(row):
                if not (k >= 0) or not math.isfinite(k) or (i == 2 and k <= 0):
                    raise FieldProblem(f"per_support[{s}][{i}]", f"must be {'>' if i == 2 else '>='} 0 N/m "
                                                                 f"(N m/rad), got {k}")
        return self


class Piers(Strict):
    height: float = F(..., "m", gt=0)
    section: SectionSpec = F(RectangularSection(width=6.0, depth=2.5), "-",
                             description="width = lateral, depth = longitudinal")
    material: Material = F(Material(E=3.25e10), "-")
    elements: int = F(4, "-", ge=1)


class Damping(Strict):
    ratio: float = F(0.02, "-", ge=0, lt=1, description="modal damping ratio of every mode")
    ratios: list[Annotated[float, Field(ge=0, lt=1)]] | None = F(None, "-", description="per-mode ratios")
    rayleigh_frequencies: list[Annotated[float, Field(gt=0)]] | None = F(
        None, "Hz", min_length=2, max_length=2, description="Rayleigh damping with `ratio` at these two frequencies")

    @model_validator(mode="after")
    def _distinct(self):
        rf = self.rayleigh_frequencies
        if rf is not None and abs(rf[0] - rf[1]) <= 1e-6 * max(rf):
            raise FieldProblem("rayleigh_frequencies", f"must be two different frequencies in Hz, got {rf}")
        return self


class Modes(Strict):
    count: int = F(30, "-", ge=1)
    reduction: Literal["none", "guyan"] = F("none", "-")
    masters: list[Literal["ux", "uy", "uz", "rx", "ry", "rz"]] = F(["ux", "uy", "uz", "rx"], "-",
                                                                   min_length=1)


class Monitor(Strict):
    name: str = F(..., "-")
    x: float = F(..., "m")
    line: str = F("deck", "-")


class GirderBridge(Strict):
    """A straight girder on bearings over one or more spans, optionally on piers."""

    type: Literal["girder"] = "girder"
    spans: list[Annotated[float, Field(gt=0)]] = F(..., "m", min_length=1)
    continuous: bool = False
    elements_per_span: int = F(20, "-", ge=2)
    material: Material
    section: SectionSpec
    secondary_dead_load: float = F(0.0, "kg/m", ge=0, description="ballast, track, parapets, … per length")
    sdl_gyration_radius: float = F(0.0, "m", ge=0, description="radius of gyration of the secondary dead load")
    mass_model: Literal["consistent", "lumped"] = "consistent"
    shear_deformation: bool = False
    rail_transition: float = F(3.0, "m", ge=0, description="length over which the continuous rail bridges the "
                               "step between girder ends, and between the abutments and the approach track "
                               "(about π/β of the rail on its fastenings); 0 = rails follow each girder")
    track_lines: list[TrackLine] = F(..., "-", min_length=1)
    bearings: Bearings = Bearings()
    piers: Piers | None = None
    damping: Damping = Damping()
    modes: Modes = Modes()
    monitors: list[Monitor] | None = None

    @property
    def length(self) -> float:
        return float(sum(self.spans))

    @model_validator(mode="after")
    def _names_and_monitors(self):
        _unique(self.track_lines, "track_lines")
        _unique(self.monitors or [], "monitors")
        for i, m in enumerate(self.monitors or []):
            if not 0.0 <= m.x <= self.length:
                raise FieldProblem(f"monitors[{i}].x", f"must lie on the girder, 0 <= x <= {self.length:g} m, got {m.x}")
        return self


def _unique(items, field: str) -> None:
    """Names in a list of tables must differ (raises FieldProblem)."""
    seen = set()
    for i, it in enumerate(items):
        if it.name in seen:
            raise FieldProblem(f"{field}[{i}].name", f"duplicate name '{it.name}'; names must be unique")
        seen.add(it.name)


class MatrixTrackLine(Strict):
    name: str = F(..., "-", min_length=1)
    nodes: list[int] = F(..., "-", min_length=2, description="girder node ids in order along x")
    y: float = F(0.0, "m")
    height: float = F(0.0, "m")


class MatrixBridge(Strict):
    """An external model given as mass and stiffness matrices with a node/DOF map."""

    type: Literal["matrices"] = "matrices"
    stiffness: str = F(..., "-", description="Matrix Market (.mtx) or Harwell-Boeing (.hb/.rb) file")
    mass: str = F(..., "-")
    dof_map: str = F(..., "-", description="CSV or JSON: node, x, y, z, dof_ux … dof_rz (-1 = absent)")
    track_lines: list[MatrixTrackLine] = F(..., "-", min_length=1)
    damping: Damping = Damping()
    modes: Modes = Modes()
    monitors: list[Monitor] | None = None


BridgeSpec = Annotated[Union[GirderBridge, MatrixBridge], Field(discriminator="type")]


# ---------------------------------------------------------------------------------------------- train


class CarSpec(Strict):
    """A rail car: a multibody ``vehicle`` (built-in name or TOML file), or axles for the axle-load models
    (the sprung-mass model lumps each axle into a quarter car)."""

    vehicle: str | None = F(None, "-", description="multibody model: built-in vehicle or TOML file")
    length: float = F(25.0, "m", gt=0, description="coupler to coupler")
    bogie_distance: float = F(17.5, "m", gt=0, description="distance between bogie centres")
    wheelbase: float = F(2.5, "m", gt=0)
    axle_load: float | None = F(None, "N", gt=0, description="static axle load (axle-load models)")
    unsprung_mass: float = F(2000.0, "kg", gt=0, description="wheelset and its share of the primary parts")
    suspension_stiffness: float = F(1.0e6, "N/m", gt=0, description="equivalent suspension per axle")
    suspension_damping: float = F(2.0e4, "N s/m", ge=0)

    @model_validator(mode="after")
    def _geometry(self):
        if self.bogie_distance + self.wheelbase > self.length:
            raise FieldProblem("bogie_distance", f"bogie_distance + wheelbase must be <= length = {self.length} m, "
                                                 f"got {self.bogie_distance + self.wheelbase} m")
        if self.axle_load is not None and self.axle_load / 9.81 <= self.unsprung_mass:
            raise FieldProblem("unsprung_mass", f"must be < axle_load/g = {self.axle_load / 9.81:.0f} kg, "
                                                f"got {self.unsprung_mass} kg")
        return self


class WheelRail(Strict):
    """Wheel–rail contact of the multibody model.

    Default: S1002 wheels on 60E1 rails at 1:40 with the 1360 mm back-to-back distance S1002 is defined
    for (equivalent conicity ≈ 0.18 at 3 mm). The paper's LMA/CHN60 pair has no public definition to
    build from; S1002 with the CRH's 1353 mm back-to-back runs on its flat tread (conicity ≈ 0.02) and
    the CRH-type car then shows car-body hunting from about 190 km/h in the linear analysis.
    """

    geometry: Literal["profiles", "conical"] = F("profiles", "-", description="real profiles, or a cone of "
                                                  "the given conicity on knife-edge rails")
    wheel: str = F("S1002", "-", description="wheel profile (built-in name or CSV file)")
    rail: str = F("60E1", "-", description="rail profile (built-in name or CSV file)")
    inclination: float = F(1.0 / 40.0, "-", gt=0, lt=0.2, description="rail inclination (1/40)")
    gauge: float = F(1.435, "m", gt=1.0, lt=2.0)
    back_to_back: float = F(1.360, "m", gt=1.0, lt=2.0)
    conicity: float = F(0.1, "-", gt=0, lt=1, description="equivalent conicity (conical geometry)")
    creep_law: Literal["fastsim", "fastsim-table", "kalker-linear", "shen-hedrick-elkins"] = "fastsim"
    friction: float = F(0.3, "-", gt=0, le=1.0, description="wheel-rail friction coefficient")
    youngs_modulus: float = F(2.06e11, "Pa", gt=0)
    poisson: float = F(0.28, "-", gt=0, lt=0.5)


class Train(Strict):
    model: Literal["moving-forces", "sprung-masses", "multibody"] = "moving-forces"
    speed_kmh: float = F(..., "km/h", gt=0)
    track: str = F(..., "-", description="name of the bridge track line the train runs on")
    consist: list[str] = F(..., "-", min_length=1)
    cars: dict[str, CarSpec] = F(..., "-", min_length=1)
    approach: float = F(10.0, "m", ge=0, description="rigid track ahead of the bridge before the first axle")
    contact_stiffness: float = F(1.5e9, "N/m", gt=0, description="linearized wheel-rail contact stiffness "
                                 "(axle-load models)")
    wheel_rail: WheelRail = WheelRail()

    @model_validator(mode="after")
    def _consist(self):
        for i, name in enumerate(self.consist):
            if name not in self.cars:
                raise FieldProblem(f"consist[{i}]", f"unknown car '{name}'{_did_you_mean(name, self.cars)}; "
                                                    f"expected one of {sorted(self.cars)}")
        for name, car in self.cars.items():
            if self.model == "multibody" and car.vehicle is None:
                raise FieldProblem(f"cars.{name}.vehicle", "required for model = \"multibody\" (a built-in "
                                                           "vehicle such as 'crh-motor', or a TOML file)")
            if self.model != "multibody" and car.axle_load is None:
                raise FieldProblem(f"cars.{name}.axle_load", f"required for model = \"{self.model}\" "
                                                             f"(static axle load in N)")
        return self

    @property
    def speed(self) -> float:
        """Train speed [m/s]."""
        return self.speed_kmh / 3.6


# ---------------------------------------------------------------------------------------------- analysis


class Analysis(Strict):
    dt: float = F(1e-3, "s", gt=0)
    integrator: Literal["zhai", "newmark"] = F("zhai", "-", description="zhai (explicit) or newmark (average "
                                               "acceleration; multibody: the accelerations iterated every step)")
    solver: Literal["dbc", "eft"] = F("dbc", "-", description="multibody train: dbc = vehicle and bridge modes "
                                      "in one system (dummy-body coupling); eft = partitioned, bridge by "
                                      "Newmark with the wheel-rail forces iterated every step")
    eft_tolerance: float = F(1e-6, "-", gt=0, lt=0.1, description="relative change of the generalized contact "
                             "forces that ends the EFT iteration (and of the accelerations, the Newmark one)")
    eft_max_iterations: int = F(50, "-", ge=1)
    duration: float | None = F(None, "s", gt=0, description="default: until the last axle leaves + tail")
    tail: float = F(1.0, "s", ge=0, description="free vibration after the last axle leaves the bridge")
    output_every: int = F(1, "-", ge=1, description="record every n-th step")

    @model_validator(mode="after")
    def _steps(self):
        if self.duration is not None and self.duration < self.dt:
            raise FieldProblem("duration", f"must be >= dt = {self.dt:g} s (at least one step), got {self.duration:g} s")
        return self


class Sweep(Strict):
    """Runs of the same scenario for several train speeds and tracks (every combination)."""

    speeds_kmh: list[Annotated[float, Field(gt=0)]] | None = F(None, "km/h", min_length=1)
    tracks: list[str] | None = F(None, "-", min_length=1, description="track line names")


class Scenario(Strict):
    name: str = F(..., "-")
    description: str = ""
    seed: int = F(0, "-", ge=0)
    bridge: BridgeSpec
    train: Train | None = None
    track: TrackSpec | None = None
    wind: Wind | None = None
    analysis: Analysis = Analysis()
    sweep: Sweep | None = None

    _text: str = PrivateAttr(default="")
    _base_dir: Path = PrivateAttr(default=Path("."))

    @model_validator(mode="after")
    def _links(self):
        names = [t.name for t in self.bridge.track_lines]
        if self.train is not None and self.train.track not in names:
            raise FieldProblem("train.track", f"unknown track line '{self.train.track}'"
                                              f"{_did_you_mean(self.train.track, names)}; expected one of {names}")
        if self.sweep is not None:
            if self.train is None:
                raise FieldProblem("sweep", "needs a [train] (it varies the train's speed and track)")
            for i, t in enumerate(self.sweep.tracks or []):
                if t not in names:
                    raise FieldProblem(f"sweep.tracks[{i}]", f"unknown track line '{t}'{_did_you_mean(t, names)}; "
                                                             f"expected one of {names}")
        for i, m in enumerate(self.bridge.monitors or []):
            if m.line != "deck" and m.line not in names:
                raise FieldProblem(f"bridge.monitors[{i}].line",
                                   f"unknown line '{m.line}'; expected 'deck' or one of {names}")
        return self

    @property
    def text(self) -> str:
        """The scenario's TOML text as loaded."""
        return self._text

    @property
    def base_dir(self) -> Path:
        return self._base_dir


# ---------------------------------------------------------------------------------------------- loading


def builtin_names() -> list[str]:
    """Names of the scenarios shipped in wvb/scenarios."""
    return sorted(p.name[:-5] for p in resources.files("wvb.scenarios").iterdir() if p.name.endswith(".toml"))


def builtin_text(name: str) -> str:
    names = builtin_names()
    if name not in names:
        raise ScenarioError(f"scenario: unknown built-in '{name}'{_did_you_mean(name, names)}; "
                            f"expected a file path or one of {', '.join(names)}")
    return resources.files("wvb.scenarios").joinpath(f"{name}.toml").read_text()


def load_scenario(source: str | Path) -> Scenario:
    """Load a scenario from a TOML file path or a built-in name; raises :class:`ScenarioError`."""
    p = Path(source)
    # a folder of that name (e.g. the results of an earlier `wvb run`) does not hide a built-in scenario
    if p.suffix == ".toml" or p.is_file() or (p.exists() and str(source) not in builtin_names()):
        if not p.is_file():
            raise ScenarioError(f"scenario: file '{p}' not found; expected a TOML file or a built-in name")
        try:
            text = p.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            raise ScenarioError(f"{p}: not a UTF-8 text file; expected a TOML scenario") from None
        base = p.resolve().parent
        label = str(p)
    else:
        text, base, label = builtin_text(str(source)), Path("."), str(source)
    return parse_scenario(text, base_dir=base, label=label)


def parse_scenario(text: str, base_dir: Path | str = ".", label: str = "scenario") -> Scenario:
    """Validate TOML text into a :class:`Scenario`; one-line :class:`ScenarioError` on any problem."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"{label}: TOML syntax error: {exc}") from None
    try:
        sc = Scenario.model_validate(data)
    except ValidationError as exc:
        raise ScenarioError(format_validation_error(exc, data)) from None
    sc._text = text
    sc._base_dir = Path(base_dir)
    return sc


# ---------------------------------------------------------------------------------------------- messages


def _did_you_mean(word: str, options) -> str:
    m = difflib.get_close_matches(str(word), [str(o) for o in options], n=1, cutoff=0.6)
    return f" (did you mean '{m[0]}'?)" if m else ""


def _loc_str(loc) -> str:
    s = ""
    for part in loc:
        if isinstance(part, int):
            s += f"[{part}]"
        else:
            s += ("." if s else "") + str(part)
    return s


_TAGS = {"girder", "matrices", "box", "rectangular", "general"}
_UNIONS = (Union, type(int | None))  # typing.Union and X | Y (types.UnionType)


def _tag_of(cls) -> str | None:
    """The discriminator value of a model: its ``type`` field's default or single Literal value."""
    import typing

    t = getattr(cls, "model_fields", {}).get("type")
    if t is None:
        return None
    if isinstance(t.default, str):
        return t.default
    args = typing.get_args(t.annotation) if typing.get_origin(t.annotation) is Literal else ()
    return args[0] if len(args) == 1 and isinstance(args[0], str) else None


def _nested_models(annotation) -> list:
    """The pydantic models inside an annotation (through Optional, Union, list, dict, Annotated)."""
    import typing

    stack, found = [annotation], []
    while stack:
        a = stack.pop(0)
        if isinstance(a, type) and issubclass(a, BaseModel):
            found.append(a)
            continue
        stack.extend(typing.get_args(a))
    return found


def _is_mapping(annotation) -> bool:
    """Whether an annotation is (an optional) dict, whose next location part is a user's key."""
    import typing

    if typing.get_origin(annotation) is dict:
        return True
    return any(_is_mapping(a) for a in typing.get_args(annotation) if not isinstance(a, type)
               or typing.get_origin(a) is not None)


def _union_members(annotation) -> int:
    """How many non-None members a (top-level) Union annotation has; 1 for anything else."""
    import typing

    if typing.get_origin(annotation) not in _UNIONS:
        return 1
    return sum(a is not type(None) for a in typing.get_args(annotation))


def _walk(loc: tuple, root=None):
    """Follow an error location through the models: (model class, field name, location without tags).

    Discriminator tags (``girder``, ``box`` …) and validator names that pydantic inserts are dropped;
    dict keys (car names) and list indices are kept.
    """
    root = root or _ROOT.get() or Scenario
    cands: list = [root]
    cls, name, kept = root, None, []
    expect_tag = expect_key = lost = False
    for part in loc:
        if isinstance(part, int):
            kept.append(part)
            continue
        part = str(part)
        if part.startswith("function-"):
            continue
        if lost:
            if part not in _TAGS:
                kept.append(part)
            continue
        if expect_key:
            expect_key = False
            kept.append(part)
            continue
        if expect_tag:  # pydantic names the union member it tried: a discriminator value or a type name
            expect_tag = False
            tagged = [c for c in cands if _tag_of(c) == part or c.__name__ == part]
            if tagged:
                cands = tagged
            elif not any(part in getattr(c, "model_fields", {}) for c in cands):
                lost = True  # a non-model member such as 'float' or 'list[float]'
            else:
                kept.append(part)
                lost = True
            continue
        kept.append(part)
        owner = next((c for c in cands if part in getattr(c, "model_fields", {})), None)
        if owner is None:  # an unknown key: report against the first candidate model
            cls, name, lost = cands[0], part, True
            continue
        cls, name = owner, part
        ann = owner.model_fields[part].annotation
        nxt = _nested_models(ann)
        if not nxt:
            lost = True  # a plain field: what follows are list indices
            continue
        expect_key = _is_mapping(ann)
        expect_tag = _union_members(ann) > 1
        cands = nxt
    return cls, name, tuple(kept)


def _strip_tags(loc: tuple) -> tuple:
    """Drop pydantic's discriminator tags and function names from an error location."""
    return _walk(tuple(loc))[2]


def _model_at(loc: tuple):
    """(pydantic model class, field name) at a location, following nested models, lists, dicts and unions."""
    cls, name, _ = _walk(tuple(loc))
    return cls, name


def _nested_model(annotation, tag=None):
    """The model inside an annotation (the one whose ``type`` is ``tag`` for a discriminated union)."""
    found = _nested_models(annotation)
    if not found:
        return None
    if tag is not None:
        for c in found:
            if _tag_of(c) == tag:
                return c
    return found[0]


def _unit(loc: tuple) -> str:
    cls, name = _model_at(loc)
    f = getattr(cls, "model_fields", {}).get(name)
    extra = (f.json_schema_extra or {}) if f is not None else {}
    u = extra.get("unit", "") if isinstance(extra, dict) else ""
    return "" if u in ("-", "") else u


def _num(v) -> str:
    """A bound as written by a person: 0 not 0.0, 1e+06 for a million."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return str(v)
    if isinstance(v, float) and v.is_integer() and abs(v) < 1e6:
        return str(int(v))
    return f"{v:g}"


def _in_unit(unit: str) -> str:
    """' in Pa' — or ' (N/m, N m/rad)' for a list of mixed units."""
    if not unit:
        return ""
    return f" ({unit})" if "," in unit else f" in {unit}"


def _expected(loc: tuple) -> str:
    """What a field takes, e.g. 'a number > 0 Pa', 'a table', "one of 'zhai', 'newmark'"."""
    import typing

    cls, name = _model_at(loc)
    f = getattr(cls, "model_fields", {}).get(name)
    unit = _unit(loc)
    if f is None:
        return f"a value{_in_unit(unit)}"
    ann = f.annotation
    args = [a for a in typing.get_args(ann) if a is not type(None)]
    if typing.get_origin(ann) in _UNIONS and len(args) == 1:
        ann = args[0]
    origin = typing.get_origin(ann)
    if origin is Literal:
        return "one of " + ", ".join(repr(a) for a in typing.get_args(ann))
    if _nested_models(ann) and origin not in (list, dict):
        return "a table"
    kind = {float: "a number", int: "an integer", str: "a string", bool: "true or false"}.get(ann)
    if kind is None:
        kind = "a list" if origin is list else "a table" if origin is dict else "a value"
        return kind + (f" ({unit})" if unit else "")
    ops = {"gt": ">", "ge": ">=", "lt": "<", "le": "<="}
    bounds = [f"{op} {_num(getattr(m, k))}" for m in f.metadata for k, op in ops.items()
              if getattr(m, k, None) is not None]
    if bounds:
        return f"{kind} {' and '.join(bounds)}{(' ' + unit) if unit else ''}"
    return kind + _in_unit(unit)


def _length_limits(loc: tuple) -> tuple[int | None, int | None]:
    cls, name = _model_at(loc)
    f = getattr(cls, "model_fields", {}).get(name)
    lo = hi = None
    for m in getattr(f, "metadata", []) or []:
        lo = getattr(m, "min_length", lo)
        hi = getattr(m, "max_length", hi)
    return lo, hi


_ROOT: ContextVar = ContextVar("wvb_schema_root", default=None)


def format_validation_error(exc: ValidationError, data: dict | None = None, root=None) -> str:
    """One line: ``field.path: what is expected (unit), got what``; the first error plus a count.

    An unknown key comes first: a misspelt key is usually also reported as a missing field, and the
    "did you mean" is the message that helps. ``root`` is the model validated (default Scenario).
    """
    errs = sorted(exc.errors(include_url=False), key=lambda e: e["type"] != "extra_forbidden")
    token = _ROOT.set(root)
    try:
        lines = [_format_one(e) for e in errs]
    finally:
        _ROOT.reset(token)
    more = f" (and {len(lines) - 1} more problem{'s' if len(lines) > 2 else ''})" if len(lines) > 1 else ""
    return " ".join((lines[0] + more).split())  # one line, whatever a message contained


def _got(v) -> str:
    s = repr(v)
    return s if len(s) <= 60 else s[:57] + "..."


def _format_one(e: dict) -> str:
    loc = tuple(e["loc"])
    typ, ctx, got = e["type"], e.get("ctx") or {}, e.get("input")
    path = _loc_str(_strip_tags(loc))
    unit = _unit(loc)
    u = f" {unit}" if unit else ""
    if typ == "value_error" and isinstance(ctx.get("error"), FieldProblem):
        fp = ctx["error"]
        sub = f"{path}.{fp.path}" if path else fp.path
        return f"{sub}: {fp.message}"
    if typ == "extra_forbidden":
        cls, _ = _model_at(loc)  # the walk stops at the unknown key, in the model that lacks it
        known = list(getattr(cls, "model_fields", {}))
        return f"{path}: unknown key{_did_you_mean(loc[-1], known)}; expected one of {', '.join(known)}"
    if typ == "missing":
        cls, name = _model_at(loc)
        f = getattr(cls, "model_fields", {}).get(name)
        about = f" ({f.description})" if f is not None and f.description else ""
        return f"{path}: required field missing; expected {_expected(loc)}{about}"
    bounds = {"greater_than": ">", "greater_than_equal": ">=", "less_than": "<", "less_than_equal": "<="}
    if typ in bounds:
        val = next(iter(ctx.values()))
        return f"{path}: must be {bounds[typ]} {_num(val)}{u}, got {got}"
    if typ == "finite_number":
        return f"{path}: must be a finite number{_in_unit(unit)}, got {got}"
    if typ in ("float_parsing", "float_type", "int_parsing", "int_type", "int_from_float", "bool_parsing",
               "bool_type", "string_type"):
        kind = {"f": "a number", "i": "an integer", "b": "true or false", "s": "a string"}[typ[0]]
        return f"{path}: must be {kind}{_in_unit(unit)}, got {_got(got)}"
    if typ == "literal_error":
        return f"{path}: must be one of {ctx.get('expected')}, got {_got(got)}"
    key = str(ctx.get("discriminator", "'type'")).strip("'\"")
    if typ == "union_tag_invalid":
        return f"{path}.{key}: must be one of {ctx.get('expected_tags')}, got {ctx.get('tag')!r}"
    if typ == "union_tag_not_found":
        tags = _union_tags(loc)
        return f"{path}.{key}: required field missing; expected one of {tags}" if tags else \
            f"{path}.{key}: required field missing"
    if typ in ("too_short", "too_long"):
        lo, hi = _length_limits(loc)
        n = ctx.get("actual_length")
        if lo is not None and lo == hi:
            want = f"exactly {lo}"
        elif typ == "too_short":
            want = f"at least {ctx.get('min_length', lo)}"
        else:
            want = f"at most {ctx.get('max_length', hi)}"
        what = "entr" if ctx.get("field_type") == "Dictionary" else "value"
        plural = {"entr": ("y", "ies"), "value": ("", "s")}[what][want[-2:] != " 1"]
        return f"{path}: must list {want} {what}{plural}{_in_unit(unit)}, got {n}"
    if typ in ("model_type", "model_attributes_type", "dict_type", "list_type"):
        return f"{path}: must be a {'list' if typ == 'list_type' else 'table'}{u and f' ({unit})'}, got {_got(got)}"
    return f"{path}: {e['msg']}{(' (' + unit + ')') if unit else ''}"


def _union_tags(loc: tuple) -> str:
    """"'box', 'rectangular', 'general'" for the discriminated union at ``loc``."""
    cls, name = _model_at(loc)
    f = getattr(cls, "model_fields", {}).get(name)
    tags = [_tag_of(c) for c in _nested_models(f.annotation)] if f is not None else []
    return ", ".join(repr(t) for t in tags if t)
