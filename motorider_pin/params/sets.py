"""The parameter set: a named mapping ``name -> float`` in one convention
(:mod:`motorider_pin.params.schema`), its string options, where each value comes from (file
line or ``--set``), and copies with options and overrides replaced, validated.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from motorider_pin.params.schema import (
    OPTIONS,
    ParameterError,
    _as_float,
    _check_option,
    _did_you_mean,
    all_names,
    group_of,
    schema_of,
)
from motorider_pin.params.validate import validate
from motorider_pin.rider.measured import MEASURED_FIDELITIES
from motorider_pin.rider.measured import PREFIX as BODIES

__all__ = ["ParameterSet"]


@dataclass(frozen=True)
class ParameterSet:
    """A named parameter set in one convention, validated (unless read with ``check=False``).

    Attributes
    ----------
    name : str
        Registry name or file stem.
    convention : str
        Key of :data:`~motorider_pin.params.schema.SCHEMAS`.
    values : dict[str, float]
        Parameter values in SI units (each unit: :data:`~motorider_pin.params.schema.SCHEMAS`).
    source : str
        Provenance: the publication or measurement the values come from.
    origin : str
        Where the set was read from (file path or ``<builtin>``), for error messages.
    """

    name: str
    convention: str
    values: Mapping[str, float]
    source: str = ""
    origin: str = "<builtin>"
    lines: Mapping[str, int] = field(default_factory=dict, repr=False, compare=False)
    overridden: frozenset[str] = field(default_factory=frozenset, repr=False, compare=False)
    options: Mapping[str, str] = field(default_factory=dict)
    #: ``.tir`` tyre property files by wheel ("rear", "front"), absolute paths (validated).
    tyre_files: Mapping[str, str] = field(default_factory=dict)

    def option(self, name: str) -> str:
        """A string option (:data:`~motorider_pin.params.schema.OPTIONS`), or its default."""
        return self.options.get(name, OPTIONS[name][0])

    @property
    def has_rider(self) -> bool:
        """Whether the set describes a rider separately from the rear frame."""
        return "rider.mass" in self.values or self.rider_given_by_bodies

    @property
    def rider_given_by_bodies(self) -> bool:
        """Whether the rider is given by its measured bodies (``rider.bodies.*``)."""
        return BODIES + "upper_body.mass" in self.values

    @property
    def rider_fidelities(self) -> tuple[str, ...]:
        """The rider fidelities this set can be built in (none: the rider is the rear frame's)."""
        if not self.has_rider:
            return ()
        return MEASURED_FIDELITIES if self.rider_given_by_bodies else OPTIONS["rider"]

    @property
    def has_tyres(self) -> bool:
        """Whether the set has tyre force data (for the linear and magic-formula tyres)."""
        return "tyres.rear_cornering_stiffness" in self.values

    @property
    def has_suspension(self) -> bool:
        """Whether the set has front and rear suspension."""
        return "suspension.front_stiffness" in self.values

    def with_options(self, **options: str | None) -> ParameterSet:
        """A copy with string options replaced (``None`` leaves one unchanged).

        Raises
        ------
        ParameterError
            On an unknown option or value, or a rider option on a set without a rider.
        """
        new = dict(self.options)
        for key, val in options.items():
            if val is None:
                continue
            _check_option(key, val, "option")
            if key == "rider" and not self.has_rider:
                raise ParameterError(
                    f"--rider {val}: model '{self.name}' has no rider parameters (its rider is "
                    "part of the rear frame)"
                )
            if key == "rider" and val not in self.rider_fidelities:
                raise ParameterError(
                    f"--rider {val}: model '{self.name}' gives its rider by its measured bodies "
                    f"(rider.bodies), built {' or '.join(self.rider_fidelities)}"
                )
            if key == "tyre" and val != "rigid" and not self.has_tyres:
                raise ParameterError(
                    f"--tyre {val}: model '{self.name}' has no tyre data (tyres.* parameters)"
                )
            new[key] = val
        return ParameterSet(
            self.name,
            self.convention,
            self.values,
            self.source,
            self.origin,
            self.lines,
            self.overridden,
            new,
            self.tyre_files,
        )

    def where(self, key: str) -> str:
        """Where a parameter's value comes from, for error messages (file:line or --set)."""
        if key in self.overridden:
            return f"--set {key}"
        return f"{self.origin}:{self.lines[key]}" if key in self.lines else self.origin

    def with_overrides(self, overrides: Mapping[str, float], check: bool = True) -> ParameterSet:
        """Return a copy with some values replaced (``--set NAME=VALUE``), validated.

        ``check=False`` leaves the validation to the caller (:func:`build_vehicle` validates
        the set it builds once, after its options and overrides are applied).

        Raises
        ------
        ParameterError
            If a name is not a parameter of this set's convention, or the result breaks a rule.
        """
        schema = schema_of(self.convention, self.values)
        values = dict(self.values)
        for key, val in overrides.items():
            if key not in schema:
                if group_of(key) == "rider" and self.rider_given_by_bodies:
                    raise ParameterError(
                        f"--set {key}: model '{self.name}' gives its rider by its measured "
                        "bodies (rider.bodies.*), not by anthropometry"
                    )
                if key in all_names(self.convention):
                    raise ParameterError(
                        f"--set {key}: model '{self.name}' has no {group_of(key)} group"
                    )
                raise ParameterError(
                    f"--set {key}: unknown parameter for a {self.convention} set"
                    f"{_did_you_mean(key, schema)}"
                )
            values[key] = _as_float(val, key, f"--set {key}")
        out = ParameterSet(
            self.name,
            self.convention,
            values,
            self.source,
            self.origin,
            self.lines,
            self.overridden | frozenset(overrides),
            self.options,
            self.tyre_files,
        )
        if check:
            validate(out)
        return out

    def as_dict(self) -> dict[str, float]:
        """Values in schema order, as plain floats (for JSON output)."""
        return {k: float(self.values[k]) for k in schema_of(self.convention, self.values)}
