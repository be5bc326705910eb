"""The paper's tables over several seeds: the runs they stand on (``evaluations``), their
figures aggregated over the seeds (``table``) and the Markdown report (``markdown``)."""
