"""Turning user input into exact sympy numbers, and simplifying kinematic expressions.

>>> exact_angle(90.0 * 3.141592653589793 / 180)
pi/2
>>> exact_length(0.4318)
2159/5000
"""

from __future__ import annotations

import math
import numbers

import sympy as sp
from sympy.simplify.fu import TR10i

from .validation import real_parameter


def deg(degrees) -> sp.Expr:
    """An angle given in degrees, as an exact multiple of pi.

    >>> deg(90)
    pi/2
    """
    return sp.pi * sp.nsimplify(degrees) / 180


def exact_length(value, what: str = "a DH length") -> sp.Expr:
    """A length as an exact sympy number (floats are read as the decimals they print as);
    anything but a finite real number or sympy expression is refused (:mod:`.validation`)."""
    checked = real_parameter(value, what)
    if isinstance(value, numbers.Real) and not isinstance(value, (numbers.Integral, sp.Basic)):
        return sp.Rational(repr(float(value)))
    return checked


def exact_angle(value, what: str = "a DH angle") -> sp.Expr:
    """An angle in radians as an exact sympy number; float whole degrees become multiples of pi."""
    real_parameter(value, what)
    if isinstance(value, numbers.Real) and not isinstance(value, (numbers.Integral, sp.Basic)):
        degrees = float(value) * 180 / math.pi
        if abs(degrees - round(degrees)) < 1e-9:
            return deg(round(degrees))
    return exact_length(value, what)


def simplify_kinematic(expr: sp.Expr) -> sp.Expr:
    """Simplify a sum of products of sines and cosines, as chains of link transforms produce.

    Folds c1*c2 - s1*s2 into cos(theta1 + theta2) (sympy's TR10i) after expanding; much
    faster than ``sympy.simplify`` on these expressions and with the same result for them.

    >>> t1, t2 = sp.symbols("theta1 theta2")
    >>> simplify_kinematic(sp.cos(t1) * sp.cos(t2) - sp.sin(t1) * sp.sin(t2))
    cos(theta1 + theta2)
    """
    return sp.factor_terms(TR10i(sp.expand(expr)))
