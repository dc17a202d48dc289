"""fcp.operations."""
