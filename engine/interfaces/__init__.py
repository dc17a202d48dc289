"""Interfaces to mission control systems: what leaves fcp for a ground system, and mission
databases that come in from one.

Owns: ``fcp export-stack`` (stack_export) and its formats, ECSS PUS-C telecommand packets
(pus_tc), Yamcs command stacks (yamcs_stack), SPELL procedures (spell_procedure), and the XTCE
mission database export and import (xtce_export, xtce_import).

May import: fcp.run (the archived run it exports), fcp.tm, fcp.language, fcp.errors,
fcp.resources, fcp.algorithms. Not fcp.campaign (a sibling), fcp.operations or fcp.cli.
"""
