"""Typed errors of the trainer: every one names the file and the field at fault."""


class DataError(ValueError):
    """Bad input data: a missing file, a wrong unit, an unknown object, an empty mask."""

    def __init__(self, path, field: str, message: str):
        self.path = str(path)
        self.field = field
        super().__init__(f"{self.path}: {field}: {message}")


class ConfigError(ValueError):
    """A configuration value that does not exist or is out of range."""

    def __init__(self, field: str, message: str):
        self.field = field
        super().__init__(f"config {field}: {message}")
