"""The grader's helper inside a student's kernel (its source is run there at start-up, as
module ``_robotlab_grader``; nothing here is trusted by the grader).

It answers the grader's requests (:mod:`robotlab_tools.grading.remote`; messages of their own
type on the shell channel): look names up, get an attribute, call, apply an operator, convert to an
array. Values go back as JSON, plain data
tagged by type; anything that is not plain data stays in the kernel and goes back as a handle.
Arguments come in pickled (the grader's own data and robotlab objects).
"""

import base64
import builtins
import json
import operator
import pickle
import sys

SCALAR_KINDS = "biufc"
_objects: dict = {}


def _handle(value):
    key = len(_objects) + 1
    _objects[key] = value
    return {"@": "handle", "id": key, "type": type(value).__name__, "callable": callable(value)}


def encode(value, depth=0):
    """JSON-able form of ``value``: plain data, or a handle to it."""
    if depth > 50:
        raise ValueError("the value is nested too deeply to send")
    if type(value) in (bool, int, float, str, type(None)):
        return value
    if type(value) is complex:
        return {"@": "complex", "re": value.real, "im": value.imag}
    if type(value) in (list, tuple):
        return {"@": type(value).__name__, "items": [encode(v, depth + 1) for v in value]}
    if type(value) is dict:
        return {"@": "dict", "items": [[encode(k, depth + 1), encode(v, depth + 1)]
                                       for k, v in value.items()]}
    numpy = sys.modules.get("numpy")
    if numpy is not None and isinstance(value, (numpy.ndarray, numpy.generic)) \
            and value.dtype.kind in SCALAR_KINDS:
        array = numpy.asarray(value)
        flat = array.ravel().tolist()
        if array.dtype.kind == "c":
            flat = [[z.real, z.imag] for z in flat]
        kind = "ndarray" if isinstance(value, numpy.ndarray) else "npscalar"
        return {"@": kind, "dtype": array.dtype.str, "shape": list(array.shape), "data": flat}
    return _handle(value)


_received: dict = {}  # the grader's robotlab objects, unpickled once each


class _Unpickler(pickle.Unpickler):
    def persistent_load(self, pid):
        kind, key = pid
        if kind == "handle":
            return _objects[key]
        if key not in _received:
            _received[key] = pickle.loads(base64.b64decode(key))
        return _received[key]


def _load(text):
    import io

    return _Unpickler(io.BytesIO(base64.b64decode(text))).load()


def _as_array(value):
    import numpy

    array = numpy.asarray(value)
    if array.dtype.kind not in SCALAR_KINDS:
        array = array.astype(complex if any(isinstance(v, complex) for v in array.flat)
                             else float)
    return array


OPS = {"getattr": lambda obj, name: getattr(obj, name),
       "call": lambda obj, args, kwargs: obj(*args, **kwargs),
       "getitem": operator.getitem, "contains": operator.contains,
       "len": len, "bool": bool, "float": float, "int": int, "complex": complex,
       "index": operator.index, "list": list, "repr": repr, "str": str, "format": format,
       "array": _as_array}
for _name in ("add", "sub", "mul", "truediv", "floordiv", "mod", "pow", "matmul", "neg",
              "pos", "abs", "eq", "ne", "lt", "le", "gt", "ge"):
    OPS[_name] = getattr(operator, _name)
for _name in ("add", "sub", "mul", "truediv", "floordiv", "mod", "pow", "matmul"):
    OPS["r" + _name] = (lambda op: lambda a, b: op(b, a))(getattr(operator, _name))


def answer(request):
    """The answer (JSON text) to one request (JSON text)."""
    try:
        message = json.loads(request)
        if message["op"] == "lookup":
            from IPython import get_ipython

            user = get_ipython().user_ns
            result = {"@": "dict", "items": [[name, encode(user[name])]
                                             for name in message["names"] if name in user]}
        else:
            args = _load(message["args"]) if "args" in message else ()
            result = encode(OPS[message["op"]](_objects[message["id"]], *args))
        reply = {"ok": result}
    except BaseException as error:  # every failure goes back to the grader as data
        bases = [c.__name__ for c in type(error).__mro__ if getattr(builtins, c.__name__,
                                                                     None) is c]
        reply = {"error": {"type": type(error).__name__, "bases": bases,
                           "message": str(error)[:2000]}}
    return json.dumps(reply)


def register(kernel):
    """Answer the grader's ``robotlab_grader_request`` messages on the shell channel."""
    def on_request(stream, ident, parent):
        reply = answer(parent["content"].get("request", ""))
        kernel.session.send(stream, "robotlab_grader_reply", {"reply": reply}, parent, ident)
    kernel.shell_handlers["robotlab_grader_request"] = on_request
