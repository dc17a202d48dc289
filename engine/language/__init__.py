"""fcp.language."""
