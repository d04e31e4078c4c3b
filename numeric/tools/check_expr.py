"""A SymPy expression tree turned into an mpmath evaluator, with no source text and no ``exec``.

``sqk check`` evaluates the closed forms of :mod:`sqk_symbolic` (the slit function
sp-cos-1 and its derivatives eq:supp-sp-dg, eq:supp-sp-ddg, the loop function eq:sp-comp,
the Moebius forms eq:sp-gei-para, eq:sp-para-loop, the printed formulas of SM Sec. II) at
many points and several precisions.  :func:`compile_expr` walks the expression tree once and
turns it into a straight-line program of Python closures:

* every *distinct* subexpression (SymPy expressions are hashable and structurally shared) gets
  one slot, so a subexpression repeated thousands of times in the tree of the composed loop
  function is computed once per call (the expression is a DAG; nested closures without this
  sharing would redo that work at every occurrence);
* each slot is filled by one closure ``op(ctx, regs)`` calling the functions of the mpmath
  context ``ctx`` given at call time (``ctx.sin``, ``ctx.sqrt``, ``ctx.fsum``, ...), so the
  same compiled form runs in any private context (:func:`numeric.input.precision.working`)
  and never touches the global ``mpmath.mp``.

Supported nodes: ``Add``, ``Mul``, ``Pow`` (integer, half-integer and general exponents),
``sin cos tan cot sec csc asin acos atan acot atan2 exp log sinh cosh tanh Abs sign``,
SymPy ``Integer``, ``Rational``, ``Float``, ``pi``, ``E`` and the symbols listed in ``args``.
Anything else (a free symbol not in ``args``, an unknown function, a relational) raises
``ValueError`` naming the node.  The input is a SymPy expression built by the package; no
string is ever parsed here.
"""
from __future__ import annotations

import sympy as sp

__all__ = ["compile_expr", "CompiledExpr", "SUPPORTED_FUNCTIONS"]

#: SymPy function class -> name of the mpmath context method computing it.
SUPPORTED_FUNCTIONS = {
    sp.sin: "sin", sp.cos: "cos", sp.tan: "tan", sp.cot: "cot", sp.sec: "sec", sp.csc: "csc",
    sp.asin: "asin", sp.acos: "acos", sp.atan: "atan", sp.acot: "acot",
    sp.exp: "exp", sp.log: "ln", sp.sinh: "sinh", sp.cosh: "cosh", sp.tanh: "tanh",
    sp.sign: "sign",
}


class CompiledExpr:
    """``f(ctx, *values)``: the compiled expression evaluated in the mpmath context ``ctx``.

    ``values`` are numbers of ``ctx`` (or Python ints/floats), one per symbol of ``args``,
    in that order.  The result is an ``mpf`` (or an ``mpc`` where a square root or an
    inverse cosine of the closed form leaves the reals by rounding; the caller decides).
    """

    def __init__(self, n_args, n_slots, ops, out, text):
        self._n_args = n_args
        self._n_slots = n_slots
        self._ops = ops
        self._out = out
        self._text = text

    @property
    def size(self):
        """Number of distinct subexpressions computed per call."""
        return len(self._ops)

    def __call__(self, ctx, *values):
        if len(values) != self._n_args:
            raise ValueError(f"values: expected {self._n_args} numbers (one per argument), "
                             f"got {len(values)}")
        regs = list(values) + [None] * (self._n_slots - self._n_args)
        for slot, op in self._ops:
            regs[slot] = op(ctx, regs)
        return regs[self._out]

    def __repr__(self):
        return f"CompiledExpr({self._text}, {self.size} operations)"


# ------------------------------------------------------------------------------------------
# One closure per node kind (the argument slots are bound when the node is compiled)
# ------------------------------------------------------------------------------------------

def _const_int(n):
    return lambda ctx, r: n


def _const_rational(p, q):
    return lambda ctx, r: ctx.mpf(p) / q


def _const_float(mpf_tuple):
    return lambda ctx, r: ctx.mpf(mpf_tuple)


def _const_attr(name):
    return lambda ctx, r: getattr(ctx, name)


def _add(slots):
    if len(slots) == 2:
        i, j = slots
        return lambda ctx, r: r[i] + r[j]
    return lambda ctx, r: ctx.fsum([r[i] for i in slots])


def _mul(slots):
    if len(slots) == 2:
        i, j = slots
        return lambda ctx, r: r[i] * r[j]
    first, rest = slots[0], slots[1:]

    def op(ctx, r):
        v = r[first]
        for i in rest:
            v = v * r[i]
        return v
    return op


