"""The exception raised for every invalid grasp, grasp file, key or batch row."""

from __future__ import annotations

from typing import Optional, Tuple


class GraspError(ValueError):
    """An invalid grasp: what is wrong and where.

    Attributes:
        key: the key path it is about, as in the grasp file (``finger[2].joint[1].stiffness``:
            ``[[finger]]`` and ``[[finger.joint]]`` tables counted from 1, elements of number
            arrays from 0); empty for whole-file errors.
        reason: what is wrong (with a "did you mean" suggestion for unknown keys).
        file: the file name (``"<string>"`` for ``loads``, ``"<python>"`` for grasps built
            from Python objects).
        line, column: 1-based position in the file, when known (``None`` otherwise).

    ``str(err)`` is ``file:line:column: key: reason``.
    """

    key: str
    reason: str
    file: str
    line: Optional[int]
    column: Optional[int]

    def __init__(
        self,
        message: str,
        key: str = "",
        reason: str = "",
        file: str = "",
        line: Optional[int] = None,
        column: Optional[int] = None,
    ) -> None:
        super().__init__(message)
        self.key = key
        self.reason = reason or message
        self.file = file
        self.line = line
        self.column = column

    def __reduce__(self) -> Tuple[type, Tuple[str, str, str, str, Optional[int], Optional[int]]]:
        return (type(self), (str(self), self.key, self.reason, self.file, self.line, self.column))
