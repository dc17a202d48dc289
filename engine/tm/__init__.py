"""Telemetry: reading TM the way it arrives and giving it to a run as checked tables.

Owns: the TM table of one file and the bounds on what is read (tm_file), TM CSV files (csv_reader,
utc_dates), CCSDS packet files (packets), fine datation of packet-structured samples (datation),
snapshots, windows and events over several files (telemetry), files that grow while an execution
follows them (live_tm, tm_source), the TC history in TM (tc_history) and plot decimation
(decimation).

May import: fcp.language (the mission's TM definitions and packet layouts, time), fcp.errors,
fcp.algorithms. Never the run, the operations or the interfaces.
"""
