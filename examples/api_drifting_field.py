"""Using ILSS-DEM from Python: a drifting field in waves, its energy and contacts over time.

Run: python examples/api_drifting_field.py [OUTDIR]
"""

import sys
from pathlib import Path

import xarray as xr

from ilss.scenario import builtin_scenario
from ilss.simulation import ResultsReporter, Simulation

out = Path(sys.argv[1] if len(sys.argv) > 1 else "example-out")

scenario = builtin_scenario("drift")
# a smaller field than the demo; a periodic box holds a whole number of wave lengths
scenario.domain.x_max = 2 * scenario.water.waves.length_m
scenario.domain.y_max = 60.0
scenario.time.duration_s = 1.0

with Simulation(scenario) as sim:
    print(f"{sim.n} floes, concentration {sim.concentration:.2f}, dt = {sim.dt:.3g} s")
    sim.reporters.append(ResultsReporter(sim, out / "results.nc"))
    sim.run()

ds = xr.open_dataset(out / "results.nc")
print(ds[["kinetic_energy", "contacts"]].to_dataframe().describe().loc[["mean", "max"]])
print("final mean drift speed [m/s]:", float(abs(ds.velocity.isel(frame=-1).sel(xyz=0)).mean()))
