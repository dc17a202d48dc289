"""The ``fcp`` command: click's definitions of the verbs and their options (fcp.cli.app) and what
each verb does, testable without click (fcp.cli.commands). The top layer: it may import every
other subpackage of fcp, and nothing imports it.
"""
from fcp.cli.app import main

__all__ = ["main"]
