"""Executing a procedure with an operator against recorded or live TM.

Owns: ``fcp execute`` (execution): the executor the step kinds execute against, prompts,
Go/No-Go points, TC releases recorded as the operator's act, resume after a stop; the operator's
answers (answers) and the as-run journal (journal); the operator's terminal (console); judging TC
verifiers in their windows counted from the release (verifiers); and ``fcp replay``, which writes
a dry run's simulated TM progressively for training and tests (replay).

May import: fcp.interfaces, fcp.campaign, fcp.run, fcp.tm, fcp.language, fcp.errors,
fcp.resources, fcp.algorithms. Not fcp.cli.
"""
