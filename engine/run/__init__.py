"""The ground run of a procedure: from validated procedure, parameters and TM to a committed,
archived run folder.

Owns: the runner (steps in order through their kinds, outputs bound by name, checks judged), the
TM of a run, recorded or simulated (run_tm), the stack and report assembled from what the steps
did (run_report), waivers (waivers), the canonical stack and its SHA-256 (canonical), the run
folder's rendering through the templates (artefacts) and its atomic commit (run_commit), the run
archive (archive), approvals of procedure content (approvals), ``fcp test`` and its goldens
(testing, reporting_formats) and the handling of SIGINT/SIGTERM during a run (interrupts).

May import: fcp.tm, fcp.language, fcp.errors, fcp.resources, fcp.algorithms. Never the
operations, the interfaces, the campaigns or the CLI.
"""
