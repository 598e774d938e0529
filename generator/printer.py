"""A thin C++ printer for `template <typename Scalar>` code.

SymPy's CXX17 printer writes double literals (1.0/3.0), std::pow(x, 2) and M_PI; inside a Scalar
template those silently promote float code to double and cost a library call. This subclass casts
every literal to Scalar, expands small integer powers into products, maps symbols to accessors
and calls math functions unqualified, so that any Scalar type with its own sin/cos/sqrt works.
"""
from __future__ import annotations

import sympy as sp
from sympy.printing.cxx import CXX17CodePrinter


class ScalarPrinter(CXX17CodePrinter):
    # Math functions unqualified: common.h brings std's into backsub::gen, and argument-dependent
    # lookup finds those of other scalar types (Eigen's AutoDiffScalar, SIMD batches).
    _ns = ""

    def __init__(self, names: dict[sp.Symbol, str]):
        super().__init__()
        self._names = names

    def name_constants(self, symbols):
        """Precomputed constants k_i live in `k.c(i)`."""
        for s in symbols:
            self._names.setdefault(s, f"k.c({s.name[2:]})")

    def _print_Symbol(self, expr):
        return self._names.get(expr, expr.name)

    def _print_Integer(self, expr):
        return f"Scalar({int(expr)})"

    def _print_Rational(self, expr):
        return f"(Scalar({expr.p}) / Scalar({expr.q}))"

    def _print_Float(self, expr):
        raise ValueError(f"Float {expr} in a generated expression: keep models exact")

    def _print_Pow(self, expr):
        base, exp = expr.base, expr.exp
        b = self.parenthesize(base, sp.printing.precedence.PRECEDENCE["Mul"])
        if exp.is_Integer and 1 < abs(int(exp)) <= 4:
            product = "*".join([b] * abs(int(exp)))
            return f"({product})" if exp > 0 else f"(Scalar(1) / ({product}))"
        if exp == -1:
            return f"(Scalar(1) / {b})"
        if exp == sp.Rational(1, 2):
            return f"sqrt({self._print(base)})"
        if exp == -sp.Rational(1, 2):
            return f"(Scalar(1) / sqrt({self._print(base)}))"
        return f"pow({self._print(base)}, {self._print(exp)})"

    def _print_Mul(self, expr):
        # -1 * x prints as -x, not Scalar(-1)*x.
        coeff, rest = expr.as_coeff_Mul()
        if coeff == -1 and rest != 1:
            return "-" + self.parenthesize(rest, sp.printing.precedence.PRECEDENCE["Mul"])
        return super()._print_Mul(expr)