def _pow_int(i, n):
    if n == -1:
        return lambda ctx, r: ctx.one / r[i]
    if n == 2:
        return lambda ctx, r: r[i] * r[i]
    if n < 0:
        return lambda ctx, r: ctx.one / (ctx.convert(r[i]) ** (-n))
    return lambda ctx, r: ctx.convert(r[i]) ** n


def _pow_half(i, p):
    """x**(p/2) for odd p: sqrt(x)**p (p = 1 and p = -1 directly)."""
    if p == 1:
        return lambda ctx, r: ctx.sqrt(r[i])
    if p == -1:
        return lambda ctx, r: ctx.one / ctx.sqrt(r[i])
    if p > 0:
        return lambda ctx, r: ctx.sqrt(r[i]) ** p
    return lambda ctx, r: ctx.one / ctx.sqrt(r[i]) ** (-p)


def _pow_general(i, j):
    return lambda ctx, r: ctx.power(r[i], r[j])


def _func1(name, i):
    return lambda ctx, r: getattr(ctx, name)(r[i])


def _abs(i):
    return lambda ctx, r: abs(r[i])


def _atan2(i, j):
    return lambda ctx, r: ctx.atan2(r[i], r[j])


# ------------------------------------------------------------------------------------------
# The compiler
# ------------------------------------------------------------------------------------------

def _children(e):
    """The subexpressions a node's value is computed from (before the node itself)."""
    if isinstance(e, sp.Pow) and (e.exp.is_Integer or (e.exp.is_Rational and e.exp.q == 2)):
        return (e.base,)
    if e.is_Atom:
        return ()
    return e.args


def _node_op(e, slot_of):
    """The closure computing node ``e`` from the slots of its children."""
    if e.is_Integer:
        return _const_int(int(e))
    if e.is_Rational:
        return _const_rational(int(e.p), int(e.q))
    if e.is_Float:
        return _const_float(e._mpf_)
    if e is sp.pi:
        return _const_attr("pi")
    if e is sp.E:
        return _const_attr("e")
    if isinstance(e, sp.Add):
        return _add(tuple(slot_of[a] for a in e.args))
    if isinstance(e, sp.Mul):
        return _mul(tuple(slot_of[a] for a in e.args))
    if isinstance(e, sp.Pow):
        base = slot_of[e.base]
        if e.exp.is_Integer:
            return _pow_int(base, int(e.exp))
        if e.exp.is_Rational and e.exp.q == 2:
            return _pow_half(base, int(e.exp.p))
        return _pow_general(base, slot_of[e.exp])
    if isinstance(e, sp.Abs):
        return _abs(slot_of[e.args[0]])
    if isinstance(e, sp.atan2):
        return _atan2(slot_of[e.args[0]], slot_of[e.args[1]])
    if isinstance(e, sp.Function) and e.func in SUPPORTED_FUNCTIONS and len(e.args) == 1:
        return _func1(SUPPORTED_FUNCTIONS[e.func], slot_of[e.args[0]])
    if isinstance(e, sp.Symbol):
        raise ValueError(f"expr: free symbol {e} is not one of args")
    raise ValueError(f"expr: cannot evaluate the node {type(e).__name__} ({e}) "
                     f"(supported: Add, Mul, Pow, numbers, pi, E, "
                     f"{', '.join(sorted(SUPPORTED_FUNCTIONS.values()))}, abs, atan2)")


def compile_expr(expr, args):
    """Compile a SymPy expression into ``f(ctx, *values)`` (a :class:`CompiledExpr`).

    ``expr``: a SymPy ``Expr``; ``args``: the distinct SymPy symbols the values bind, in
    order.  Every distinct subexpression is computed once per call, with the functions of
    the mpmath context ``ctx`` passed at call time.  Raises ``ValueError`` for an
    expression or argument list it cannot evaluate.
    """
    if not isinstance(expr, sp.Expr):
        raise ValueError(f"expr: expected a SymPy expression, got {type(expr).__name__}")
    args = tuple(args)
    if not all(isinstance(a, sp.Symbol) for a in args) or len(set(args)) != len(args):
        raise ValueError("args: expected distinct SymPy symbols")
    slot_of = {a: i for i, a in enumerate(args)}
    ops = []
    # iterative post-order walk over distinct nodes (no recursion limit on deep trees)
    stack = [(expr, False)]
    while stack:
        e, ready = stack.pop()
        if e in slot_of:
            continue
        kids = [k for k in _children(e) if k not in slot_of]
        if not ready and kids:
            stack.append((e, True))
            stack.extend((k, False) for k in reversed(kids))
            continue
        op = _node_op(e, slot_of)
        slot_of[e] = len(slot_of)
        ops.append((slot_of[e], op))
    text = f"{len(args)} args -> {type(expr).__name__}"
    return CompiledExpr(len(args), len(slot_of), tuple(ops), slot_of[expr], text)
