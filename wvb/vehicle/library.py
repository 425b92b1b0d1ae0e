"""Built-in vehicles (wvb/vehicle/data/*.toml) and loading vehicle files."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from pydantic import ValidationError

from wvb import inputfiles
from wvb.schema import ScenarioError, did_you_mean, format_validation_error
from wvb.vehicle.spec import VehicleSpec


def builtin_vehicles() -> list[str]:
    """Names of the built-in vehicle files."""
    return sorted(p.name[:-5] for p in resources.files("wvb.vehicle.data").iterdir() if p.name.endswith(".toml"))


#: vehicle specs already validated in this process, by the text of their file
_VALIDATED: dict[str, VehicleSpec] = {}


def load_vehicle(source: str | Path, base_dir: str | Path = ".", field: str = "vehicle") -> VehicleSpec:
    """A VehicleSpec from a built-in name or a TOML file (relative to ``base_dir``, the scenario's folder);
    ScenarioError naming ``field`` for an unknown name, a file that cannot be read (a folder, no permission,
    not UTF-8), a TOML syntax error or nesting too deep, and a bad vehicle table."""
    names = builtin_vehicles()
    if str(source) in names:
        text = resources.files("wvb.vehicle.data").joinpath(f"{source}.toml").read_text(encoding="utf-8")
    else:
        p = Path(str(source)).expanduser()
        if not (p if p.is_absolute() else Path(base_dir) / p).exists():
            raise ScenarioError(f"{field}: unknown vehicle '{source}'{did_you_mean(source, names)}; expected a "
                                f"TOML file or one of {', '.join(names)}")
        p = inputfiles.resolve(source, base_dir, field, expected="a vehicle TOML file")
        text = inputfiles.read_text(p, field, shown=str(source))
    if text in _VALIDATED:  # a train of eight cars reads the same two files eight times each
        return _VALIDATED[text].model_copy(deep=True)
    data = inputfiles.parse_toml(text, field, file=str(source))
    try:
        spec = VehicleSpec.model_validate(data)
        if len(_VALIDATED) > 64:
            _VALIDATED.clear()
        _VALIDATED[text] = spec
        return spec.model_copy(deep=True)
    except ValidationError as exc:
        msg = format_validation_error(exc, root=VehicleSpec)
        raise ScenarioError(f"{field} '{source}': {msg}") from None
    except RecursionError:  # a table nested deeper than the validator follows
        raise ScenarioError(f"{field} '{source}': the vehicle table is nested too deeply") from None
