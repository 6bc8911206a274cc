"""The scenario: every input of a run, validated, in SI units.

A scenario is a TOML file whose tables mirror the models below (``[domain]``,
``[ice]``, ``[water]``, ``[contact]``, ``[hydro]``, ``[time]``, ``[output]``,
``[guard]``). Unknown keys, wrong types and out-of-range values are refused
with a :class:`ScenarioError` that names the file, the line, the key, the
value and what is allowed.
"""

from __future__ import annotations

import difflib
import math
import re
import tomllib
import typing
from importlib import resources
from pathlib import Path
from typing import Annotated, ClassVar, Literal

import numpy as np
import tomli_w
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

Vector3 = Annotated[list[float], Field(min_length=3, max_length=3)]


class ScenarioError(ValueError):
    """A scenario that cannot be used; the message names the key and what is allowed."""


class ScenarioWarning(UserWarning):
    """A scenario that runs but may not give what was meant; the message says what to check."""


def _scalar_types(annotation) -> set[type]:
    """The scalar types a field takes (bool, int, float, str; a Literal's values count by their type), through
    unions, lists and Annotated; empty for a table (a model)."""
    args = typing.get_args(annotation)
    if typing.get_origin(annotation) is Literal:
        return {type(a) for a in args}
    if args:
        return set().union(*(_scalar_types(a) for a in args))
    return {annotation} & {bool, int, float, str}


