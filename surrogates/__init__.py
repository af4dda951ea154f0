"""Campaigns of coupled runs, surrogates of their safety indices, and safety maps.

- :mod:`surrogates.space`: parameters (scenario keys with ranges or levels) and designs
  (full grid, Latin hypercube, Sobol; categorical levels crossed; irregularity seeds);
- :mod:`surrogates.campaign`: :func:`run_campaign` on any ``concurrent.futures``
  executor (process pool, Dask) into a :class:`~surrogates.store.CampaignStore`;
- :mod:`surrogates.models`: a torch deep ensemble and a scikit-learn Gaussian process
  with the scikit-learn API; :mod:`surrogates.surrogate`: the surrogate of a store
  (inputs, ranges, units, save/load, out-of-range flags);
- :mod:`surrogates.active`: active learning of the limit contour (AK-MCS);
- :mod:`surrogates.maps`: safety maps from a surrogate or by direct runs.
"""
from .campaign import (CampaignInterrupted, CampaignReport, dask_executor, process_pool,
                       run_campaign, scenario_spec)
from .space import Design, Parameter, grid, parse_grid, parse_range, sample
from .store import CampaignStore

__all__ = ["CampaignInterrupted", "CampaignReport", "CampaignStore", "Design", "Parameter",
           "dask_executor", "grid", "parse_grid", "parse_range", "process_pool",
           "run_campaign", "sample", "scenario_spec"]
