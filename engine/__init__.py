"""fcp: declarative engine for spacecraft AOCS flight control procedures.

The installed distribution has this one top-level import package. Its subpackages, from the
bottom layer up (the layers are contracts of import-linter in pyproject.toml):

- ``fcp.errors``, ``fcp.resources``: the located problems and exit codes; the data folders;
- ``fcp.language``: the procedure language (YAML, schema, expressions, units, parameters, the
  mission databases, the algorithm ports) and its static validation;
- ``fcp.tm``: telemetry files, packets, fine datation, live sources, decimation;
- ``fcp.run``: the ground run of a procedure, checks and waivers, run folders, archive, approvals;
- ``fcp.interfaces``: exports to and imports from mission control systems (XTCE, PUS, Yamcs, SPELL);
- ``fcp.campaign``: sensitivity campaigns over many runs;
- ``fcp.operations``: execution against TM with an operator (console, verifiers, replay);
- ``fcp.cli``: the ``fcp`` command.

``fcp.algorithms`` (pure numerical ground processing, usable from a notebook) imports nothing of
the rest; the data folders are ``fcp.procedures``, ``fcp.templates`` and ``fcp.schemas``. In the
repository this package is the folder engine/, and the others are top-level folders mapped into
it by pyproject.toml's package-dir.
"""


def __getattr__(name: str):
    # ``fcp.__version__`` is read from the installed metadata when asked for: importlib.metadata
    # costs more at start-up than the rest of this package's import, and most commands never ask.
    if name == "__version__":
        from importlib.metadata import PackageNotFoundError, version

        try:
            return version("fcp")
        except PackageNotFoundError:  # pragma: no cover - a checkout that is not installed
            return "0+unknown"
    raise AttributeError(f"module 'fcp' has no attribute {name!r}")
