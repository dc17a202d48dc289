"""The procedure language and its static validation: what a procedure author writes and what
``fcp validate`` checks before anything runs.

Owns: YAML loading with the line and column of every node (yaml_source), JSON Schema checks with
located messages (schema_check), units (units) and on-board time / UTC (timebase), operator
parameters (params), expressions with their static typing of units and shapes (expressions), the
ports of the algorithms procedures may call (registry), the mission databases (mission: spacecraft,
TC and TM databases; tm_definitions; packet_layouts; verifiers) and the encoding of TC parameters
(tc_encoding), where procedure files are (procedure_files), the procedure model (procedure_model)
and its validation (procedure, on validation, declarations and typing_rules), the kinds of step,
one module each (steps), the records of checks (checks) and how values are written for people
(display).

May import: fcp.errors, fcp.resources and fcp.algorithms (a few pure helpers such as time scales),
nothing else of fcp. Everything above builds on it.
"""
