"""fcp.interfaces."""
