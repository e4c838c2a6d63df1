"""The one error type for bad user input, shared by every package of the project."""


class InputError(ValueError):
    """A user's file, key or value is wrong. The message is one line naming the file and the key
    (or line) and what was expected; the CLI prints it and exits with status 2."""
