"""fcp engine: load, validate and run declarative AOCS flight control procedures."""
