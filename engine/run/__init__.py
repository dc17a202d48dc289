"""The ground run of a procedure: from validated procedure, parameters and TM to a committed,
archived run folder.

Owns: the runner (steps in order, outputs bound by name), checks and waivers (checks, waivers),
TC parameter encoding (tc_encoding), the canonical stack and its SHA-256 (canonical), the run
folder's rendering through the templates (artefacts) and its atomic commit (run_commit), the run
archive (archive), approvals of procedure content (approvals), ``fcp test`` and its goldens
(testing, reporting_formats) and the handling of SIGINT/SIGTERM during a run (interrupts).

May import: fcp.tm, fcp.language, fcp.errors, fcp.resources, fcp.algorithms. Never the
operations, the interfaces, the campaigns or the CLI.
"""
