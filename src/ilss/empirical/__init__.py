"""Design formulas for ice loads, to set beside the DEM: ships in level ice, piles, cones.

- ships: Lindqvist (1989) and Riska et al. (1997) level-ice resistance;
- piles: ISO 19906 global crushing and Korzhavin (1962);
- cones and sloping structures: Croasdale (ISO 19906, 2-D), Ralston (1977) and the elastic plate's bracket;
- plates: the elastic floating sheet under an edge line load (the theory behind the breaking terms);
- hull: the main dimensions and bow angles of a hull, measured on its mesh;
- estimates: the formulas applied to a scenario (``ilss formulas``, the report's table).

Every formula takes keyword arguments in SI units and returns an Estimate [N]; docs/formulas.md
lists each one with its symbols, source and range of validity.
"""

from .common import Estimate
from .cones import cone_breaking_ranges, croasdale_load, elastic_plate_cone_load, ralston_load
from .estimates import (
    StructureEstimates,
    fallback_window_notes,
    print_formulas,
    report_estimates,
    results_estimates,
    scenario_estimates,
)
from .hull import HullParameters, hull_parameters
from .piles import ISO_REFERENCE_STRENGTH_PA, afanasev_indentation, iso19906_crushing, korzhavin_load
from .plates import PlateEdgeLoad, characteristic_length, floating_plate_edge_load
from .ships import lindqvist_resistance, riska_resistance

__all__ = [
    "ISO_REFERENCE_STRENGTH_PA", "Estimate", "HullParameters", "PlateEdgeLoad", "StructureEstimates",
    "afanasev_indentation", "characteristic_length", "cone_breaking_ranges", "croasdale_load",
    "elastic_plate_cone_load",
    "fallback_window_notes", "floating_plate_edge_load", "hull_parameters", "iso19906_crushing", "korzhavin_load",
    "lindqvist_resistance", "print_formulas", "ralston_load", "report_estimates", "results_estimates",
    "riska_resistance", "scenario_estimates",
]
