"""Hydrodynamic databases: BEM coefficients (Capytaine), WAMIT and RAO-table import, one in-memory form."""
