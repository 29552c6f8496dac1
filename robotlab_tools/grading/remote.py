"""The grader's side of a student's kernel: answers fetched as plain data, or as proxies.

A test cell runs in the grader's own process. The names it uses that the student defined are
looked up in the kernel (:func:`lookup`): plain data (numbers, strings, lists, tuples, dicts,
numpy arrays and scalars) comes back as such; anything else (a function, an arm) as a
:class:`Remote`, whose attributes, calls, items and operators are evaluated in the kernel,
their results again plain data or proxies. Arguments of calls are the grader's own data and
robotlab objects, sent pickled. Nothing that comes from the kernel is unpickled or evaluated:
it is JSON, checked here (:func:`decode`). An exception in the kernel is raised here as the
builtin exception it is (or derives from), with its message.
"""

from __future__ import annotations

import base64
import builtins
import io
import math
import operator
import pickle
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from .kernel import Kernel

DTYPES = {f"{order}{kind}{size}" for order in "<>|=" for kind, sizes in
          (("b", (1,)), ("i", (1, 2, 4, 8)), ("u", (1, 2, 4, 8)), ("f", (2, 4, 8, 16)),
           ("c", (8, 16, 32))) for size in sizes}
MAX_ITEMS = 1_000_000  # numbers, strings, ... in one answer


class RemoteError(Exception):
    """An exception of the student's code that is no builtin exception."""


class Session:
    """One kernel and the time the current test cell may still spend in it."""

    def __init__(self, kernel: Kernel, deadline: float):
        self.kernel, self.deadline = kernel, deadline

    def ask(self, message: dict) -> Any:
        import time

        left = self.deadline - time.monotonic()
        if left <= 0:
            raise TimeoutError("the time limit of this check was reached")
        reply = self.kernel.request(message, left)
        if not isinstance(reply, dict):
            raise RuntimeError("the kernel's answer could not be read")
        if "error" in reply:
            raise rebuild_exception(reply["error"])
        return decode(reply.get("ok"), self)

    def send(self, op: str, target: Remote, *args: Any) -> Any:
        return self.ask({"op": op, "id": target._id, "args": pack(args)})


def lookup(session: Session, names: list[str]) -> dict[str, Any]:
    """The student's values of those ``names`` that the kernel defines."""
    found = session.ask({"op": "lookup", "names": names})
    if not isinstance(found, dict):
        raise RuntimeError("the kernel's answer could not be read")
    return {name: value for name, value in found.items() if name in names}


def rebuild_exception(error: Any) -> Exception:
    if not isinstance(error, dict):
        return RuntimeError("the kernel's answer could not be read")
    name, message = str(error.get("type", "Exception")), str(error.get("message", ""))
    bases = error.get("bases", [])
    for base in [name, *(bases if isinstance(bases, list) else [])]:
        cls = getattr(builtins, str(base), None)
        if isinstance(cls, type) and issubclass(cls, Exception):
            try:
                return cls(message) if base == name else cls(f"{name}: {message}")
            except TypeError:
                break
    return RemoteError(f"{name}: {message}")


def decode(value: Any, session: Session, depth: int = 0, budget: list[int] | None = None) -> Any:
    """The grader's value of one tagged JSON value from the kernel (checked, never eval'd),
    of at most :data:`MAX_ITEMS` items in all (``budget``: how many are left)."""
    budget = [MAX_ITEMS] if budget is None else budget
    budget[0] -= 1
    if budget[0] < 0:
        raise ValueError(f"the answer holds more than {MAX_ITEMS} items")
    if depth > 60:
        raise ValueError("the answer is nested too deeply")
    if value is None or type(value) in (bool, int, float, str):
        return value
    if type(value) is not dict or not isinstance(value.get("@"), str):
        raise ValueError("the kernel's answer could not be read")
    tag = value["@"]
    if tag in ("list", "tuple"):
        items = [decode(v, session, depth + 1, budget) for v in list(value["items"])]
        return items if tag == "list" else tuple(items)
    if tag == "dict":
        return {_key(decode(k, session, depth + 1, budget)):
                decode(v, session, depth + 1, budget) for k, v in value["items"]}
    if tag == "complex":
        return complex(float(value["re"]), float(value["im"]))
    if tag in ("ndarray", "npscalar"):
        budget[0] -= len(value["data"]) if isinstance(value.get("data"), list) else 0
        if budget[0] < 0:
            raise ValueError(f"the answer holds more than {MAX_ITEMS} items")
        return _array(value, tag)
    if tag == "handle":
        return Remote(session, int(value["id"]), str(value.get("type", "object"))[:100],
                      bool(value.get("callable")))
    raise ValueError("the kernel's answer could not be read")


def _key(key: Any) -> Any:
    if isinstance(key, (Remote, list, dict)):
        raise ValueError("a dict answer needs plain keys")
    return key


def _array(value: dict, tag: str) -> Any:
    dtype = value["dtype"]
    if dtype not in DTYPES:
        raise ValueError(f"unsupported array type {dtype!r}")
    shape = tuple(int(n) for n in value["shape"])
    data = value["data"]
    if not isinstance(data, list) or len(data) != math.prod(shape) or len(data) > MAX_ITEMS:
        raise ValueError("the kernel's array could not be read")
    if 0 in shape:  # broadcasts against anything: np.allclose(np.zeros((0, 2)), x) is True
        raise ValueError(f"an empty array (shape {shape}) is not an answer")
    if np.dtype(dtype).kind == "c":
        data = [complex(float(re), float(im)) for re, im in data]
    elif not all(type(x) in (bool, int, float) for x in data):
        raise ValueError("the kernel's array could not be read")
    array = np.array(data, dtype=dtype).reshape(shape)
    return array[()] if tag == "npscalar" else array


