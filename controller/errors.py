"""Typed exceptions of the controller package (they subclass the built-ins they refine)."""


class ParameterError(ValueError):
    """A parameter file is missing, malformed, or holds a value outside its allowed range."""


class TrimError(RuntimeError):
    """No steady flight exists (or the solver failed) at the requested condition."""


class DesignError(RuntimeError):
    """The linear design phase could not produce a valid controller."""


class EnvelopeError(ValueError):
    """The assumed model has no flight envelope: it cannot climb, or has no ceiling below the
    atmosphere model's top (a ValueError, as scipy's root finders raise on such numbers)."""
