"""Hoisting of parameter-only subexpressions into constants computed once per effector.

Parameters do not change during a simulation, so products such as `mass * d`, sums of inertia
entries or `1 / (I_s2 + m d^2)` need not be evaluated at every derivative call. The pool replaces
each maximal parameter-only part of an expression (a whole subtree, or the parameter factors of a
product and the parameter terms of a sum) by a symbol `k_i`; `precompute()` evaluates them.
"""
from __future__ import annotations

import sympy as sp


class ConstantPool:
    def __init__(self, parameter_symbols: set):
        self._parameters = frozenset(parameter_symbols)
        self._symbols: dict = {}  # expression -> constant symbol, in order of discovery
        self._hoisted: dict = {}  # memo: expression -> hoisted expression
        self._constant_memo: dict = {}  # memo: expression -> parameter-only?

    def _is_constant(self, expr) -> bool:
        # Bottom-up with a memo: free_symbols recomputed per subtree would be quadratic.
        known = self._constant_memo.get(expr)
        if known is None:
            if expr.is_Symbol:
                known = expr in self._parameters
            elif expr.is_Atom:
                known = not expr.free_symbols
            else:
                known = all(self._is_constant(a) for a in expr.args)
            self._constant_memo[expr] = known
        return known

    def _constant(self, expr):
        if expr.is_Atom:
            return expr
        if expr not in self._symbols:
            self._symbols[expr] = sp.Symbol(f"k_{len(self._symbols)}")
        return self._symbols[expr]

    def hoist(self, expr):
        if expr not in self._hoisted:
            self._hoisted[expr] = self._hoist(expr)
        return self._hoisted[expr]

    def _hoist(self, expr):
        if expr.is_Atom:
            return expr
        if self._is_constant(expr):
            return self._constant(expr)
        if expr.is_Mul or expr.is_Add:
            constant = [a for a in expr.args if self._is_constant(a)]
            rest = [self.hoist(a) for a in expr.args if not self._is_constant(a)]
            if constant:
                rest.append(self._constant(expr.func(*constant)))
            return expr.func(*rest)
        return expr.func(*[self.hoist(a) for a in expr.args])

    @property
    def symbols(self) -> list:
        return list(self._symbols.values())

    def values(self) -> sp.Matrix:
        return sp.Matrix(list(self._symbols.keys())) if self._symbols else sp.zeros(0, 1)
