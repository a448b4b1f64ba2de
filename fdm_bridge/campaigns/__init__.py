"""Campaigns: many sampled flights of one base scenario with several laws, resumable, on local
workers or a Dask cluster.

The campaign file and its draws (``campaign_file``) and its schema (``campaign_schema``), the
runner (``campaign``) with its plan and folder (``campaign_plan``), engines
(``campaign_engines``) and tables (``campaign_tables``), and the figures
(``campaign_plots``). Built on ``fdm_bridge.flight``.
"""
