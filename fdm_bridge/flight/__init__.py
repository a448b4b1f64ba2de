"""One flight (thesis ch. 6): a scenario flown by one law on one plant.

The scenario file and its validation (``scenario``: its schema ``scenario_schema`` and
rules ``scenario_checks``; ``tomlio``), command profiles (``commands``), a flight's set-up (``setup``: the failure schedule ``failure_schedule``, the
cost's yardstick ``yardstick``, the stop rules ``stop_rules`` of the ``limits``, the log's named
columns ``flight_log``), the 20 Hz loop that steps it (``loop``), metrics (``metrics``),
flight logs and summaries (``logs``), figures (``plots``) and the ``run`` / ``compare`` jobs
(``flights``). Built on ``fdm_bridge.plants``.
"""
