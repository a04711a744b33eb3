"""Results as labelled xarray datasets and netCDF files."""
