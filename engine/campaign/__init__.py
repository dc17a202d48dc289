"""fcp.campaign."""
