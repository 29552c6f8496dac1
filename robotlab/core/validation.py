"""Checks on user input, with messages that name the argument and say what was expected.

Every public entry point passes its arguments through these few functions, so a string, a
``None``, a complex number, an integer too large for a float, a NaN or an infinity is refused
the same way everywhere, before it can turn into a raw numpy error or a silent NaN.

>>> joint_array([0, 1], ["theta1", "theta2"])
array([0., 1.])
>>> joint_array([0, None], ["theta1", "theta2"])
Traceback (most recent call last):
...
ValueError: q must be finite; got None for theta2 at index (1,)
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping, Sequence

import numpy as np
import sympy as sp

FLOAT_MAX = float(np.finfo(float).max)
_NOT_FINITE = (sp.nan, sp.zoo, sp.oo, sp.S.NegativeInfinity)


def real_parameter(value, what: str) -> sp.Expr:
    """``value`` (a real number or a sympy expression, symbols allowed) as a sympy expression,
    or an error naming ``what``: refused are other types, complex values, NaN, infinities and
    numbers too large for a float.

    >>> real_parameter(8, "a")
    8
    >>> real_parameter(sp.nan, "DH parameter a")
    Traceback (most recent call last):
    ...
    ValueError: DH parameter a must be finite; got nan
    """
    if isinstance(value, sp.Basic):
        if not isinstance(value, sp.Expr):
            raise TypeError(f"{what} must be a real number or a sympy expression; got "
                            f"{type(value).__name__} {value}")
        if value.has(*_NOT_FINITE):
            raise ValueError(f"{what} must be finite; got {value}")
        if value.has(sp.I) or value.is_extended_real is False:
            raise ValueError(f"{what} must be real; got {value}")
        if value.is_Number and abs(value) > FLOAT_MAX:
            raise ValueError(f"{what} must fit a float (magnitude at most {FLOAT_MAX:.4g}); "
                             f"got {_shown(value)}")
        return value
    if isinstance(value, numbers.Integral):
        if abs(int(value)) > FLOAT_MAX:
            raise ValueError(f"{what} must fit a float (magnitude at most {FLOAT_MAX:.4g}); "
                             f"got {_shown(value)}")
        return sp.Integer(int(value))
    if isinstance(value, numbers.Real):
        if not math.isfinite(value):
            raise ValueError(f"{what} must be finite; got {value}")
        return sp.sympify(value)  # a checked number: Float, or Rational for a Fraction
    if isinstance(value, numbers.Complex):
        raise ValueError(f"{what} must be real; got {value}")
    raise TypeError(f"{what} must be a real number or a sympy expression; got "
                    f"{type(value).__name__} {value!r}")


def transform_matrix(matrix, what: str) -> sp.Matrix:
    """``matrix`` as a 4x4 sympy homogeneous transform (bottom row 0, 0, 0, 1) whose entries
    pass :func:`real_parameter`; ``None`` gives the identity.

    >>> transform_matrix(None, "tool") == sp.eye(4)
    True
    """
    if matrix is None:
        return sp.eye(4)
    try:
        entries = np.asarray(matrix, dtype=object)
    except ValueError:  # ragged rows
        entries = None
    if entries is None or entries.shape != (4, 4):
        got = f"shape {entries.shape}" if entries is not None and entries.ndim else repr(matrix)
        raise ValueError(f"{what} must be a 4x4 homogeneous transform; got {got}")
    entries = [[real_parameter(entries[i, j], f"{what}[{i}, {j}]") for j in range(4)]
               for i in range(4)]
    matrix = sp.Matrix(entries)
    if (matrix[3, :] - sp.Matrix([[0, 0, 0, 1]])).is_zero_matrix is not True:
        raise ValueError(f"{what} must be a homogeneous transform with bottom row [0, 0, 0, 1]; "
                         f"got {list(matrix[3, :])}")
    return matrix


def float_array(values, what: str, names: Sequence | None = None) -> np.ndarray:
    """``values`` as a float array, every entry finite, or an error naming ``what`` (and the
    entry's name from ``names``, indexed by the last axis).

    >>> float_array([[1, 2]], "points")
    array([[1., 2.]])
    """
    return _finite(_floats(values, what, names), values, what, names)


def joint_array(q, variables: Sequence) -> np.ndarray:
    """The argument ``q`` as a finite float array of shape (n,) or (..., n), for joints
    ``variables``.

    >>> joint_array([0, 1], ["theta1", "theta2"])
    array([0., 1.])
    """
    return batched_vector(q, variables, "q", "joint values", hint=". For symbolic results "
                          "use fk_symbolic() and substitute there.")


def batched_vector(values, names: Sequence, what: str, noun: str = "components",
                   hint: str = "") -> np.ndarray:
    """``values`` as a finite float array of shape (k,) or (..., k), one entry per name.

    >>> batched_vector([[0, 1, 0]], ("x", "y", "z"), "force").shape
    (1, 3)
    """
    try:
        array = _floats(values, what, names)
    except TypeError as exc:
        raise TypeError(f"{exc}{hint}") from None
    k = len(names)
    if array.ndim == 0 or array.shape[-1] != k:
        raise ValueError(f"{what} must hold {k} {noun} ({_names(names)}) as shape ({k},) or "
                         f"(N, {k}); got shape {array.shape}")
    return _finite(array, values, what, names)


def fixed_vector(values, names: Sequence[str], what: str) -> np.ndarray:
    """``values`` as a finite float array with one entry per name, or an error saying so.

    >>> fixed_vector((0, 10, 0), ("fx", "fy", "fz"), "force")
    array([ 0., 10.,  0.])
    """
    array = _floats(values, what, names)
    if array.shape != (len(names),):
        raise ValueError(f"{what} needs {len(names)} values ({_names(names)}); got {values!r}")
    return _finite(array, values, what, names)


def _floats(values, what: str, names: Sequence | None) -> np.ndarray:
    """``values`` as a float array; strings, None, complex numbers and integers too large for
    a float are refused (numpy would raise its own errors or, for None, give NaN)."""
    if values is None:
        raise TypeError(f"{what} must be numbers{_listed(names)}; got None")
    if getattr(values, "dtype", None) is not None and np.iscomplexobj(values):
        raise ValueError(f"{what} must be real; got {values!r}")
    try:
        array = np.asarray(values)
        if array.dtype.kind in "USV":  # numpy would parse "5" as 5.0
            raise TypeError("text")
        if array.dtype.kind == "c":
            raise ValueError(f"{what} must be real; got {values!r}")
        return array.astype(float, copy=False)
    except OverflowError:
        raise ValueError(f"{what} must fit a float (magnitude at most {FLOAT_MAX:.4g}); got "
                         f"{_shown_entries(values)}") from None
    except (TypeError, ValueError) as exc:
        if "must be real" in str(exc) or _is_complex(values):
            raise ValueError(f"{what} must be real; got {values!r}") from None
        raise TypeError(f"{what} must be numbers{_listed(names)}; got {values!r}") from exc


def _finite(array: np.ndarray, values, what: str, names: Sequence | None) -> np.ndarray:
    """``array`` if every entry is finite, else an error naming the first entry that is not
    (as given in ``values``, so that a None is shown as None, not as nan)."""
    finite = np.isfinite(array)
    if not finite.all():
        where = tuple(int(i) for i in np.argwhere(~finite)[0])
        shown = "None" if _entry(values, where) is None else str(array[where])
        named = names is not None and where and where[-1] < len(names)
        name = f" for {names[where[-1]]}" if named else ""
        at = f" at index {where}" if where else ""
        raise ValueError(f"{what} must be finite; got {shown}{name}{at}")
    return array


def symbolic_vector(values, names: Sequence[str], what: str) -> sp.Matrix:
    """``values`` as a sympy column with one entry per name, each passing
    :func:`real_parameter`.

    >>> symbolic_vector([0, sp.Symbol("f"), 0], ("x", "y", "z"), "force").T
    Matrix([[0, f, 0]])
    """
    k = len(names)
    entries = None if isinstance(values, str) else np.asarray(values, dtype=object)
    if entries is None or entries.shape not in ((k,), (k, 1), (1, k)):
        raise ValueError(f"{what} must hold {k} components ({_names(names)}); got {values!r}")
    return sp.Matrix([real_parameter(v, f"{what}[{i}]") for i, v in enumerate(entries.ravel())])


def overflow_guard(result: np.ndarray, what: str, sample_ndim: int) -> np.ndarray:
    """``result`` unchanged if finite; else an error saying that ``what`` overflows a float.
    The trailing ``sample_ndim`` axes hold one sample; the leading ones index a batch.

    >>> overflow_guard(np.array([1.0]), "the loads", 1)
    array([1.])
    >>> overflow_guard(np.array([[1.0], [np.inf]]), "loads", 1)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: loads overflow the float range (...) at sample (1,): scale the input down...
    """
    finite = np.isfinite(result)
    if not finite.all():
        bad = ~finite.reshape(*result.shape[:result.ndim - sample_ndim], -1).all(axis=-1)
        at = f" at sample {tuple(int(i) for i in np.argwhere(bad)[0])}" if bad.ndim else ""
        raise ValueError(f"{what} overflow the float range (a magnitude above {FLOAT_MAX:.4g})"
                         f"{at}: scale the input down (e.g. other units)")
    return result


def broadcast_numbers(**named) -> list[np.ndarray]:
    """The named arguments as finite float arrays broadcast to one shape, or an error that
    names the argument (a string, None, an int too large for a float, NaN, shapes that do
    not broadcast).

    >>> [a.shape for a in broadcast_numbers(x=[1.0, 2.0], y=0.0)]
    [(2,), (2,)]
    """
    arrays = [float_array(value, name) for name, value in named.items()]
    if len({a.shape for a in arrays}) == 1:
        return arrays
    try:
        return list(np.broadcast_arrays(*arrays))
    except ValueError:
        shapes = ", ".join(f"{name} {a.shape}" for name, a in zip(named, arrays, strict=True))
        names = list(named)
        together = " and ".join([", ".join(names[:-1]), names[-1]] if len(names) > 1 else names)
        raise ValueError(f"{together} must have shapes that broadcast together; "
                         f"got {shapes}") from None


def _names(variables: Sequence) -> str:
    return ", ".join(map(str, variables))


def _listed(names: Sequence | None) -> str:
    return "" if names is None else f" ({_names(names)})"


def _shown(value) -> str:
    """A number as short text: an integer of hundreds of digits is described, not printed."""
    digits = str(abs(int(value))) if isinstance(value, (numbers.Integral, sp.Integer)) else ""
    return f"an integer of {len(digits)} digits" if len(digits) > 20 else str(value)


def _shown_entries(values) -> str:
    if isinstance(values, numbers.Integral):
        return _shown(values)
    if isinstance(values, Sequence) and not isinstance(values, str):
        return "[" + ", ".join(_shown_entries(v) for v in values) + "]"
    return repr(values)


def _is_complex(values) -> bool:
    try:
        return np.iscomplexobj(np.asarray(values))
    except (TypeError, ValueError):
        return False


def _entry(values, where: tuple):
    """The entry of ``values`` at ``where`` as given (so that None is not shown as nan)."""
    try:
        return np.asarray(values, dtype=object)[where]
    except (IndexError, ValueError):
        return np.nan


def symbols_by_name(symbols, values: dict) -> dict:
    """Map ``values`` keyed by name (or symbol) onto the given sympy ``symbols``; each value
    must pass :func:`real_parameter`.

    >>> symbols_by_name({sp.Symbol("L1", positive=True)}, {"L1": 8})
    {L1: 8}
    """
    if not isinstance(values, Mapping):
        raise TypeError(f"values must be a dict of parameter values such as {{'L1': 8}}; got "
                        f"{type(values).__name__} {values!r}")
    by_name = {s.name: s for s in symbols}
    out = {}
    for key, value in values.items():
        name = getattr(key, "name", key)
        if name not in by_name:
            known = ", ".join(sorted(by_name)) or "none"
            raise KeyError(f"no symbolic parameter named {name!r} (this arm has: {known})")
        out[by_name[name]] = real_parameter(value, name)
    return out


_PLAIN = {float, int, np.float64}


def plain_floats(*values) -> list[float] | None:
    """The values as finite Python floats if all are plain numbers (the one-target fast paths),
    else None (and the array path gives the error, if any).

    >>> plain_floats(1, 2.5), plain_floats(1.0, float("nan")), plain_floats("1")
    ([1.0, 2.5], None, None)
    """
    out = []
    for value in values:
        if type(value) not in _PLAIN:
            return None
        try:
            number = float(value)
        except OverflowError:
            return None
        if number - number != 0.0:  # NaN or inf
            return None
        out.append(number)
    return out


def plain_row(values, count: int) -> list[float] | None:
    """One row of ``count`` plain numbers as floats (one target), else None."""
    if isinstance(values, np.ndarray) and values.shape == (count,):
        values = values.tolist()
    if isinstance(values, list | tuple) and len(values) == count:
        return plain_floats(*values)
    return None
