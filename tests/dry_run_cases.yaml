# Every procedure of procedures/ is dry-run by tests/test_dry_runs.py with each parameter set
# listed here; its TC stack is compared to tests/golden/<id>__<case>.tc_stack.json (reviewed).
# Regenerate after a reviewed change with: FCP_UPDATE_GOLDEN=1 python -m pytest tests/test_dry_runs.py
FCP-AC0600:
  out_of_plane: {mode: out_of_plane}
  in_plane: {mode: in_plane}
  torsion: {mode: torsion}
  rcs_orb_off: {mode: out_of_plane, rcs_orb_switched_on: "false"}
