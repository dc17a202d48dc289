"""fcp.run."""
