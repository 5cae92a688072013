"""The exceptions landfish raises. Each carries the harness's one-line message
naming the field or value at fault, the same text the CLI prints."""


class LandfishError(Exception):
    """Anything landfish refuses or cannot finish."""


class InputError(LandfishError, ValueError):
    """What was given cannot be used: an unknown scenario, engine or key, a
    value out of range (the CLI's exit status 2)."""


class RunError(LandfishError, RuntimeError):
    """A run could not finish, for example an engine diverged (the CLI's exit
    status 1)."""


# Shown as landfish.InputError, where users import them from.
for _cls in (LandfishError, InputError, RunError):
    _cls.__module__ = "landfish"
