"""One flight (thesis ch. 6): a scenario flown by one law on one plant.

The scenario file and its validation (``scenario``, ``tomlio``), command profiles
(``commands``), the 20 Hz loop (``loop``) and its stop rules (``limits``), metrics
(``metrics``), flight logs and summaries (``logs``), figures (``plots``) and the ``run`` /
``compare`` jobs (``flights``). Built on ``fdm_bridge.plants``.
"""
