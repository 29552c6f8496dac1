"""The report's MATLAB code, transcribed line by line into numpy, errors included.

The notebooks run these beside robotlab's own results to show what the report's code really
produces; the tests compare them with the same listings run in GNU Octave
(``robotlab_tools/report/octave.py``) and use them as an independent reference where the report
is right.
Nothing in robotlab's own kinematics calls this module.

MATLAB's numbers are kept, not numpy's: a MATLAB value is real until an operation gives it a
nonzero imaginary part, and a complex result whose imaginary part is zero becomes real again.
numpy's complex arithmetic instead carries signed zeros (``(-2+0j)**2`` has imaginary part
``-0.0``) and takes the square root of ``-4-0j`` as ``-2j`` where MATLAB's ``sqrt(-4)`` is
``+2i``: run in plain complex numpy, the report's IK gives imaginary parts of the opposite sign
wherever y < 0. ``MatlabArray`` does each operation as MATLAB does it, sample by sample.

>>> ma_trans(np.pi / 2, 7, 0, 0).round(4).tolist()[1]
[0.0, 0.0, -1.0, -0.0]
>>> complex(sqrt(MatlabArray(-4.0)).values), complex(np.sqrt(complex(-4, -0.0)))
(2j, -2j)
"""

from __future__ import annotations

import numpy as np


def ma_trans(alfa, a, d, theta) -> np.ndarray:
    """``function [T]=ma_trans(alfa,a,d,theta)`` (section 2.3)."""
    cA, sA, cQ, sQ = np.cos(alfa), np.sin(alfa), np.cos(theta), np.sin(theta)  # noqa: N806
    return np.array([[cQ, -sQ, 0, a],
                     [sQ * cA, cQ * cA, -sA, -sA * d],
                     [sQ * sA, cQ * sA, cA, cA * d],
                     [0, 0, 0, 1]])


def joint_ladder(t: float) -> list[float]:
    """The joint program's if/elif ladder (section 2.3): [theta1, theta2, theta3, d4, theta5]."""
    pi = np.pi
    if t < 5:
        return [0, 0, 0, 1 * t, 0]
    if t < 10:
        return [0, pi / 10 * t - pi / 2, 0, 5, 0]
    if t < 15:
        return [0, pi / 2, 0, 5, -pi / 10 * t + pi]
    if t < 20:
        return [0, pi / 2, pi / 5 * t - 3 * pi, 5, -pi / 2]
    return [-pi / 10 * t + 2 * pi, pi / 2, pi, 5, -pi / 2]


def rectangle_ladder(t: float) -> list[float]:
    """The Cartesian rectangle of section 3.3 (Figure 5): [x, y]."""
    if t < 5:
        return [1, -2 * t + 5]
    if t < 10:
        return [t - 4, -5]
    if t < 15:
        return [6, 2 * t - 25]
    return [-t + 21, 5]


def matlab_fk_path(theta1, theta2, theta3, d4, theta5, L1=8, L2=8, L4=5, L5=4):  # noqa: N803
    """The FK loop of section 2.3 (Figure 3), sample by sample: ``Tpom = Tpom * T`` over the
    five rows of the DH table, ``P0 = Tpom * P5`` with ``P5 = [L5,0,0,1]'``; returns the
    report's ``xx(j) = P0(1)`` and ``zz(j) = P0(2)`` (which is Y0).

    >>> [round(float(v[0]), 12) for v in matlab_fk_path([0], [0], [0], [0], [0])]
    [7.0, 0.0]
    """
    P5 = np.array([L5, 0, 0, 1])  # noqa: N806
    xx, zz = [], []
    for j in range(len(d4)):
        alfa = [0, 0, 0, np.pi / 2, np.pi / 2]
        a = [0, L1, L2, 0, L4]
        d = [0, 0, 0, d4[j], 0]
        theta = [theta1[j], theta2[j], theta3[j], np.pi, theta5[j]]
        Tpom = np.eye(4)  # noqa: N806
        for i in range(5):
            Tpom = Tpom @ ma_trans(alfa[i], a[i], d[i], theta[i])  # noqa: N806
        P0 = Tpom @ P5  # noqa: N806
        xx.append(P0[0])
        zz.append(P0[1])
    return np.array(xx), np.array(zz)


def _complex(real, imag) -> np.ndarray:
    """Assemble real and imaginary parts without a complex multiplication (no 0 * inf)."""
    out = np.empty(np.broadcast(real, imag).shape, dtype=complex)
    out.real, out.imag = real, imag
    return out


