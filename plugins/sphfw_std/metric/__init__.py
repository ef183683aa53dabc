"""Metrics a parameter study records from each finished run (``sphfw study``)."""
