"""hevsim.DataError: bad input, with its place (file, line, key) where the message names one."""


class DataError(ValueError):
    """Bad input data: a file, a value or an argument that hevsim refuses.

    ``str(e)`` is hevsim's message, ``"file:line: key: what was expected, found ..."``; the
    attributes hold its parts (``None`` where the message has none): ``file`` (the data file,
    ``"<arrays>"`` for a cycle given as arrays: its line 2 is sample 0), ``line`` (1-based) and
    ``key`` (the TOML key, CSV column or argument name). Pickles with its attributes (Dask).
    """

    def __init__(self, message, file=None, line=None, key=None):
        super().__init__(message)
        self.message = message
        self.file = file
        self.line = line
        self.key = key

    def __reduce__(self):
        return (DataError, (self.message, self.file, self.line, self.key))
