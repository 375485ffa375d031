"""Result objects of the mechanics lab and the replays: the JSON document the command line
writes (``tsg bend --json`` and the others), with its keys as attributes."""

import json


class Result:
    """A job's result: ``r.ei_sim`` or ``r["ei_sim"]``; nested objects are Results too.

    The fields are exactly those of the command line's ``--json`` output (docs/mechanics.md);
    values in simulation units have their SI values beside them (keys ending ``_si``, ``_m``,
    ``_s``, ``_n``).
    """

    def __init__(self, doc):
        object.__setattr__(self, "_doc", doc)

    def __getattr__(self, key):
        try:
            return _wrap(self._doc[key])
        except KeyError:
            raise AttributeError(
                f"no field '{key}' (fields: {', '.join(self._doc)})") from None

    def __setattr__(self, key, value):
        raise AttributeError("a Result is read-only")

    def __getitem__(self, key):
        return _wrap(self._doc[key])

    def __contains__(self, key):
        return key in self._doc

    def __iter__(self):
        return iter(self._doc)

    def keys(self):
        return self._doc.keys()

    def to_dict(self):
        """The document as plain dicts and lists (a deep copy)."""
        return json.loads(json.dumps(self._doc))

    def json(self, indent=2):
        """The document as JSON text, as ``--json`` writes it."""
        return json.dumps(self._doc, indent=indent)

    def save(self, path):
        """Writes the document as JSON to ``path`` (atomically: a temporary file, renamed)."""
        import os
        import tempfile
        folder = os.path.dirname(os.path.abspath(path))
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=".tmp-", suffix=".json")
        try:
            with os.fdopen(fd, "w") as f:
                f.write(self.json())
                f.write("\n")
            os.replace(tmp, path)
        except BaseException:
            os.unlink(tmp)
            raise

    def __dir__(self):
        return list(self._doc) + ["to_dict", "json", "save", "keys"]

    def __repr__(self):
        shown = {k: v for k, v in self._doc.items() if not isinstance(v, (list, dict))}
        return "Result(" + ", ".join(f"{k}={v!r}" for k, v in shown.items()) + ", ...)"


def _wrap(value):
    return Result(value) if isinstance(value, dict) else value
