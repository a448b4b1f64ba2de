"""Campaigns: many sampled flights of one base scenario with several laws, resumable, on local
workers or a Dask cluster.

The campaign file and its draws (``campaign_file``), the runner and its tables
(``campaign``) and the figures (``campaign_plots``). Built on ``fdm_bridge.flight``.
"""
