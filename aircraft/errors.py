"""The one error type for bad user input, shared by every package of the project, the one
"did you mean" suggestion its messages give, and the one check of a table's keys."""

import difflib
from collections.abc import Iterable, Mapping


class InputError(ValueError):
    """A user's file, key or value is wrong. The message is one line naming the file and the key
    (or line) and what was expected; the CLI prints it and exits with status 2."""


def did_you_mean(word: str, options: Iterable[str], cutoff: float = 0.5) -> str:
    """' (did you mean 'x'?)' for the option closest to ``word``, or '' when none is close: the
    one suggestion every input error of the project gives."""
    close = difflib.get_close_matches(word, list(options), n=1, cutoff=cutoff)
    return f" (did you mean {close[0]!r}?)" if close else ""


def reject_unknown_keys(entry: Mapping[str, object], allowed: Iterable[str], where: str, expected: str = "") -> None:
    """InputError for the first key of ``entry`` not in ``allowed``: '<where>: unknown key 'k'
    (did you mean ...?)[; expected <expected>]'."""
    allowed = tuple(allowed)
    unknown = [k for k in entry if k not in allowed]
    if unknown:
        tail = f"; expected {expected}" if expected else ""
        raise InputError(f"{where}: unknown key {unknown[0]!r}{did_you_mean(unknown[0], allowed)}{tail}")
