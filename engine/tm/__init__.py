"""fcp.tm."""