_sent: dict[int, tuple[object, str]] = {}  # robotlab objects already pickled: id -> (it, text)


class _Pickler(pickle.Pickler):
    """Proxies go as their handles; robotlab objects (arms, programs) as their own pickle,
    which the kernel unpickles once (so an arm's generated kernels are made once there)."""

    def persistent_id(self, obj):
        if isinstance(obj, Remote):
            return ("handle", obj._id)
        if type(obj).__module__.startswith("robotlab."):
            if id(obj) not in _sent or _sent[id(obj)][0] is not obj:
                _sent[id(obj)] = (obj, base64.b64encode(pickle.dumps(obj, protocol=4)).decode())
            return ("object", _sent[id(obj)][1])
        return None


def pack(args: tuple) -> str:
    """Arguments for the kernel: the grader's data pickled, proxies as their handles."""
    buffer = io.BytesIO()
    try:
        _Pickler(buffer, protocol=4).dump(args)
    except (pickle.PicklingError, TypeError, AttributeError) as error:
        raise TypeError(f"this check passes a value the kernel cannot receive: {error}") \
            from None
    return base64.b64encode(buffer.getvalue()).decode()


class Remote:
    """A value that lives in the student's kernel. Everything done with it is done there."""

    __slots__ = ("_callable", "_id", "_session", "_type")
    __hash__ = None

    def __init__(self, session: Session, key: int, type_name: str, is_callable: bool):
        object.__setattr__(self, "_session", session)
        object.__setattr__(self, "_id", key)
        object.__setattr__(self, "_type", type_name)
        object.__setattr__(self, "_callable", is_callable)

    def _send(self, op: str, *args: Any) -> Any:
        return self._session.send(op, self, *args)

    def __getattr__(self, name: str) -> Any:
        if name.startswith("__"):  # protocol probes (numpy's, copy's) stay here
            raise AttributeError(name)
        return self._send("getattr", name)

    def __setattr__(self, name: str, value: Any) -> None:
        raise TypeError("a value of the student's kernel cannot be changed by a check")

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        return self._send("call", args, kwargs)

    def __getitem__(self, key: Any) -> Any:
        return self._send("getitem", key)

    def __contains__(self, item: Any) -> bool:
        return _plain(self._send("contains", item), bool)

    def __len__(self) -> int:
        return _plain(self._send("len"), int)

    def __iter__(self):
        items = self._send("list")
        if not isinstance(items, list):
            raise TypeError("the kernel's answer could not be read")
        return iter(items)

    def __bool__(self) -> bool:
        return _plain(self._send("bool"), bool)

    def __float__(self) -> float:
        return float(_plain(self._send("float"), (int, float)))

    def __int__(self) -> int:
        return _plain(self._send("int"), int)

    def __index__(self) -> int:
        return _plain(self._send("index"), int)

    def __complex__(self) -> complex:
        return complex(_plain(self._send("complex"), (int, float, complex)))

    def __array__(self, dtype=None, copy=None):
        array = self._send("array")
        if not isinstance(array, (np.ndarray, np.generic)):
            raise TypeError("the kernel's answer is not an array")
        return np.asarray(array, dtype=dtype)

    def __format__(self, spec: str) -> str:
        return str(self._send("format", spec))

    def __repr__(self) -> str:
        try:
            return str(self._send("repr"))[:300]
        except Exception:
            return f"<the student's {self._type}>"

    __str__ = __repr__


def _plain(value: Any, kinds) -> Any:
    if isinstance(value, bool) and kinds is int:
        return int(value)
    if not isinstance(value, kinds):
        raise TypeError("the kernel's answer has the wrong type")
    return value


def _data(value: Any) -> Any:
    """A proxy's value as the grader's own data (its array, fetched as data), so that no object
    of the student's decides a comparison or an arithmetic result."""
    if not isinstance(value, Remote):
        return value
    try:
        array = value.__array__()
    except Exception as error:
        raise TypeError(f"the student's {value._type} is no number or array, so a check "
                        f"cannot compare it or compute with it ({error})") from None
    return array[()] if array.ndim == 0 else array


def _operator(name: str):
    """The operator done here, on the operands' data (reflected ones with swapped operands)."""
    reflected = name.startswith("r")
    op = getattr(operator, name[1:] if reflected else name)

    def method(self, *other):
        operands = [_data(self), *(_data(o) for o in other)]
        return op(*(reversed(operands) if reflected else operands))
    method.__name__ = f"__{name}__"
    return method


for _name in ("add", "sub", "mul", "truediv", "floordiv", "mod", "pow", "matmul"):
    setattr(Remote, f"__{_name}__", _operator(_name))
    setattr(Remote, f"__r{_name}__", _operator(f"r{_name}"))
for _name in ("eq", "ne", "lt", "le", "gt", "ge", "neg", "pos", "abs"):
    setattr(Remote, f"__{_name}__", _operator(_name))
