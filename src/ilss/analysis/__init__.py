"""Analysis of results files: load statistics and spectra."""
