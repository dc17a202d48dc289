"""``python -m fcp``: the same command as ``fcp``."""
from fcp.cli.app import main

if __name__ == "__main__":
    main()
