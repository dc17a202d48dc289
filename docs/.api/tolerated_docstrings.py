"""A griffe extension for the algorithms reference: docstring parser options per object.

mkdocstrings parses every docstring of fcp with the handler's options (numpydoc, warnings on), and
a strict build fails on a warning. A docstring whose sections the numpy parser misreads is given
its own options here, named in mkdocs.yml, so that the others keep every check and the
docstring itself (fcp.algorithms is not edited for the site) stays as it is.
"""
from __future__ import annotations

from typing import Any

from griffe import Extension, Object


class ToleratedDocstrings(Extension):
    def __init__(self, objects: dict[str, dict[str, Any]] | None = None) -> None:
        super().__init__()
        self.objects = objects or {}

    def on_object(self, *, obj: Object, **kwargs: Any) -> None:
        options = self.objects.get(obj.path)
        if options and obj.docstring is not None:
            obj.docstring.parser_options = {**obj.docstring.parser_options, **options}
