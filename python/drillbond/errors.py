"""Exceptions of the drillbond package."""


class ModelError(Exception):
    """An error in a model a user wrote: bad XML, attribute, parameter, causal conflict, ...

    ``file`` and ``line`` say where (``line`` 0 when unknown), ``message`` what, without the
    location; ``str(error)`` is the complete ``file:line: error: message`` text the CLI prints.
    """

    def __init__(self, text, file="", line=0, message=""):
        super().__init__(text)
        self.file = file
        self.line = line
        self.message = message or text

    def __reduce__(self):  # pickles with its attributes (Dask sends errors from workers)
        return (type(self), (str(self), self.file, self.line, self.message))


class SweepError(RuntimeError):
    """Some points of a sweep failed on every attempt.

    ``failures`` maps point index -> the error message of its last attempt; ``result`` is the
    DataFrame of the points that did complete; ``partial_path`` the CSV they were written to (when
    the sweep has an ``out`` folder: running the same sweep again resumes from it); ``attempts``
    maps each failed point to the number of times it was tried.
    """

    def __init__(self, failures, result, partial_path=None, attempts=None):
        self.failures = dict(failures)
        self.attempts = dict(attempts or {})
        self.result = result
        self.partial_path = partial_path
        shown = ", ".join(f"point {p}: {m}" for p, m in sorted(self.failures.items())[:5])
        more = "" if len(self.failures) <= 5 else f" (and {len(self.failures) - 5} more)"
        super().__init__(f"{len(self.failures)} sweep point(s) failed: {shown}{more}")

    def __reduce__(self):
        return (type(self), (self.failures, self.result, self.partial_path, self.attempts))