def _plain(value, types: set[type]):
    """value as the strict models take it: tuples and arrays as lists, numpy scalars as Python ones, and a whole float
    (TOML's 1e4) as an int where the field takes integers but no floats."""
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        return [_plain(v, types) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and value.is_integer() and int in types and float not in types:
        return int(value)
    return value


class _Section(BaseModel):
    """A table of the scenario. Strict: a number is not read from a boolean or a string, nor a boolean from a number
    (``dt_s = true`` would be a 1 s step, ``periodic_x = 1`` true); an integer is a valid float, a whole float a valid
    integer, and from Python tuples, arrays and numpy scalars are taken as lists and numbers. Unknown keys and
    non-finite numbers are refused."""

    model_config = ConfigDict(extra="forbid", validate_assignment=True, allow_inf_nan=False, strict=True)

    @model_validator(mode="before")
    @classmethod
    def _as_python(cls, data):
        if not isinstance(data, dict):
            return data
        return {k: _plain(v, _scalar_types(cls.model_fields[k].annotation)) if k in cls.model_fields else v
                for k, v in data.items()}


class Wall(_Section):
    """A flat frictional wall: an infinite plane; floes stay on the side its normal points to."""

    point: Vector3 = Field(description="A point of the plane [m].")
    normal: Vector3 = Field(description="Normal pointing into the ice side (normalised on use) [-].")
    friction: float | None = Field(
        None, ge=0, le=2, description="Wall friction coefficient [-]; default: contact.friction_ice_structure."
    )

    @model_validator(mode="after")
    def _nonzero_normal(self) -> Wall:
        if math.hypot(*self.normal) < 1e-12:
            raise ValueError("normal must not be the zero vector")
        return self


class Domain(_Section):
    """The computational box (the tank) and its boundaries."""

    x_min: float = Field(0.0, description="Lower x bound [m].")
    x_max: float = Field(200.0, description="Upper x bound [m].")
    y_min: float = Field(0.0, description="Lower y bound [m].")
    y_max: float = Field(100.0, description="Upper y bound [m].")
    z_min: float = Field(-10.0, description="Lower z bound of the neighbour grid [m] (floes may leave it).")
    z_max: float = Field(10.0, description="Upper z bound of the neighbour grid [m].")
    periodic_x: bool = Field(True, description="Periodic boundary in x (floes leaving at x_max enter at x_min).")
    periodic_y: bool = Field(True, description="Periodic boundary in y.")
    walls: list[Wall] = Field(default_factory=list, description="Flat frictional walls (planes).")

    @model_validator(mode="after")
    def _ordered(self) -> Domain:
        for a in "xyz":
            if getattr(self, f"{a}_max") <= getattr(self, f"{a}_min"):
                raise ValueError(f"{a}_max = {getattr(self, f'{a}_max'):g} must be greater than {a}_min = "
                                 f"{getattr(self, f'{a}_min'):g}")
        return self


class Diameter(_Section):
    """Distribution of floe outer diameters D = 2(R + r)."""

    distribution: Literal["fixed", "uniform", "lognormal"] = Field(
        "lognormal", description="fixed: all D = mean; uniform: U(mean-spread, mean+spread); "
        "lognormal: arithmetic mean and standard deviation spread, clipped to [min, max]."
    )
    mean_m: float = Field(6.0, gt=0, description="Mean outer diameter [m].")
    spread_m: float = Field(2.0, ge=0, description="Half-width (uniform) or standard deviation (lognormal) [m].")
    min_m: float = Field(2.0, gt=0, description="Smallest diameter [m]; at least the thickest floe (D = h is a "
                         "sphere).")
    max_m: float = Field(15.0, gt=0, description="Largest diameter [m].")
    fill_min_m: float | None = Field(
        None, gt=0, description="Smallest floe that may fill the voids between floes when the concentration is "
        "above random jamming (about 0.84) [m]; at least the thickest floe; default: max(thickest floe, min_m/2)."
    )

    @model_validator(mode="after")
    def _range(self) -> Diameter:
        if self.max_m < self.min_m:
            raise ValueError("max_m must be at least min_m")
        if self.distribution == "uniform" and self.mean_m - self.spread_m <= 0:
            raise ValueError("uniform distribution needs mean_m > spread_m")
        return self


def _ordered_xy(box):
    """box (a model with x_min, x_max, y_min, y_max, each possibly None) if every given pair is ordered."""
    for a in "xy":
        lo, hi = getattr(box, f"{a}_min"), getattr(box, f"{a}_max")
        if lo is not None and hi is not None and hi <= lo:
            raise ValueError(f"{a}_max = {hi:g} must be greater than {a}_min = {lo:g}")
    return box


class Region(_Section):
    """Rectangle that the ice field fills (defaults to the domain)."""

    @model_validator(mode="after")
    def _ordered(self) -> Region:
        return _ordered_xy(self)

    x_min: float | None = Field(None, description="Lower x bound of the ice field [m]; default: domain.")
    x_max: float | None = Field(None, description="Upper x bound [m]; default: domain.")
    y_min: float | None = Field(None, description="Lower y bound [m]; default: domain.")
    y_max: float | None = Field(None, description="Upper y bound [m]; default: domain.")


class Material(_Section):
    """The ice's material (bonds of level ice and design formulas). Give the strengths and E directly, or
    salinity and temperature, from which the brine volume gives those not given (ilss.material)."""

    DEFAULT_FLEXURAL_STRENGTH_PA: ClassVar[float] = 0.5e6

    flexural_strength_Pa: float | None = Field(
        None, gt=0, le=1e8, description="Flexural strength sigma_f [Pa]; default: from salinity and temperature, "
        "else 0.5 MPa.")
    compressive_strength_Pa: float = Field(2.0e6, gt=0, le=1e9, description="Compressive strength sigma_c [Pa].")
    youngs_modulus_Pa: float | None = Field(
        None, gt=0, description="Young's modulus of the sheet E [Pa]; default: from salinity and temperature, else "
        "contact.youngs_modulus_Pa.")
    poisson_ratio: float = Field(0.3, ge=0, lt=0.5, description="Poisson ratio nu [-].")
    salinity_ppt: float | None = Field(None, ge=0, le=60, description="Bulk ice salinity S [ppt].")
    temperature_C: float | None = Field(None, ge=-22.9, le=-0.5, description="Ice temperature T [deg C]; the range "
                                        "of Frankenstein & Garner's brine-volume relation.")

    @model_validator(mode="after")
    def _brine(self) -> Material:
        if (self.salinity_ppt is None) != (self.temperature_C is None):
            raise ValueError("give salinity_ppt and temperature_C together (both or neither)")
        return self


class Crack(_Section):
    """A straight pre-existing crack: no bond crosses the segment."""

    start_m: Annotated[list[float], Field(min_length=2, max_length=2)] = Field(description="(x, y) of one end [m].")
    end_m: Annotated[list[float], Field(min_length=2, max_length=2)] = Field(description="(x, y) of the other [m].")


class Channel(_Section):
    """An open-water rectangle in the sheet (e.g. a channel broken earlier): no elements inside."""

    x_min: float = Field(description="Lower x [m].")
    x_max: float = Field(description="Upper x [m].")
    y_min: float = Field(description="Lower y [m].")
    y_max: float = Field(description="Upper y [m].")

    @model_validator(mode="after")
    def _ordered(self) -> Channel:
        return _ordered_xy(self)


class LevelIce(_Section):
    """Level ice (ice.field = "level"): a sheet of bonded disks filling ice.region; its x_min side is the ice
    edge. Also the elements of bonded floes (ice.field = "bonded_floes")."""

    lattice: Literal["hexagonal", "irregular"] = Field(
        "hexagonal", description="Element arrangement: hexagonal lattice, or irregular (a random non-overlapping "
        "packing of diameters 0.8 to 1.2 element_diameter_m covering 80 % of the area).")
    element_diameter_m: float = Field(1.0, gt=0, le=50, description="Outer diameter of the bonded disks [m]; at "
                                      "least the thickness.")
    ice_per_cell: bool = Field(
        True, description="Each element carries the ice of its cell (the plane divided among the elements: "
        "pi d^2/4 over the arrangement's area coverage, sqrt(3)/2 d^2 on the hexagonal lattice): its mass is "
        "rho_i h times that area, and its buoyancy that of an upright cylinder of that area and thickness h, so the "
        "sheet weighs and floats as solid ice of thickness h. false: the element's own volume (dilated disks hold "
        "0.82, 0.73 and 0.61 h per unit area with elements of 4h, 2h and h).")
    fixed_edges: list[Literal["x_min", "x_max", "y_min", "y_max"]] = Field(
        default_factory=list, description="Region sides whose outermost elements are held: they keep "
        "ice.drift_m_s (at rest by default: the sheet goes on beyond them; drifting: they drive the sheet).")
    cracks: list[Crack] = Field(default_factory=list, description="Pre-existing cracks.")
    channels: list[Channel] = Field(default_factory=list, description="Open-water rectangles cut from the sheet.")


class Bonds(_Section):
    """Parallel bonds between the disks of level ice (Potyondy & Cundall 2004, adapted to a sheet: ilss.bonds)."""

    damping_ratio: float = Field(0.1, ge=0, le=1, description="Damping ratio of every bond mode [-].")
    friction_angle_deg: float = Field(30.0, ge=0, lt=80, description="Mohr-Coulomb friction angle of the bond "
                                      "shear strength [deg].")
    breakable: bool = Field(True, description="Bonds fail at their strength (false: an unbreakable sheet).")


class Ice(_Section):
    """The ice: a broken field of floes (distributions of diameter and thickness), a level sheet of bonded disks,
    or irregular floes of bonded disks."""

    THICKNESS_MIN_FRACTION: ClassVar[float] = 0.25  # default thickness_min_m / thickness_m
    THICKNESS_MAX_SPREADS: ClassVar[float] = 4.0  # default (thickness_max_m - thickness_m) / thickness_spread_m

    field: Literal["floes", "level", "bonded_floes"] = Field(
        "floes", description="floes: separate disk floes; level: a bonded sheet (ice.level); bonded_floes: "
        "irregular floes (Voronoi cells of the diameter distribution) each made of bonded disks.")
    concentration: float = Field(0.6, gt=0, le=0.92, description="Target area concentration [-].")
    thickness_m: float = Field(
        0.5, gt=0, le=20, description="Floe thickness h = 2r [m]; with a thickness_distribution, the arithmetic mean "
        "of the distribution before its truncation to thickness_min_m .. thickness_max_m.")
    thickness_distribution: Literal["fixed", "uniform", "lognormal"] = Field(
        "fixed", description="Distribution of the floe thickness (field = 'floes' only): fixed: every floe "
        "thickness_m; uniform: U(thickness_m - spread, thickness_m + spread); lognormal: arithmetic mean thickness_m "
        "and standard deviation thickness_spread_m. Truncated to [thickness_min_m, thickness_max_m] (a draw outside "
        "is drawn again), independent of the diameter, from a random stream of its own: the floes' diameters and "
        "positions are those of the fixed thickness (unless the default diameter.fill_min_m, which follows the "
        "thickest floe, changes).")
    thickness_spread_m: float = Field(
        0.0, ge=0, le=20, description="Half-width (uniform) or standard deviation (lognormal) of the floe thickness "
        "[m]; 0: every floe thickness_m.")
    thickness_min_m: float | None = Field(
        None, gt=0, le=20, description="Thinnest floe [m]; default: thickness_m/4, which cuts off less than 0.5 % of "
        "a lognormal of coefficient of variation (spread/mean) up to 0.5; thinner floes cost time: the time step goes "
        "with the thinnest, lightest floe against the stiffest, as sqrt(h_min/h_max).")
    thickness_max_m: float | None = Field(
        None, gt=0, le=20, description="Thickest floe [m]; default: thickness_m + 4 thickness_spread_m, which cuts "
        "off less than 1 % of a lognormal of coefficient of variation up to 1 (and bounds its long tail, so that "
        "D >= h is checked before any floe is drawn). A floe may not be thicker than its diameter: a thickest "
        "possible floe above diameter.min_m is refused (no floe's thickness is cut to its diameter).")
    density_kg_m3: float = Field(920.0, gt=100, le=1000, description="Ice density [kg/m^3].")
    diameter: Diameter = Field(default_factory=Diameter)
    region: Region = Field(default_factory=Region)
    drift_m_s: Vector3 = Field([0.0, 0.0, 0.0], description="Initial velocity of every floe [m/s].")
    z_m: float | None = Field(
        None, description="Initial height of the floe centres [m]; default: each floe at its own floating draft in "
        "calm water."
    )
    material: Material = Field(default_factory=Material)
    level: LevelIce = Field(default_factory=LevelIce)
    bonds: Bonds = Field(default_factory=Bonds)

    @property
    def thickness_varies(self) -> bool:
        """Whether the floes' thickness is drawn from a distribution (thickness_spread_m > 0)."""
        return self.thickness_distribution != "fixed" and self.thickness_spread_m > 0

    @property
    def thickness_range(self) -> tuple[float, float]:
        """(thinnest, thickest) floe [m]: thickness_m twice, or the interval the distribution is truncated to
        (ilss.packing.truncated_support) within thickness_min_m .. thickness_max_m (their defaults h/4, h + 4 s)."""
        h, s = self.thickness_m, self.thickness_spread_m
        if not self.thickness_varies:
            return h, h
        from .packing import truncated_support

        lo = self.THICKNESS_MIN_FRACTION * h if self.thickness_min_m is None else self.thickness_min_m
        hi = h + self.THICKNESS_MAX_SPREADS * s if self.thickness_max_m is None else self.thickness_max_m
        return truncated_support(self.thickness_distribution, h, s, lo, hi, "floe thickness")

    @model_validator(mode="after")
    def _size(self) -> Ice:
        thickest = self._checked_thickness_range()[1]
        if self.field != "floes" and self.level.element_diameter_m < self.thickness_m:
            raise ValueError(f"level.element_diameter_m = {self.level.element_diameter_m:g} m must be at least "
                             f"thickness_m = {self.thickness_m:g} m (D = h is a sphere)")
        if self.diameter.min_m < thickest:
            raise ValueError(
                f"thickness_max_m must be at most diameter.min_m = {self.diameter.min_m:g} m (a floe may not be "
                f"thicker than its diameter): the thickest floe would be {thickest:g} m; lower thickness_max_m or "
                "thickness_spread_m, or raise diameter.min_m" if self.thickness_varies else
                "diameter.min_m must be at least thickness_m (D = h is a sphere)")
        if self.diameter.fill_min_m is not None and self.diameter.fill_min_m < thickest:
            raise ValueError(f"diameter.fill_min_m must be at least the thickest floe, {thickest:g} m")
        return self

    def _checked_thickness_range(self) -> tuple[float, float]:
        """thickness_range, after the thickness distribution's own checks (a ValueError that begins with the key)."""
        h, s = self.thickness_m, self.thickness_spread_m
        if s > 0 and self.field != "floes":
            raise ValueError(f"thickness_spread_m must be 0 with field = {self.field!r}: a level sheet or bonded "
                             "floes have one thickness, thickness_m (a thickness distribution is for field = 'floes')")
        if s > 0 and self.thickness_distribution == "fixed":
            raise ValueError("thickness_spread_m > 0 needs thickness_distribution = 'uniform' or 'lognormal' "
                             "(fixed: every floe thickness_m)")
        if self.thickness_distribution == "uniform" and s >= h:
            raise ValueError(f"thickness_spread_m must be less than thickness_m = {h:g} m with thickness_distribution "
                             "= 'uniform' (its thinnest floe is thickness_m - thickness_spread_m)")
        if self.thickness_min_m is not None and self.thickness_min_m > h:
            raise ValueError(f"thickness_min_m must be at most thickness_m = {h:g} m")
        if self.thickness_max_m is not None and self.thickness_max_m < h:
            raise ValueError(f"thickness_max_m must be at least thickness_m = {h:g} m")
        try:
            return self.thickness_range
        except ValueError as err:
            raise ValueError(f"thickness_min_m and thickness_max_m leave no thickness to draw: {err}") from None


class Waves(_Section):
    """Linear (Airy) waves; height 0 means calm water."""

    height_m: float = Field(0.0, ge=0, description="Wave height H (crest to trough) [m]; 0 = calm.")
    length_m: float = Field(50.0, gt=0, description="Wave length lambda [m].")
    direction_deg: float = Field(0.0, description="Propagation direction, from +x towards +y [deg].")

    @model_validator(mode="after")
    def _steepness(self) -> Waves:
        if self.height_m / self.length_m > 1 / 7:
            raise ValueError("wave steepness height_m/length_m must be at most 1/7 (breaking limit)")
        return self


class Water(_Section):
    """Sea water: buoyancy, drag, current and waves. enabled = false gives a dry granular run."""

    enabled: bool = Field(True, description="Water present (buoyancy, drag, added mass).")
    density_kg_m3: float = Field(1025.0, gt=500, le=1500, description="Water density [kg/m^3].")
    depth_m: float = Field(100.0, gt=0, description="Water depth (for the wave dispersion) [m].")
    current_m_s: Vector3 = Field([0.0, 0.0, 0.0], description="Uniform current velocity [m/s].")
    waves: Waves = Field(default_factory=Waves)


class Contact(_Section):
    """Linear spring-dashpot contact with a Coulomb-capped tangential spring."""

    youngs_modulus_Pa: float = Field(
        5.0e8, gt=0, description="Ice Young's modulus E [Pa]; floe spring k_i = E h_i, "
        "pair stiffness Kn = 2 k_i k_j/(k_i + k_j) (harmonic mean: Kn = k_i for equal floes)."
    )
    normal_stiffness_N_m: float | None = Field(
        None, gt=0, description="Fixed pair stiffness Kn [N/m]; overrides youngs_modulus_Pa when given."
    )
    restitution: float = Field(
        0.3, ge=0.15, le=1, description="Ice-ice normal restitution coefficient e [-] (the clipped "
        "linear dashpot cannot give less than 0.14)."
    )
    structure_restitution: float | None = Field(
        None, ge=0.15, le=1, description="Ice-wall/structure restitution [-]; default: restitution."
    )
    damping_ratio: float | None = Field(
        None, ge=0, lt=1, description="Ice-ice damping ratio zeta (C_n = 2 zeta sqrt(m* K_n)) [-]; "
        "overrides restitution (for matching other codes)."
    )
    structure_damping_ratio: float | None = Field(
        None, ge=0, lt=1, description="Ice-structure damping ratio [-]; overrides structure_restitution."
    )
    friction_ice_ice: float = Field(0.2, ge=0, le=2, description="Ice-ice Coulomb friction mu [-].")
    friction_ice_structure: float = Field(0.1, ge=0, le=2, description="Ice-structure friction [-].")
    tangential_ratio: float = Field(0.6, gt=0, le=2, description="Kt/Kn [-] (ILSS: 0.6).")
    structure_stiffness_factor: float = Field(
        2.0, gt=0, le=100, description="Ice-structure stiffness = factor x floe spring k_i (ILSS: 2) [-]."
    )
    crushing_pressure_Pa: float | None = Field(
        None, gt=0, le=1e9, description="Crushing at the ice-structure contact: a floe's normal force on a "
        "structure is at most p A, p = crushing_pressure_Pa (A / 1 m^2)^crushing_area_exponent, A the area where "
        "the floe's rounded edge overlaps the structure's surface; the overlap beyond is crushed away (and the "
        "work dissipated) until the contact ends [Pa]. A typical value is the ice's compressive strength "
        "(ice.material.compressive_strength_Pa). Default: none (an elastic contact without a limit)."
    )
    crushing_area_exponent: float = Field(
        0.0, ge=-0.9, le=0, description="Exponent ex of the crushing pressure-area law [-]: 0 is a constant "
        "crushing pressure; about -0.1 in the IACS polar rules' law (Daley 2000), -0.5 in Sanderson's (1988) "
        "envelope of measured pressures."
    )


class Hydro(_Section):
    """Hydrodynamic coefficients of a floe."""

    form_drag: float = Field(0.8, ge=0, le=5, description="Form drag Cd on the submerged side area [-].")
    skin_drag: float = Field(5.0e-3, ge=0, le=0.1, description="Skin drag Cs on the wetted bottom [-].")
    heave_drag: float = Field(1.0, ge=0, le=5, description="Vertical (heave) drag Cz on the wetted plan area [-].")
    drag_moment: float = Field(0.5, ge=0, le=5, description="Drag moment coefficient Cdm [-].")
    added_mass: float = Field(0.2, ge=0, le=2, description="Added mass coefficient Cm (m_a = Cm rho_w V_sub) [-].")
    rings: int = Field(5, ge=1, le=32, description="Buoyancy elements: rings over the flat core.")
    rim_rings: int = Field(3, ge=1, le=16, description="Buoyancy elements: rings over the rounded rim.")
    sectors: int = Field(20, ge=4, le=128, description="Buoyancy elements: sectors per ring, where the rings are "
                         "summed column by column (in waves, floes wider than about a ninth of the wave length); "
                         "elsewhere each ring is integrated over its angle.")
    sheet_heave_added_mass: bool = Field(
        True, description="Bonded ice (level ice, bonded floes) moves the water under it as it bends and heaves: "
        "vertically it carries the water's added mass, modelled as sheet_heave_model says (docs/physics.md §6.7). "
        "False: only the added mass coefficient."
    )
    sheet_heave_surface: Literal["ice", "open_water"] = Field(
        "ice", description="For the local model: what surrounds each floe of bonded ice at the surface: 'ice' holds "
        "the water's surface as a rigid lid (a piston in a baffle, 8/3 rho_w a^3, c = 8/(3 pi)); 'open_water' keeps "
        "zero pressure round it (4/3 rho_w a^3, c = 4/(3 pi), half as much). The coupled model takes 'ice'."
    )
    sheet_heave_model: Literal["coupled", "local"] = Field(
        "coupled", description="How the water under bonded ice is modelled, where sheet_heave_added_mass is true. "
        "'coupled': the water under all of it as one potential flow under a rigid lid, (M + rho_w K) a_z = F_z with "
        "K the lid's added-mass matrix: an element pushed on its own carries the water of its own disk, a bending "
        "sheet that of its bowl (rho_w/k per unit area), and the broken pieces push on each other through the "
        "water; its matrix holds n^2 numbers for the n elements free to move (at most 10 000). 'local': each "
        "element carries rho_w A L_a, L_a = c min(a, l), a the radius of its floe's area, l the sheet's "
        "characteristic length, c set by sheet_heave_surface; cheaper, but too heavy for an element pushed on its "
        "own and too light for a swell longer than l. Default: 'coupled', or 'local' where sheet_heave_surface is "
        "'open_water'."
    )
    structure_flow: bool = Field(
        False, description="Water flows round the structures (potential flow of the double body, docs/physics.md "
        "§6.6): a moving hull pushes the water aside and down, and a current parts round a fixed structure. Floes "
        "feel its drag and inertia. False: the water moves only with the current and the waves."
    )

    @model_validator(mode="after")
    def _lid(self) -> Hydro:
        if self.sheet_heave_surface == "open_water" and "sheet_heave_model" not in self.model_fields_set:
            self.sheet_heave_model = "local"  # open water round each floe is the local model's
        elif self.sheet_heave_added_mass and self.sheet_heave_model == "coupled" and \
                self.sheet_heave_surface != "ice":
            raise ValueError("sheet_heave_model = 'coupled' takes the rigid lid: sheet_heave_surface must be 'ice' "
                             "(open water round each floe applies to sheet_heave_model = 'local')")
        return self


class Time(_Section):
    """Duration and time step."""

    duration_s: float = Field(20.0, gt=0, description="Simulated duration [s].")
    dt_s: float | Literal["auto"] = Field(
        "auto", description="Time step [s], or auto = contact duration / steps_per_contact."
    )
    steps_per_contact: float = Field(30.0, ge=10, le=1000, description="Steps per contact duration for auto.")

    @model_validator(mode="after")
    def _positive_dt(self) -> Time:
        if self.dt_s != "auto" and not self.dt_s > 0:
            raise ValueError("dt_s must be positive or 'auto'")
        return self


class Output(_Section):
    """What is written, and how often."""

    frame_interval_s: float = Field(1.0, gt=0, description="Interval between 3D frames [s]; a complete run also "
                                    "writes its end state as a last frame.")
    series_interval_s: float = Field(0.1, gt=0, description="Interval between time-series samples [s]; a complete "
                                     "run that does not end on one writes a last, shorter, interval where at least "
                                     "half of one is left.")
    checkpoint_wall_s: float = Field(
        300.0, ge=0, description="Write a checkpoint (for --resume) every this many seconds of wall-clock time; "
        "0: only when the run is interrupted.")
    checkpoint_every_steps: int = Field(
        0, ge=0, description="Also write a checkpoint every this many time steps; 0: not by steps.")


class Guard(_Section):
    """Limits that stop a run that goes unstable."""

    max_speed_m_s: float = Field(50.0, gt=0, description="Largest allowed floe speed [m/s].")
    max_overlap_fraction: float = Field(
        0.6, gt=0, le=1, description="Largest allowed overlap / (r_i + r_j) [-] (at a structure: overlap / r_i, "
        "the crushed overlap left out until the ice is crushed through the floe's rounded edge)."
    )


class IcebreakerShape(_Section):
    """The built-in parametric icebreaker hull (body frame: x forward, origin at midship, z = 0 at the waterline)."""

    kind: Literal["icebreaker"] = "icebreaker"
    length_m: float = Field(167.0, gt=1, le=500, description="Overall length, transom to the stem at deck [m]; the "
                            "waterline length is length_m - (depth_m - draught_m)/tan(stem_angle_deg).")
    beam_m: float = Field(22.6, gt=0.2, le=100, description="Waterline beam [m].")
    draught_m: float = Field(9.0, gt=0.1, le=40, description="Design draught [m].")
    depth_m: float = Field(13.5, gt=0.2, le=60, description="Moulded depth, keel to deck [m]; above the draught.")
    stem_angle_deg: float = Field(25.0, gt=5, lt=90, description="Angle of the stem to the waterline [deg].")
    entrance_angle_deg: float = Field(30.0, gt=5, lt=80, description="Waterline half-angle at the stem [deg].")
    flare_deg: float = Field(25.0, ge=0, lt=70, description="Bow side flare from the vertical at the waterline [deg].")
    keel_entrance_angle_deg: float | None = Field(
        None, gt=5, lt=90, description="Half-angle at the stem of the waterline at the keel [deg]; below the "
        "flared band (half the smaller of draught and freeboard deep) it goes linearly from entrance_angle_deg to "
        "this. Default: entrance_angle_deg (V-shaped bow sections); larger: fuller, U-shaped bow sections below "
        "the flare and a wider forefoot.")
    waterline_spacing_m: float | None = Field(
        None, gt=0, description="Mesh spacing in the band around the waterline [m]; default: length/150.")

    @model_validator(mode="after")
    def _deeper_than_draught(self) -> IcebreakerShape:
        if self.depth_m <= self.draught_m:
            raise ValueError("depth_m must exceed draught_m (the deck is above the waterline)")
        if self.keel_entrance_angle_deg is not None and self.keel_entrance_angle_deg < self.entrance_angle_deg:
            raise ValueError("keel_entrance_angle_deg must be at least entrance_angle_deg (the bow fills out with "
                             "depth, or stays as it is)")
        return self


class ConeShape(_Section):
    """A conical structure with its neck: upward-breaking (narrows upward) or downward-breaking."""

    kind: Literal["cone"] = "cone"
    waterline_diameter_m: float = Field(4.0, gt=0, le=200, description="Cone diameter at z = 0 [m].")
    slope_deg: float = Field(60.0, gt=10, lt=90, description="Cone surface angle to the horizontal [deg].")
    upward: bool = Field(True, description="Upward-breaking (true) or downward-breaking (false) cone.")
    cone_height_m: float = Field(3.0, gt=0, description="Height of the conical part, centred on z = 0 [m].")
    neck_diameter_m: float | None = Field(None, gt=0, description="Neck diameter [m]; default: the cone's top.")
    neck_height_m: float = Field(5.0, ge=0, description="Height of the cylindrical neck above the cone [m].")
    base_depth_m: float | None = Field(None, gt=0, description="Depth below z = 0 to which the cylindrical base "
                                       "(the column below the cone) reaches [m]; at least "
                                       "cone_height_m/2 (equal: no base); default cone_height_m/2 + "
                                       "max(1, cone_height_m/4).")
    segments: int = Field(64, ge=8, le=1024, description="Facets around the axis.")


class _VerticalExtent(_Section):
    @model_validator(mode="after")
    def _ordered(self):
        if self.top_z_m <= self.bottom_z_m:
            raise ValueError("top_z_m must be above bottom_z_m")
        return self


class PileShape(_VerticalExtent):
    """A vertical circular pile."""

    kind: Literal["pile"] = "pile"
    diameter_m: float = Field(2.0, gt=0, le=200, description="Pile diameter [m].")
    bottom_z_m: float = Field(-10.0, description="Bottom of the pile [m].")
    top_z_m: float = Field(5.0, description="Top of the pile [m].")
    segments: int = Field(64, ge=8, le=1024, description="Facets around the axis.")


class MultiLegShape(_VerticalExtent):
    """A multi-leg structure (jacket): vertical piles at given plan positions."""

    kind: Literal["multi_leg"] = "multi_leg"
    leg_positions_m: list[Annotated[list[float], Field(min_length=2, max_length=2)]] = Field(
        [[-10.0, -10.0], [10.0, -10.0], [10.0, 10.0], [-10.0, 10.0]], min_length=1,
        description="Plan positions (x, y) of the legs in the body frame [m].")
    diameter_m: float = Field(2.0, gt=0, le=100, description="Leg diameter [m].")
    bottom_z_m: float = Field(-10.0, description="Bottom of the legs [m].")
    top_z_m: float = Field(5.0, description="Top of the legs [m].")
    segments: int = Field(48, ge=8, le=1024, description="Facets around each leg.")


class PlateShape(_Section):
    """An inclined plate (a thin slab) sloping up in +x; its upper face crosses z = 0 at x = 0."""

    kind: Literal["plate"] = "plate"
    width_m: float = Field(10.0, gt=0, description="Width across y [m].")
    length_m: float = Field(8.0, gt=0, description="Length along the slope [m].")
    thickness_m: float = Field(0.5, gt=0, description="Slab thickness [m].")
    angle_deg: float = Field(30.0, gt=0, lt=90, description="Slope to the horizontal [deg].")


class TankShape(_Section):
    """Tank or channel side walls (closed boxes outside the rectangle, inner faces on its sides)."""

    kind: Literal["tank"] = "tank"
    x_min: float = Field(description="Inner face of the aft end wall / start of the side walls [m].")
    x_max: float = Field(description="Inner face of the far end wall / end of the side walls [m].")
    y_min: float = Field(description="Inner face of the starboard wall [m].")
    y_max: float = Field(description="Inner face of the port wall [m].")
    z_min: float = Field(-5.0, description="Bottom of the walls [m].")
    z_max: float = Field(5.0, description="Top of the walls [m].")
    thickness_m: float = Field(1.0, gt=0, description="Wall thickness [m].")
    ends: bool = Field(False, description="Also close the tank with end walls at x_min and x_max.")


class MeshFileShape(_Section):
    """A triangle mesh from a file: the ILSS hull file (.txt/.dat/.hull), STL, OBJ or PLY. Its axes are the body
    frame: x forward (a ship's bow towards +x, its heading), y to port, z up, z = 0 at the waterline."""

    kind: Literal["file"] = "file"
    path: str = Field(description="Mesh file; a relative path is relative to the scenario file.")
    triangles_path: str | None = Field(None, description="ILSS hull files only: triangles in a second file.")
    scale: float = Field(1.0, gt=0, description="Factor from file units to metres (e.g. 0.001 for mm).")


Shape = Annotated[IcebreakerShape | ConeShape | PileShape | MultiLegShape | PlateShape | TankShape | MeshFileShape,
                  Field(discriminator="kind")]


class Motion(_Section):
    """How a structure moves: fixed, at a prescribed speed, or self-propelled in surge along its heading."""

    kind: Literal["fixed", "constant", "series", "self_propelled"] = Field(
        "fixed", description="fixed: at rest; constant: speed_m_s along the heading; series: speed from the "
        "table times_s/speeds_m_s (linear between points, held after the last); self_propelled: surge from "
        "(M + m_a) du/dt = T(u) - R_ow(u) - R_ice (Juva & Riska 2002 thrust curve).")
    speed_m_s: float = Field(0.0, ge=-20, le=20, description="Speed along the heading (constant; initial "
                             "speed for self_propelled) [m/s].")
    times_s: list[float] = Field(default_factory=list, description="series: sample times, increasing [s].")
    speeds_m_s: list[float] = Field(default_factory=list, description="series: speeds at those times [m/s].")
    mass_kg: float | None = Field(None, gt=0, description="self_propelled: ship mass [kg]; default: displacement "
                                  "rho_w x submerged hull volume.")
    added_mass_fraction: float = Field(0.05, ge=0, le=1, description="self_propelled: surge added mass / mass [-].")
    bollard_pull_N: float = Field(0.0, ge=0, description="self_propelled: bollard pull T_B [N].")
    open_water_speed_m_s: float = Field(8.0, gt=0, description="self_propelled: open-water speed v_ow [m/s], "
                                        "T = T_B (1 - u/(3 v_ow) - 2/3 (u/v_ow)^2).")
    resistance_coefficient: float = Field(0.0, ge=0, description="self_propelled: open-water resistance "
                                          "coefficient C_T, R_ow = 1/2 rho_w S C_T u^2 [-]; 0 by default because "
                                          "the thrust curve is already a net thrust (zero at v_ow).")
    wetted_surface_m2: float | None = Field(None, gt=0, description="self_propelled: wetted surface S [m^2]; "
                                            "default: hull area below the waterline.")

    @model_validator(mode="after")
    def _table(self) -> Motion:
        if self.kind == "series":
            if len(self.times_s) < 1 or len(self.times_s) != len(self.speeds_m_s):
                raise ValueError("series needs times_s and speeds_m_s of the same length (at least 1)")
            if any(b <= a for a, b in zip(self.times_s, self.times_s[1:])):
                raise ValueError("times_s must increase")
        elif self.times_s or self.speeds_m_s:
            raise ValueError("times_s and speeds_m_s belong to kind = 'series'")
        return self


class Structure(_Section):
    """A rigid structure: a triangle mesh placed in the domain, fixed or moving."""

    name: str = Field("structure", pattern=r"^[A-Za-z0-9_.-]+$", description="Name (used in file names).")
    shape: Shape = Field(default_factory=IcebreakerShape, description="The geometry; `kind` selects one of "
                         "icebreaker, cone, pile, multi_leg, plate, tank, file.")
    position_m: Vector3 = Field([0.0, 0.0, 0.0], description="Position of the body origin at t = 0 [m].")
    heading_deg: float = Field(0.0, description="Heading: the body x axis, from +x towards +y [deg].")
    reference_point_m: Vector3 = Field([0.0, 0.0, 0.0], description="Point (body frame) about which moments "
                                       "are reported [m].")
    motion: Motion = Field(default_factory=Motion)
    friction: float | None = Field(None, ge=0, le=2, description="Ice-structure friction [-]; default: "
                                   "contact.friction_ice_structure.")
    repair: bool = Field(True, description="Repair mesh defects (with a warning) instead of refusing the mesh.")


class Loads(_Section):
    """How structure loads are summarised."""

    steady_start_s: float | None = Field(
        None, ge=0, description="Start of the steady window for the ice load [s]; default: for a moving structure "
        "the first sample with all of it past the ice field's leading edge (a ship fully in the ice) if that comes "
        "before 80 % of the run, else the second half; for a fixed one its first contact.")
    pressure_window_s: float = Field(0.1, gt=0, description="Window of the time-averaged panel pressure [s].")


class Scenario(_Section):
    """A complete ILSS-DEM scenario (SI units; z up, calm water surface at z = 0)."""

    name: str = Field("scenario", description="Name of the run.")
    seed: int = Field(1, ge=0, description="Random seed of the ice field (reproducible runs).")
    gravity_m_s2: float = Field(9.81, ge=0, le=30, description="Gravitational acceleration [m/s^2].")
    domain: Domain = Field(default_factory=Domain)
    ice: Ice = Field(default_factory=Ice)
    water: Water = Field(default_factory=Water)
    contact: Contact = Field(default_factory=Contact)
    hydro: Hydro = Field(default_factory=Hydro)
    time: Time = Field(default_factory=Time)
    output: Output = Field(default_factory=Output)
    guard: Guard = Field(default_factory=Guard)
    structures: list[Structure] = Field(default_factory=list, description="Ships and offshore structures.")
    loads: Loads = Field(default_factory=Loads)

    @model_validator(mode="after")
    def _region_inside(self) -> Scenario:
        r, d = self.ice.region, self.domain
        for a in "xy":
            lo, hi = getattr(r, f"{a}_min"), getattr(r, f"{a}_max")
            dlo, dhi = getattr(d, f"{a}_min"), getattr(d, f"{a}_max")
            if (lo is not None and lo < dlo) or (hi is not None and hi > dhi):
                raise ValueError(f"ice.region must lie inside the domain in {a} ([{dlo:g}, {dhi:g}] m)")
        start = self.loads.steady_start_s
        if start is not None and start >= self.time.duration_s:
            raise ValueError(f"loads.steady_start_s = {start:g} s leaves no steady window: allowed before the end of "
                             f"the run, time.duration_s = {self.time.duration_s:g} s")
        names = [st.name for st in self.structures]
        if len(set(names)) != len(names):
            raise ValueError(f"structure names must be unique, got {names}")
        return self

    def ice_velocity_h(self) -> tuple[float, float]:
        """The ice's horizontal velocity [m/s]: ice.drift_m_s, or water.current_m_s where the ice starts at rest
        (the current carries it). Both are velocities over the ground, so they are not added."""
        vx, vy = self.ice.drift_m_s[:2]
        if vx == 0.0 and vy == 0.0:
            vx, vy = self.water.current_m_s[:2]
        return float(vx), float(vy)

    def to_toml(self) -> str:
        """The scenario as TOML text (None values left out)."""
        return tomli_w.dumps(self.model_dump(exclude_none=True))


def _code_part(raw: str) -> tuple[str, int]:
    """A TOML line without its comment, and its opening minus closing brackets outside strings."""
    masked = re.sub(r'"(?:\\.|[^"\\])*"|\'[^\']*\'', lambda m: m.group(0)[0] + "x" * (len(m.group(0)) - 2)
                    + m.group(0)[-1], raw)  # strings blanked, so a '#' or bracket in one counts for nothing
    cut = masked.find("#")
    cut = len(raw) if cut < 0 else cut
    return raw[:cut].strip(), masked[:cut].count("[") - masked[:cut].count("]")


def _line_of(text: str, target: list) -> int | None:
    """1-based line of the table header or key at the path ``target`` (list items by number), if found."""
    counts: dict[tuple, int] = {}
    current: list = []
    depth = 0  # open brackets of a value that goes on over lines (an item alone on a line is no table header)
    for number, raw in enumerate(text.splitlines(), start=1):
        line, balance = _code_part(raw)
        inside, depth = depth > 0, max(0, depth + balance)
        if inside:
            continue
        header = re.fullmatch(r"(\[\[?)\s*([^\]]+?)\s*\]\]?", line)
        if header:
            names = [p.strip().strip('"') for p in header.group(2).split(".")]
            if header.group(1) == "[[":
                counts[tuple(names)] = counts.get(tuple(names), -1) + 1
            current = []
            for k, name in enumerate(names):
                current.append(name)
                if tuple(names[:k + 1]) in counts:
                    current.append(counts[tuple(names[:k + 1])])
            depth = 0
            if current == target or current[:-1] == target and isinstance(current[-1], int):
                return number
            continue
        m = re.match(r"([A-Za-z0-9_.\"-]+)\s*=", line)
        if m and (current + [p.strip('"') for p in m.group(1).split(".")])[:len(target)] == target:
            return number
    return None


def _key_line(text: str, loc: tuple) -> int | None:
    """1-based line of the TOML key at ``loc`` (e.g. ('structures', 1, 'shape', 'kind')), if found.

    Arrays of tables ([[structures]]) are counted, so an index in ``loc`` picks the right table, also where the
    error is the table item's own (loc ending in its index).
    """
    last = max((k for k, p in enumerate(loc) if isinstance(p, str)), default=-1)
    target = list(loc[:last + 1])
    if not target:
        return None
    if last + 1 < len(loc) and isinstance(loc[last + 1], int):
        found = _line_of(text, target + [loc[last + 1]])
        if found is not None:
            return found
    found = _line_of(text, target)
    if found is not None:
        return found
    # a key inside an inline table: report the line of the table
    return _key_line(text, tuple(target[:-1])) if len(target) > 1 else None


def _models(annotation) -> list[type[BaseModel]]:
    """The pydantic models inside an annotation (through Annotated, unions and lists)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    return [m for arg in typing.get_args(annotation) for m in _models(arg)]


def _field_path(loc: tuple) -> tuple:
    """The part of a pydantic error location that names fields (drops union-branch tags like 'float' or 'cone')."""
    models: list[type[BaseModel]] = [Scenario]
    out = []
    for part in loc:
        if isinstance(part, int):
            out.append(part)
            continue
        owner = next((m for m in models if part in m.model_fields), None)
        if owner is None:
            # a discriminated-union tag: the branch whose kind is this value
            branch = [m for m in models if "kind" in m.model_fields and m.model_fields["kind"].default == part]
            if branch:
                models = branch
                continue
            if not out:
                out.append(part)
            break
        out.append(part)
        models = _models(owner.model_fields[part].annotation)
    return tuple(out)


def _format_errors(err: ValidationError, source: str, text: str | None) -> str:
    grouped: dict[tuple, list] = {}
    for e in err.errors():
        loc = tuple(e["loc"])
        key = _field_path(loc[:-1]) + loc[-1:] if e["type"] == "extra_forbidden" else _field_path(loc)
        grouped.setdefault(key, []).append(e)
    lines = []
    for loc, errs in grouped.items():
        key = ".".join(str(p) for p in loc) or "(top level)"
        first = errs[0]
        if first["type"] == "extra_forbidden":
            here = tuple(first["loc"][:-1])
            msg = (f"unknown key{_suggestion(here, str(loc[-1]))}; allowed keys here: "
                   f"{', '.join(_allowed_keys(here))}")
        elif first["type"] == "union_tag_not_found":
            kinds = [m.model_fields["kind"].default for m in _models_at(tuple(first["loc"]))
                     if "kind" in m.model_fields]
            msg = f"needs kind = one of {', '.join(repr(k) for k in kinds)}"
        else:
            msg = " or ".join(dict.fromkeys(e["msg"].removeprefix("Value error, ") for e in errs))
        value = first.get("input")
        shown = "" if first["type"] == "missing" or isinstance(value, dict) else f" = {value!r}"
        named = _named_key(loc, msg) if first["type"] == "value_error" else loc
        if named != loc:  # a check across keys whose message begins with the key it faults
            loc, key, shown = named, ".".join(str(p) for p in named), ""
        where = source
        if text is not None:
            line = _key_line(text, loc)
            if line is not None:
                where = f"{source}, line {line}"
        lines.append(f"{where}: key '{key}'{shown}: {msg}")
    return "\n".join(lines)


def _named_key(loc: tuple, msg: str) -> tuple:
    """``loc`` (a table) extended by the dotted key that a cross-key check's message begins with (e.g. a section's
    'level.element_diameter_m must be ...'), where that key is a field there; else ``loc`` itself."""
    m = re.match(r"([A-Za-z_]\w*(?:\.[A-Za-z_]\w*)*)(?=\s|=|$)", msg)
    if m is None or not _models_at(loc):  # loc a value, not a table
        return loc
    path = tuple(m.group(1).split("."))
    for k, part in enumerate(path):
        if part not in _allowed_keys(loc + path[:k]):
            return loc
    return loc + path


def _models_at(loc: tuple) -> list[type[BaseModel]]:
    """The models a table at the error location ``loc`` can be (several for a union, e.g. the shapes); none where
    ``loc`` is a value, not a table."""
    models: list[type[BaseModel]] = [Scenario]
    for part in loc:
        if not isinstance(part, str):
            continue
        owner = next((m for m in models if part in m.model_fields), None)
        if owner is None:  # a union's tag: the branch whose kind it is
            models = [m for m in models if "kind" in m.model_fields and m.model_fields["kind"].default == part]
        else:
            models = _models(owner.model_fields[part].annotation)
        if not models:
            return []
    return models


def _allowed_keys(loc: tuple) -> list[str]:
    return sorted({k for m in _models_at(loc) for k in m.model_fields})


def _suggestion(loc: tuple, key: str) -> str:
    """' (did you mean ...?)' for an unknown key at table loc: the key here it lacks a unit suffix of (slope for
    slope_deg) or is a typo of, else the tables where a key of that name lives (element_diameter_m under [ice]
    belongs to [ice.level]); '' when there is none."""
    allowed = _allowed_keys(loc)
    close = sorted((k for k in allowed if k.startswith(key + "_")), key=len) or difflib.get_close_matches(
        key, allowed, n=1, cutoff=0.75)
    if close:
        return f" (did you mean '{close[0]}'?)"
    homes = sorted(_tables_with(key, Scenario))
    return f" (a key of that name is in {', '.join(f'[{h}]' for h in homes)})" if homes else ""


def _tables_with(key: str, model: type[BaseModel], prefix: str = "", depth: int = 0) -> set[str]:
    """The dotted names of the tables (below model, a table named prefix) that have a field named key."""
    found = {prefix or "(top level)"} if key in model.model_fields else set()
    if depth < 4:
        for name, f in model.model_fields.items():
            for sub in _models(f.annotation):
                found |= _tables_with(key, sub, f"{prefix}.{name}" if prefix else name, depth + 1)
    return found


def scenario_from_dict(data: dict, source: str = "<scenario>", text: str | None = None) -> Scenario:
    """Validate a nested dict into a Scenario, raising ScenarioError with key and line."""
    try:
        return Scenario.model_validate(data)
    except ValidationError as err:
        raise ScenarioError(_format_errors(err, source, text)) from None


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a TOML scenario file."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as err:
        raise ScenarioError(f"{path}: cannot read: {err.strerror}") from None
    if data.startswith(b"\x89HDF"):
        raise ScenarioError(f"{path}: a results file (HDF5), not a scenario; its run's scenario is its attribute "
                            "'scenario' (ilss report reads results files)")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as err:
        line = data[:err.start].count(b"\n") + 1
        raise ScenarioError(f"{path}: line {line}: byte 0x{data[err.start]:02x} is not UTF-8; a scenario is a TOML "
                            "file in UTF-8 (save it as UTF-8, e.g. a degree sign in a comment written in Latin-1)"
                            ) from None
    return parse_scenario(text, str(path))


def parse_scenario(text: str, source: str = "<scenario>") -> Scenario:
    """Validate TOML text into a Scenario."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ScenarioError(f"{source}: not valid TOML: {err}") from None
    return scenario_from_dict(data, source, text)


def builtin_scenarios() -> dict[str, str]:
    """Names and descriptions of the scenarios shipped in ilss/data."""
    out = {}
    for item in sorted(resources.files("ilss.data").iterdir(), key=lambda p: p.name):
        if item.name.endswith(".toml"):
            first = item.read_text(encoding="utf-8").splitlines()[0]
            out[item.name.removesuffix(".toml")] = first.lstrip("# ").strip()
    return out


def builtin_scenario(name: str = "default") -> Scenario:
    """A scenario shipped with the package (``ilss demo --list`` shows them)."""
    item = resources.files("ilss.data").joinpath(f"{name}.toml")
    if not item.is_file():
        raise ScenarioError(f"no built-in scenario '{name}'; available: {', '.join(builtin_scenarios())}")
    return parse_scenario(item.read_text(encoding="utf-8"), f"built-in:{name}")
