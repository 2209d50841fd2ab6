"""User-facing errors: the CLI and the nodes print these as one line and exit non-zero."""


class GaccError(Exception):
    """Bad input from a user (file, parameter, environment). Its message names the input."""


class ConfigError(GaccError):
    """A malformed or out-of-range configuration value."""


class WeightsError(GaccError):
    """A weights or genotype file that cannot be used."""


class BagError(GaccError):
    """A bag that is missing, empty, truncated or not MCAP."""


class WriteError(GaccError):
    """An output file the system refused to write: a full disk (ENOSPC), a file-size limit
    (EFBIG), a read-only or forbidden folder (EROFS, EACCES). Its message names the file."""