class MatlabArray:
    """Samples of a MATLAB scalar computation, each real unless its imaginary part is nonzero.

    Arithmetic works as MATLAB's does on each sample: real with real stays real; a real times
    (or divided into) a complex number scales both parts; a zero imaginary part is dropped
    (so no signed zero ever reaches a branch cut).

    >>> x = MatlabArray([-2.0, 3.0])
    >>> (x**2).values.imag.tolist()   # numpy's (-2+0j)**2 has imaginary part -0.0
    [0.0, 0.0]
    """

    __array_priority__ = 1000  # numpy scalars on the left defer to our operators

    def __init__(self, values):
        z = np.array(getattr(values, "values", values), dtype=complex)
        z.imag[z.imag == 0] = 0.0  # MATLAB narrows: a zero imaginary part is no imaginary part
        self.values = z

    @property
    def is_real(self) -> np.ndarray:
        return self.values.imag == 0

    @staticmethod
    def lift(value) -> MatlabArray:
        return value if isinstance(value, MatlabArray) else MatlabArray(value)

    def __add__(self, other):
        return MatlabArray(self.values + self.lift(other).values)

    def __radd__(self, other):
        return self.lift(other) + self

    def __sub__(self, other):
        return MatlabArray(self.values - self.lift(other).values)

    def __rsub__(self, other):
        return self.lift(other) - self

    def __neg__(self):
        return MatlabArray(-self.values)

    def __mul__(self, other):
        a, b = self.values, self.lift(other).values
        with np.errstate(invalid="ignore", over="ignore"):
            scaled_a = _complex(a.real * b.real, a.imag * b.real)  # b real
            scaled_b = _complex(a.real * b.real, a.real * b.imag)  # a real
            product = np.where(b.imag == 0, scaled_a, np.where(a.imag == 0, scaled_b, a * b))
        return MatlabArray(product)

    def __rmul__(self, other):
        return self.lift(other) * self

    def __truediv__(self, other):
        a, b = self.values, self.lift(other).values
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            scaled = _complex(a.real / b.real, a.imag / b.real)
            quotient = np.where(b.imag == 0, scaled, a / np.where(b == 0, 1, b))
        return MatlabArray(quotient)

    def __rtruediv__(self, other):
        return self.lift(other) / self

    def __pow__(self, power: int):
        z = self.values
        with np.errstate(over="ignore", invalid="ignore"):
            return MatlabArray(np.where(self.is_real, z.real**power + 0j, z**power))


def _elementwise(real_function, complex_function):
    def apply(value: MatlabArray) -> MatlabArray:
        z = MatlabArray.lift(value).values
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            result = np.where(z.imag == 0, real_function(z.real), complex_function(z))
        return MatlabArray(result)
    return apply


def _real_sqrt(x: np.ndarray) -> np.ndarray:
    """MATLAB's sqrt of a real number: sqrt(-4) = 0 + 2i, always the positive imaginary root."""
    return np.where(x < 0, _complex(np.zeros_like(x), np.sqrt(np.abs(x))), np.sqrt(np.abs(x)))


sqrt = _elementwise(_real_sqrt, np.sqrt)
atan = _elementwise(np.arctan, np.arctan)
cos = _elementwise(np.cos, np.cos)
sin = _elementwise(np.sin, np.sin)


def matlab_ik(x, y, fi, L1=8.0, L2=8.0):  # noqa: N803
    """The report's th1, th2, th3 lines (section 3.3), as written, in MATLAB's arithmetic
    (the square root of a negative number is complex, and so is everything after it).
    Returns three complex arrays; samples MATLAB keeps real have imaginary part 0."""
    x, y, fi = MatlabArray(x), MatlabArray(y), MatlabArray(fi)
    th1 = 2*atan( ( y+sqrt( y**2-x**2- ( (x**2+y**2-L2**2+L1**2)/(2*L1) )**2 ) ) /
    ( x+( (x**2+y**2-L2**2+L1**2)/(2*L1) ) ) )
    th2 = 2*atan((cos(th1)+sqrt((cos(th1))**2-(sin(th1))**2-((y-
    sin(th1)*L2)/(L2))**2))/
    (sin(th1)+((y-sin(th1)*L1)/(L2))))
    th3 = 2*atan( (-cos(th1)*sin(th2)-sin(th1)*cos(th2)+sqrt((-cos(th1)*sin(th2)-
    sin(th1)*cos(th2))**2-(cos(th1)*cos(th2)-sin(th1)*sin(th2))**2-cos(fi)**2))/
    (cos(th1)*cos(th2)-sin(th2)*sin(th2)+cos(fi) ) )
    return th1.values, th2.values, th3.values


def matlab_round_trip(th1, th2, th3, L1=8.0, L2=8.0):  # noqa: N803
    """The report's check loop: ``P3 = [5 0 0 1]'``, ``P0 = T*P3``, ``xx = P0(1); yy = P0(3)``
    (MATLAB's arithmetic, as ``matlab_ik``). Returns xx (complex) and yy (real)."""
    c1, s1, c2, s2 = cos(th1), sin(th1), cos(th2), sin(th2)
    c3, s3 = cos(th3), sin(th3)
    T = [[(c1*c2-s1*s2)*c3+(-c1*s2-s1*c2)*s3, (c1*c2-s1*s2)*(-s3)+(-c1*s2-s1*c2)*c3, 0,  # noqa: N806
          (c1*c2-s1*s2)*L2+c1*L1],
         [(s1*c2+c1*s2)*c3+(-s1*s2+c1*c2)*s3, (s1*c2+c1*s2)*(-s3)+(-s1*s2+c1*c2)*c3, 0,
          (s1*c2+c1*s2)*L2+s1*L1],
         [0, 0, 1, 0],
         [0, 0, 0, 1]]
    P3 = [5, 0, 0, 1]  # noqa: N806
    P0 = [sum((MatlabArray.lift(entry) * p for entry, p in zip(row, P3, strict=True)),  # noqa: N806
              start=MatlabArray(0.0)) for row in T]
    xx, yy = (np.broadcast_to(P0[i].values, np.shape(th1)).copy() for i in (0, 2))
    return xx, yy.real
