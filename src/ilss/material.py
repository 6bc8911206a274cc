"""Ice material properties of a scenario: strengths, Young's modulus, Poisson ratio.

Given directly in ``[ice.material]``, or from salinity S [ppt] and temperature T [deg C] through
the brine volume fraction (relations as collected in the WIM2d model, nansencenter/WIM2d
``fn_fill_iceprams.m``):

    v_b = S (49.185/|T| + 0.532)            [ppt]   (Frankenstein & Garner 1967)
    sigma_f = 1.76e6 exp(-5.88 sqrt(v_b/1000))  [Pa]  (Timco & O'Brien 1994)
    E = 10e9 (1 - 3.51 v_b/1000) - 1e9      [Pa]   (WIM2d's estimate, no published fit; 8 GPa at S = 5 ppt, -10 deg C,
                                                     above the 1-5 GPa of ice at the scale of a floe: give E itself)

Frankenstein & Garner's relation holds from -0.5 to -22.9 deg C, the range scenario.Material allows.

A value given explicitly wins over the brine-volume one. Without either, E is the contact
Young's modulus (``contact.youngs_modulus_Pa``), so bonds and contacts share one stiffness.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

from .scenario import Scenario, ScenarioWarning

#: (key, lowest, highest plausible value [Pa], what ice has): outside, a value is most likely in the wrong unit
PLAUSIBLE = (("flexural_strength_Pa", 5e4, 5e6, "0.2-1 MPa, e.g. 0.5e6"),
             ("compressive_strength_Pa", 1e5, 5e7, "1-10 MPa, e.g. 2.0e6"),
             ("youngs_modulus_Pa", 1e7, 5e10, "1-10 GPa, e.g. 5.0e9"))


@dataclass(frozen=True)
class IceProperties:
    """The ice's material properties used by bonds and design formulas [SI units]."""

    flexural_strength_Pa: float
    compressive_strength_Pa: float
    youngs_modulus_Pa: float
    poisson_ratio: float
    density_kg_m3: float
    thickness_m: float
    brine_volume_ppt: float | None


def brine_volume_ppt(salinity_ppt: float, temperature_C: float) -> float:
    """v_b = S (49.185/|T| + 0.532) [ppt] (Frankenstein & Garner 1967), T < 0 deg C."""
    if not temperature_C < 0:
        raise ValueError(f"temperature_C = {temperature_C:g}: sea ice needs a temperature below 0 deg C")
    if salinity_ppt < 0:
        raise ValueError(f"salinity_ppt = {salinity_ppt:g}: allowed >= 0")
    return salinity_ppt * (49.185 / abs(temperature_C) + 0.532)


def flexural_strength_from_brine(vb_ppt: float) -> float:
    """sigma_f = 1.76e6 exp(-5.88 sqrt(v_b/1000)) [Pa] (Timco & O'Brien 1994)."""
    return 1.76e6 * math.exp(-5.88 * math.sqrt(vb_ppt / 1000.0))


def youngs_modulus_from_brine(vb_ppt: float) -> float:
    """E = 10e9 (1 - 3.51 v_b/1000) - 1e9 [Pa], at least 0.1 GPa."""
    return max(1e8, 10e9 * (1.0 - 3.51 * vb_ppt / 1000.0) - 1e9)


def ice_properties(scenario: Scenario) -> IceProperties:
    """The scenario's ice properties, with the brine-volume relations filling what is not given; the thickness is
    the floes' mean where it varies (ilss.floes.thickness_statistics)."""
    from .floes import thickness_statistics

    ice = scenario.ice
    mat = ice.material
    vb = None
    if mat.salinity_ppt is not None:
        vb = brine_volume_ppt(mat.salinity_ppt, mat.temperature_C)
    sigma_f = mat.flexural_strength_Pa
    if sigma_f is None:
        sigma_f = flexural_strength_from_brine(vb) if vb is not None else mat.DEFAULT_FLEXURAL_STRENGTH_PA
    E = mat.youngs_modulus_Pa
    if E is None:
        E = youngs_modulus_from_brine(vb) if vb is not None else scenario.contact.youngs_modulus_Pa
    props = IceProperties(float(sigma_f), float(mat.compressive_strength_Pa), float(E), float(mat.poisson_ratio),
                          float(ice.density_kg_m3), float(thickness_statistics(ice)[0]), vb)
    for note in implausible(props, scenario):
        warnings.warn(note, ScenarioWarning, stacklevel=1)  # attributed here: each note once, whoever asks
    return props


def implausible(props: IceProperties, scenario: Scenario) -> list[str]:
    """A note for each strength or modulus outside the range ice has (PLAUSIBLE), named by where it comes from: a
    key given (in MPa or GPa for Pa?), the salinity and temperature, or contact.youngs_modulus_Pa."""
    mat = scenario.ice.material
    brine = (f"from salinity_ppt = {mat.salinity_ppt:g} and temperature_C = {mat.temperature_C:g}"
             if props.brine_volume_ppt is not None else "")
    notes = []
    for key, low, high, typical in PLAUSIBLE:
        value = getattr(props, key)
        if low <= value <= high:
            continue
        given = key == "compressive_strength_Pa" or getattr(mat, key) is not None
        source = (f"ice.material.{key} = {value:g} Pa" if given else
                  f"ice.material.{key}, {value:g} Pa {brine}," if brine else
                  f"contact.youngs_modulus_Pa = {value:g} Pa, the sheet's modulus where "
                  f"ice.material.{key} is not given,")
        notes.append(f"{source} is {'far below' if value < low else 'far above'} what ice has ({typical} Pa)"
                     + (": is it in Pa?" if given or not brine else ""))
    return notes
