"""Built-in vehicles (wvb/vehicle/data/*.toml) and loading vehicle files."""

from __future__ import annotations

import tomllib
from importlib import resources
from pathlib import Path

from pydantic import ValidationError

from wvb.schema import ScenarioError, did_you_mean, format_validation_error
from wvb.vehicle.spec import VehicleSpec


def builtin_vehicles() -> list[str]:
    """Names of the built-in vehicle files."""
    return sorted(p.name[:-5] for p in resources.files("wvb.vehicle.data").iterdir() if p.name.endswith(".toml"))


def load_vehicle(source: str | Path, base_dir: str | Path = ".", field: str = "vehicle") -> VehicleSpec:
    """A VehicleSpec from a built-in name or a TOML file (relative to ``base_dir``); ScenarioError naming ``field``."""
    names = builtin_vehicles()
    if str(source) in names:
        text = resources.files("wvb.vehicle.data").joinpath(f"{source}.toml").read_text()
    else:
        p = Path(base_dir) / str(source)
        if not p.is_file():
            raise ScenarioError(f"{field}: unknown vehicle '{source}'{did_you_mean(source, names)}; expected a "
                                f"TOML file or one of {', '.join(names)}")
        text = p.read_text(encoding="utf-8")
    try:
        return VehicleSpec.model_validate(tomllib.loads(text))
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"{field}: TOML syntax error in '{source}': {exc}") from None
    except ValidationError as exc:
        msg = format_validation_error(exc, root=VehicleSpec)
        raise ScenarioError(f"{field} '{source}': {msg}") from None
