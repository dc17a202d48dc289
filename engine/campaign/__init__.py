"""Sensitivity campaigns: one procedure run over many samples of its parameters and simulator
settings, with statistics of its outputs.

Owns: the campaign specification, its sample design and the per-sample run (design) and the local
or remote Dask cluster that runs the samples with cancellation and per-sample failures (cluster).

May import: fcp.run, fcp.tm, fcp.language, fcp.errors, fcp.resources, fcp.algorithms. Not
fcp.interfaces (a sibling), fcp.operations or fcp.cli.
"""
