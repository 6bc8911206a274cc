"""Numba hot loops. Kernels take flat float64/int arrays and scalars, never Python objects."""

import os

import numba

#: Numba's threading layers in the order it tries them, unless NUMBA_THREADING_LAYER or
#: NUMBA_THREADING_LAYER_PRIORITY is set: OpenMP before TBB. With TBB (Debian's libtbb12 2021.8, Numba 0.68),
#: 2 threads that shared the 2 cores with another process for 20 s fell from about 1.6 to 80 ms per step
#: and stayed there after the other process had ended; OpenMP slowed while shared and recovered
#: (bench/threading_layers.py). The layer is chosen at the first parallel launch, after this import.
THREADING_LAYER_PRIORITY = ["omp", "tbb", "workqueue"]
if not {"NUMBA_THREADING_LAYER", "NUMBA_THREADING_LAYER_PRIORITY"} & os.environ.keys():
    numba.config.THREADING_LAYER_PRIORITY = THREADING_LAYER_PRIORITY

#: LLVM fast-math flags for the force loops: reassociation and reciprocals, but NaN and Inf keep
#: their meaning (no 'nnan'/'ninf'), so the stability guard still sees them. Results stay
#: bit-identical between runs of one build on one machine.
FAST = {"reassoc", "contract", "arcp", "nsz", "afn"}
