"""The claim of every proof step as a SymPy expression, and its LaTeX (for :mod:`proofs.document`).

:data:`CLAIMS` maps a step id (``slit.cos1``, ...) to a SymPy relation (``sp.Eq``,
``sp.StrictGreaterThan``, ``sp.Implies``, ...) or to a tuple of relations read together (a
display of several lines).  The expressions are transcriptions of the claims of the lemma
scripts, written with the symbols of :mod:`sqk_symbolic.void` (scaled lengths A = a sqrt(K),
...; angles alpha ... delta of the void F2 X1 F1 X2), the printed formulas of
:data:`sqk_symbolic.void.PRINTED` (eq:supp-sp-cos-1 ... eq:kgbar), the printed t^f_i of
eq:supp-sp-tfi (:func:`sqk_symbolic.ellipse_tf.tf_trig`) and the planar ones of
eq:supp-pl-tfi (:func:`sqk_symbolic.planar.planar_tf_printed`).  They are for display: the
proofs themselves live in the lemma scripts and are not re-run here.

Nothing is built at import: :data:`CLAIMS` is a read-only mapping filled on first access by
:func:`claims` (cached); :func:`claim_errors` lists the steps whose expression could not be
built (none, normally).  :func:`claim_latex` returns ``sympy.latex`` of a step's claim, or, for a
step without an expression, its claim text escaped for LaTeX with ``from_sympy=False``.
No string is ever parsed into an expression.
"""
from __future__ import annotations

import functools
import unicodedata
from collections.abc import Mapping
from typing import NamedTuple

__all__ = ["CLAIMS", "ClaimLatex", "claims", "claim_errors", "claim_latex", "claim_latex_parts",
           "escape_latex", "transliterate", "UNICODE_LATEX"]

#: non-ASCII characters that may occur in claims and derivation lines: (LaTeX, ASCII).  The LaTeX
#: avoids the characters verbatim environments make active (' ` - < > , ~), so the same
#: declaration works in text, in math and inside Verbatim.
UNICODE_LATEX = {
    "\u0101": (r"\={a}", "abar"), "\u1e21": (r"\={g}", "gbar"), "\u0113": (r"\={e}", "ebar"),
    "\u012b": (r"\={\i}", "ibar"), "\u014d": (r"\={o}", "obar"), "\u016b": (r"\={u}", "ubar"),
    "\u00e4": (r"\"{a}", "ae"), "\u00f6": (r"\"{o}", "oe"), "\u00fc": (r"\"{u}", "ue"),
    "\u00e9": (r"\'{e}", "e"), "\u00e8": (r"\`{e}", "e"),
    "\u2032": (r"\ensuremath{^{\prime}}", "'"), "\u2033": (r"\ensuremath{^{\prime\prime}}", "''"),
    "\u2034": (r"\ensuremath{^{\prime\prime\prime}}", "'''"),
    "\u2265": (r"\ensuremath{\geq}", ">="), "\u2264": (r"\ensuremath{\leq}", "<="),
    "\u2260": (r"\ensuremath{\neq}", "!="), "\u2248": (r"\ensuremath{\approx}", "~"),
    "\u2261": (r"\ensuremath{\equiv}", "=="), "\u00b1": (r"\ensuremath{\pm}", "+-"),
    "\u2213": (r"\ensuremath{\mp}", "-+"), "\u00d7": (r"\ensuremath{\times}", "x"),
    "\u00b7": (r"\ensuremath{\cdot}", "."), "\u2218": (r"\ensuremath{\circ}", "o"),
    "\u2212": (r"\ensuremath{-}", "-"), "\u2013": (r"\textendash{}", "-"),
    "\u2014": (r"\textemdash{}", "--"),
    "\u2018": (r"\textquoteleft{}", "'"), "\u2019": (r"\textquoteright{}", "'"),
    "\u201c": (r"\textquotedblleft{}", '"'), "\u201d": (r"\textquotedblright{}", '"'),
    "\u2026": (r"\ldots{}", "..."), "\u2192": (r"\ensuremath{\rightarrow}", "->"),
    "\u2190": (r"\ensuremath{\leftarrow}", "<-"), "\u21d2": (r"\ensuremath{\Rightarrow}", "=>"),
    "\u21d4": (r"\ensuremath{\Leftrightarrow}", "<=>"), "\u2208": (r"\ensuremath{\in}", "in"),
    "\u221e": (r"\ensuremath{\infty}", "oo"), "\u221a": (r"\ensuremath{\surd}", "sqrt"),
    "\u2211": (r"\ensuremath{\sum}", "sum"), "\u220f": (r"\ensuremath{\prod}", "prod"),
    "\u2202": (r"\ensuremath{\partial}", "d"), "\u00b0": (r"\ensuremath{^\circ}", "deg"),
    "\u00b2": (r"\ensuremath{^2}", "^2"), "\u00b3": (r"\ensuremath{^3}", "^3"),
    "\u00bd": (r"\ensuremath{\tfrac12}", "1/2"), "\u00a0": (r"\nobreakspace{}", " "),
    "\u03b1": (r"\ensuremath{\alpha}", "alpha"), "\u03b2": (r"\ensuremath{\beta}", "beta"),
    "\u03b3": (r"\ensuremath{\gamma}", "gamma"), "\u03b4": (r"\ensuremath{\delta}", "delta"),
    "\u03b5": (r"\ensuremath{\varepsilon}", "eps"), "\u03b8": (r"\ensuremath{\theta}", "theta"),
    "\u03ba": (r"\ensuremath{\kappa}", "kappa"), "\u03bb": (r"\ensuremath{\lambda}", "lambda"),
    "\u03c0": (r"\ensuremath{\pi}", "pi"), "\u03c3": (r"\ensuremath{\sigma}", "sigma"),
    "\u03c6": (r"\ensuremath{\phi}", "phi"), "\u03c9": (r"\ensuremath{\omega}", "omega"),
    "\u0394": (r"\ensuremath{\Delta}", "Delta"), "\u03a3": (r"\ensuremath{\Sigma}", "Sigma"),
    "\u03a0": (r"\ensuremath{\Pi}", "Pi"), "\u03a6": (r"\ensuremath{\Phi}", "Phi"),
}

_LATEX_SPECIAL = {"\\": r"\textbackslash{}", "{": r"\{", "}": r"\}", "_": r"\_", "#": r"\#",
                  "%": r"\%", "&": r"\&", "$": r"\$", "^": r"\^{}", "~": r"\textasciitilde{}",
                  "<": r"\textless{}", ">": r"\textgreater{}", "|": r"\textbar{}"}


def _check_text(text, name):
    if not isinstance(text, str):
        raise ValueError(f"{name} must be a str, got {type(text).__name__}")


def transliterate(text, keep=()):
    """``text`` with every non-ASCII character that is not in ``keep`` replaced: by the ASCII
    spelling of :data:`UNICODE_LATEX`, else by its decomposition without accents, else by
    ``[U+XXXX]``.  (Characters are composed first, so ``g`` + combining macron is one ``gbar``.)"""
    _check_text(text, "text")
    out = []
    for ch in unicodedata.normalize("NFC", text):
        if ord(ch) < 128 or ch in keep:
            out.append(ch)
        elif ch in UNICODE_LATEX:
            out.append(UNICODE_LATEX[ch][1])
        else:
            base = "".join(c for c in unicodedata.normalize("NFKD", ch) if ord(c) < 128)
            out.append(base if base.strip() else f"[U+{ord(ch):04X}]")
    return "".join(out)


def escape_latex(text):
    """Plain text -> LaTeX text mode: the specials ``\\ { } _ # % & $ ^ ~ < > |`` escaped; the
    characters of :data:`UNICODE_LATEX` are kept (the document declares them for ``inputenc``),
    every other non-ASCII character transliterated (:func:`transliterate`)."""
    text = transliterate(text, keep=UNICODE_LATEX)
    return "".join(_LATEX_SPECIAL.get(ch, ch) for ch in text)


class ClaimLatex(NamedTuple):
    """What :func:`claim_latex` returns: LaTeX (math when ``from_sympy``, else text mode)."""

    latex: str
    from_sympy: bool


@functools.lru_cache(maxsize=None)
def _kit():
    """Display-only SymPy function classes (cross and dot products, arcs, primes, counts)."""
    import sympy as sp

    class Cross(sp.Function):
        nargs = 2

        def _latex(self, printer):
            a, b = (printer._print(t) for t in self.args)
            return rf"\left({a} \times {b}\right)"

    class Dot(sp.Function):
        nargs = 2

        def _latex(self, printer):
            a, b = (printer._print(t) for t in self.args)
            return rf"{a} \cdot {b}"

    class Arc(sp.Function):
        """|P Q|: the length of the arc (segment) from P to Q."""
        nargs = 2

        def _latex(self, printer):
            a, b = (printer._print(t) for t in self.args)
            return rf"\left|{a}{b}\right|"

    class Norm(sp.Function):
        nargs = 1

        def _latex(self, printer):
            return rf"\left|{printer._print(self.args[0])}\right|"

    class Card(sp.Function):
        nargs = 1

        def _latex(self, printer):
            return rf"\#{printer._print(self.args[0])}"

    class Applied(sp.Function):
        """Applied(name, n, *args): the n-th derivative of the function ``name`` at ``args``."""

        def _latex(self, printer):
            name, n, *args = self.args
            primes = "'" * int(n)
            inner = ", ".join(printer._print(a) for a in args)
            return rf"{printer._print(name)}{primes}\left({inner}\right)"

    return dict(Cross=Cross, Dot=Dot, Arc=Arc, Norm=Norm, Card=Card, Applied=Applied)


def _slit_claims(sp, k, c):
    from sqk_symbolic.void import PRINTED, A, B, C, D, alpha, beta, gamma, delta

    eq, gt = c["eq"], c["gt"]
    K, x, y = c["K"], c["x"], c["y"]
    ap = c["ap"]
    Sa, Sg = sp.Symbol("S_alpha"), sp.Symbol("S_gamma")
    Af, Bf = sp.Function("A")(alpha, K), sp.Function("B")(gamma, K)
    fn = sp.Function
    bp = sp.Derivative(fn("beta")(alpha), alpha)
    dga = sp.Derivative(fn("gamma")(alpha), alpha)
    ddb = sp.Derivative(fn("delta")(beta), beta)
    a, b, cc, d = sp.symbols("a b c d", positive=True)
    i = c["i"]
    Ai, Bi, Di = (sp.IndexedBase(n)[i] for n in ("A", "B", "D"))
    al_i, be_i, ga_i, de_i = (sp.IndexedBase(n)[i] for n in ("alpha", "beta", "gamma", "delta"))
    be_next = sp.IndexedBase("beta")[i + 1]
    ai, bi, ci, di = (sp.IndexedBase(n)[i] for n in ("a", "b", "c", "d"))
    kbar = sp.Symbol("kbar_g")
    E, arg1, arg2 = PRINTED["sp-cos-1-args"]
    dfi = PRINTED["eq:sp-dfi"].xreplace({sp.sin(D): sp.sin(Di), sp.sin(B): sp.sin(Bi),
                                         sp.sin(beta): sp.sin(be_i), sp.sin(delta): sp.sin(de_i),
                                         sp.sin(alpha): sp.sin(al_i), sp.sin(gamma): sp.sin(ga_i)})
    gt_ = sp.Function("gtilde")
    return {
        "slit.cos1": eq(*PRINTED["eq:supp-sp-cos-1"]),
        "slit.cos2": eq(*PRINTED["eq:supp-sp-cos-2"]),
        "slit.dgamma": eq(dga, PRINTED["eq:supp-sp-dAlpha-dGamma"]),
        "slit.ddelta": eq(ddb, PRINTED["eq:supp-sp-dBeta-dDelta"]),
        "slit.area": eq(sp.tan(K * Sa / 2), PRINTED["eq:supp-tanSalpha2"]),
        "slit.A": (eq(Af, 1 - sp.Derivative(K * fn("S_alpha")(alpha), alpha)),
                   eq(Af, PRINTED["eq:supp-sp-dS_alpha"])),
        "slit.B": (eq(Bf, 1 - sp.Derivative(K * fn("S_gamma")(gamma), gamma)),
                   eq(Bf, PRINTED["eq:supp-sp-dS_gamma"])),
        "slit.anglesum": eq(alpha + beta + gamma + delta, 2 * sp.pi + K * Sa + K * Sg),
        "slit.dbeta0": eq(bp + PRINTED["eq:supp-sp-dBeta-dDelta"] * bp + Af
                          + Bf * PRINTED["eq:supp-sp-dAlpha-dGamma"], 0),
        "slit.id2": eq((sp.sin(C) * sp.sin(D) * sp.sin(delta) + sp.sin(A) * sp.sin(B) * sp.sin(beta))
                       / (Bf * sp.sin(A) * sp.sin(D) * sp.sin(alpha)
                          + Af * sp.sin(B) * sp.sin(C) * sp.sin(gamma)), 1),
        "slit.dbeta": eq(bp, PRINTED["eq:supp-sp-dBeta-dAlpha"]),
        "slit.gbar": (eq(sp.cos(beta), ap("gbar", 0, sp.cos(alpha))),
                      eq(ap("gbar", 0, sp.cos(alpha)), sp.cos(sp.acos(arg1) + sp.acos(arg2))),
                      eq(sp.cos(E), sp.cos(A) * sp.cos(D) + sp.sin(A) * sp.sin(D) * sp.cos(alpha))),
        "slit.compact": sp.Implies(eq(a + b, cc + d), eq(ap("gbar", 0, 1), -1)),
        "slit.gbar_prime": (eq(ap("gbar", 1, x), PRINTED["eq:supp-sp-dg"]), eq(x, sp.cos(alpha))),
        "slit.gi": eq(ap("g_i", 0, sp.cos(be_next)), ap("gbar", 0, -sp.cos(be_next), ai, bi, ci, di, K)),
        "slit.dgi": (eq(ap("g_i", 1, y), -ap("gbar", 1, -y)), eq(ap("g_i", 1, y), dfi), gt(dfi, 0)),
        "slit.ddg": eq(ap("gbar", 2, x), kbar * PRINTED["eq:supp-sp-ddg-bracket"]),
        "slit.kgbar": (eq(kbar, PRINTED["eq:kgbar"]), gt(PRINTED["eq:kgbar"], 0)),
        "slit.ddgi": eq(ap("g_i", 2, y), ap("gbar", 2, -y)),
        "slit.planar": (eq(gt_(x), sp.Limit(fn("gbar")(x, K), K, 0)),
                        eq(ap("gtilde", 1, x), sp.Derivative(gt_(x), x)),
                        eq(ap("gtilde", 2, x), sp.Derivative(gt_(x), (x, 2)))),
    }


def _convexity_claims(sp, k, c):
    from sqk_symbolic.ellipse_coords import T
    from sqk_symbolic.ellipse_tf import tf_trig
    from sqk_symbolic.void import PRINTED, A, B, C, D, alpha, beta, gamma, delta

    eq, gt, lt, le = c["eq"], c["gt"], c["lt"], c["le"]
    K, x, y, i, j = c["K"], c["x"], c["y"], c["i"], c["j"]
    ap, Cr, Dt, Arc, Norm, Card = c["ap"], k["Cross"], k["Dot"], k["Arc"], k["Norm"], k["Card"]
    F, L, th1, th2 = T.F, T.L, T.th1, T.th2
    f, l = sp.symbols("f l", positive=True)
    F1, F2, X1, X2, Xj = sp.symbols("F_1 F_2 X_1 X_2 X_j")
    sig1, sig2, sigj = sp.symbols("sigma_1 sigma_2 sigma_j")
    thj = sp.Symbol("theta_j", real=True)
    kf1, kf2, kfj = sp.symbols("k^f_1 k^f_2 k^f_j", positive=True)
    s1, s2 = sp.sin(th1), sp.sin(th2)
    t1, t2, t3, t4 = sp.symbols("t^f_1 t^f_2 t^f_3 t^f_4")
    y1, y2 = sp.symbols("y_1 y_2", real=True)
    Af, Bf = sp.Function("A")(alpha, K), sp.Function("B")(gamma, K)
    cr = sp.Symbol("c_r")
    sinA, sinB, sinC, sinD = (sp.sin(v) for v in (A, B, C, D))
    prefac = (sp.sin(F)**2 - sp.sin(L)**2) / (s1 * s2)
    num = t1 * sp.cos(L)**2 + t2 * sp.sin(L)**2
    den = t3 * sp.cos(L)**2 + t4 * sp.sin(L)**2
    trig = tf_trig()
    sd = sp.sin(th1 - th2)
    roots = Card(sp.ConditionSet(x, eq(ap("g", 0, x), x), sp.Interval(-1, cr)))
    u = sp.IndexedBase("u")
    gpp = ap("g", 2, x)
    comp = sp.Sum(ap("g_i", 2, u[i]) * sp.Product(ap("g_j", 1, u[j]), (j, i + 1, 4))**2
                  * sp.Product(ap("g_j", 1, u[j]), (j, 1, i - 1)), (i, 1, 4))
    g4 = ap("g_1", 0, ap("g_2", 0, ap("g_3", 0, ap("g_4", 0, x))))
    a, b, cc, d = sp.symbols("a b c d", positive=True)
    sss = {
        "alpha": (sinA * sinD * sp.sin(alpha), (F2, X1, X2)),
        "beta": (sinA * sinB * sp.sin(beta), (X1, F1, F2)),
        "gamma": (sinB * sinC * sp.sin(gamma), (F1, X2, X1)),
        "delta": (sinC * sinD * sp.sin(delta), (X2, F2, F1)),
    }
    cos_of = {"alpha": sinA * sinD * sp.cos(alpha), "beta": sinA * sinB * sp.cos(beta),
              "gamma": sinB * sinC * sp.cos(gamma), "delta": sinC * sinD * sp.cos(delta)}
    id2_rhs = (y1 - y2) * sp.sqrt(K) * sp.sin(2 * f * sp.sqrt(K))
    return {
        "convexity.scaling": (eq(F, f * sp.sqrt(K)), eq(L, l * sp.sqrt(K)),
                              eq(Norm(sp.sqrt(K) * Xj), 1)),
        "convexity.ellipse": (eq(Norm(Xj), 1 / sp.sqrt(K)),
                              eq(sp.sin(sigj), sp.sin(F) * sp.cos(thj)),
                              eq(sp.cos(sigj), sp.cos(F) * kfj),
                              eq(kfj, sp.sqrt(sp.cos(thj)**2 + sp.sin(thj)**2 / sp.cos(F)**2)),
                              eq(sp.sqrt(K) * Arc(F2, Xj), L - sigj), eq(sp.sqrt(K) * Arc(F1, Xj), L + sigj),
                              eq(A, L - sig1), eq(B, L + sig1), eq(C, L + sig2), eq(D, L - sig2),
                              eq(A + B, 2 * L), eq(C + D, 2 * L)),
        "convexity.domain": (lt(0, F), lt(F, L), lt(L, sp.pi / 2),
                             sp.Contains(th1, sp.Interval.open(0, sp.pi), evaluate=False),
                             sp.Contains(th2, sp.Interval.open(-sp.pi, 0), evaluate=False),
                             gt(sp.tan(F) * sp.cos(L) * (kf2 * s1 - kf1 * s2),
                                sp.sin(L) * sp.Abs(sd))),
        "convexity.sss": tuple(eq(v, K**sp.Rational(5, 2) * Dt(Cr(Cr(p, q), Cr(p, r)), p))
                               for v, (p, q, r) in sss.values()),
        "convexity.ssc": tuple(eq(cos_of[n], K**2 * Dt(Cr(p, q), Cr(p, r)))
                               for n, (_v, (p, q, r)) in sss.items()),
        "convexity.id2": (eq(sinC * sinD * sp.sin(delta) + sinA * sinB * sp.sin(beta), id2_rhs),
                          eq(Bf * sinA * sinD * sp.sin(alpha) + Af * sinB * sinC * sp.sin(gamma), id2_rhs),
                          gt(id2_rhs, 0)),
        "convexity.ddgp": (eq(PRINTED["eq:supp-sp-ddg-bracket"], prefac * num / den),
                           *(eq(t, e) for t, e in zip((t1, t2, t3, t4), trig))),
        "convexity.prefactor": gt(prefac, 0),
        "convexity.denominator": (eq(den, sinA * sinB * sinC * sinD * sp.cos(F)**2 * sp.sin(alpha)
                                     * sp.sin(gamma) / (sp.sin(L)**2 - sp.sin(F)**2)), gt(den, 0)),
        "convexity.t2": (eq(t2, sp.cos(F)**2 * (2 * s1**2 * s2**2 + (s1 + s2)**2
                                                 + 2 * (sp.cos(th1) * sp.cos(th2) - 1) * s1 * s2) * sd**2),
                         gt(t2, 0)),
        "convexity.endpoint": (eq(num.subs(L, F), 4 * sp.sin(F)**2 * s1**2 * s2**2
                                  * (sp.cos(F)**2 * sd**2 + sp.sin(F)**2 * (kf2 * s1 - kf1 * s2)**2)),
                               gt(num.subs(L, F), 0)),
        "convexity.interpolation": sp.Implies(sp.And(lt(F, L), lt(L, sp.pi / 2)), gt(num, 0)),
        "convexity.gbar": sp.Implies(sp.And(eq(a + b, cc + d), lt((a + b) * sp.sqrt(K), sp.pi)),
                                     gt(ap("gbar", 2, x), 0)),
        "convexity.gi": (eq(ap("g_i", 2, y), ap("gbar", 2, -y)), gt(ap("g_i", 2, y), 0),
                         eq(ap("g_i", 1, y), -ap("gbar", 1, -y)), gt(ap("g_i", 1, y), 0)),
        "convexity.composition": (eq(ap("g", 0, x), g4), eq(gpp, comp), gt(gpp, 0)),
        "convexity.roots": le(roots, 2),
        "convexity.spherical": (gt(ap("g_i", 2, y), 0),
                                sp.Implies(sp.Contains(x, sp.Interval(-1, cr), evaluate=False), gt(gpp, 0)),
                                le(roots, 2)),
    }


def _mobius_claims(sp, k, c):
    from sqk_symbolic.void import A, B, C, D, alpha, beta, gamma, delta, cA, sA, cB, sB

    eq, lt, ne = c["eq"], c["lt"], c["ne"]
    K, x, i, ap = c["K"], c["x"], c["i"], c["ap"]
    Dt, Norm = k["Dot"], k["Norm"]
    F1, F2, X1, X2, m = sp.symbols("F_1 F_2 X_1 X_2 m")
    al_i, be_i = sp.IndexedBase("alpha")[i], sp.IndexedBase("beta")[i]
    Sai = sp.IndexedBase("S_alpha")[i]
    Ai, Bi = sp.IndexedBase("A")[i], sp.IndexedBase("B")[i]
    ai, bi, ci, di = (sp.IndexedBase(n)[i] for n in ("a", "b", "c", "d"))
    Pi, Qi, Pj, Qj = sp.symbols("P_i Q_i P_j Q_j", positive=True)
    P, Q = sp.symbols("P Q", positive=True)

    def moeb(p, q, v):
        return ((p + q) * v + (p - q)) / ((p + q) + (p - q) * v)

    gei = (x * (1 + cA * cB) - sA * sB) / ((1 + cA * cB) - x * sA * sB)
    j = sp.Symbol("j", integer=True, positive=True)
    aj, bj = sp.IndexedBase("a")[j], sp.IndexedBase("b")[j]
    return {
        "mobius.symmetric": sp.Implies(sp.And(eq(C, A), eq(D, B)),
                                       sp.And(eq(alpha, gamma), eq(beta, delta))),
        "mobius.convex": (eq(m, (X1 + X2) / Norm(X1 + X2)), eq(F1, 2 * Dt(F2, m) * m - F2)),
        "mobius.cosbeta": eq(sp.cos(be_i), -sp.sin(K * Sai) * sp.sin(al_i)
                             - sp.cos(K * Sai) * sp.cos(al_i)),
        "mobius.gei": (eq(ap("g^e_i", 0, x), gei), eq(x, sp.cos(sp.IndexedBase("beta")[i + 1])),
                       eq(x, -sp.cos(al_i))),
        "mobius.gei_para": (eq(ap("g^e_i", 0, x), moeb(Pi, Qi, x)),
                            eq(Pi, sp.cos((Ai + Bi) / 2)**2), eq(Qi, sp.cos((Ai - Bi) / 2)**2)),
        "mobius.compose": eq(ap("g^e_i", 0, ap("g^e_j", 0, x)), moeb(Pi * Pj, Qi * Qj, x)),
        "mobius.roots": (eq(ap("g^e", 0, x) - x, (Q - P) * (x - 1) * (x + 1) / ((P + Q) + (P - Q) * x)),
                         sp.Implies(ne(P, Q), sp.Or(eq(x, -1), eq(x, 1))),
                         sp.Implies(eq(P, Q), eq(ap("g^e", 0, x), x)),
                         sp.Implies(c["gt"](K, 0), lt(P, Q)),
                         sp.Implies(eq(K, 0), sp.And(eq(P, 1), eq(Q, 1)))),
        "mobius.converse": sp.Implies(sp.And(eq(ap("g", 0, -1), -1), eq(ap("g", 0, 1), 1)),
                                      sp.And(eq(ai, ci), eq(bi, di))),
        "mobius.loop": (eq(ap("g^e", 0, x), ap("g^e_1", 0, ap("g^e_2", 0, ap("g^e_3", 0, ap("g^e_4", 0, x))))),
                        eq(ap("g^e", 0, x), moeb(P, Q, x)),
                        eq(P, sp.Product(sp.cos((aj + bj) * sp.sqrt(K) / 2)**2, (j, 1, 4))),
                        eq(Q, sp.Product(sp.cos((aj - bj) * sp.sqrt(K) / 2)**2, (j, 1, 4)))),
    }


def _planar_claims(sp, k, c):
    from sqk_symbolic.ellipse_coords import T
    from sqk_symbolic.planar import P as PL, planar_tf_printed
    from sqk_symbolic.void import alpha, beta, gamma, delta

    eq, gt, lt, le, ne = c["eq"], c["gt"], c["lt"], c["le"], c["ne"]
    K, x, ap, Card = c["K"], c["x"], c["ap"], k["Card"]
    th1, th2 = T.th1, T.th2
    f, l = PL.f, PL.l
    a, b, cc, d = sp.symbols("a b c d", positive=True)
    eps = sp.Symbol("epsilon", positive=True)
    al_eps = sp.Symbol("alpha_epsilon", positive=True)
    O = sp.Function("O")
    thj = sp.Symbol("theta_j", real=True)
    F1, F2, Xj = sp.symbols("F_1 F_2 X_j")
    trig = {PL.s1: sp.sin(th1), PL.c1: sp.cos(th1), PL.s2: sp.sin(th2), PL.c2: sp.cos(th2)}
    printed = [e.xreplace(trig) for e in planar_tf_printed()]
    tt = sp.symbols("ttilde^f_1 ttilde^f_2 ttilde^f_3 ttilde^f_4")
    Nn, Dd = tt[0] + tt[1] * l**2, tt[2] + tt[3] * l**2
    kt = sp.Symbol("ktilde_g")
    ktv = d * sp.sin(beta) * sp.sin(delta) / (b**2 * cc * sp.sin(alpha)**2 * sp.sin(gamma)**2)
    gpp = ap("gtilde", 2, x)
    pre = (f**2 - l**2) / (sp.sin(th1) * sp.sin(th2))
    sd = sp.sin(th1 - th2)
    Nsym, Dsym = sp.symbols("N D")
    cr = sp.Symbol("c_r")
    roots = Card(sp.ConditionSet(x, eq(ap("g", 0, x), x), sp.Interval(-1, cr)))
    dg = -d * sp.sin(beta) * sp.sin(delta) / (b * sp.sin(alpha) * sp.sin(gamma))
    return {
        "planar.ellipse": (eq(F1, sp.Tuple(-f, 0)), eq(F2, sp.Tuple(f, 0)),
                           eq(Xj, sp.Tuple(l * sp.cos(thj), sp.sqrt(l**2 - f**2) * sp.sin(thj))),
                           eq(k["Arc"](F2, Xj), l - f * sp.cos(thj)), eq(k["Arc"](F1, Xj), l + f * sp.cos(thj)),
                           eq(a, l - f * sp.cos(th1)), eq(b, l + f * sp.cos(th1)),
                           eq(cc, l + f * sp.cos(th2)), eq(d, l - f * sp.cos(th2))),
        # alpha_epsilon: the angle of the sphere slit with lengths eps a, ...; alpha: the planar one
        "planar.angles": (eq(sp.sin(eps * a) * sp.sin(eps * d) * sp.sin(al_eps),
                             eps**2 * a * d * sp.sin(alpha) + O(eps**3)),
                          eq(sp.sin(eps * a) * sp.sin(eps * d) * sp.cos(al_eps),
                             eps**2 * a * d * sp.cos(alpha) + O(eps**3)),
                          eq(sp.Limit(al_eps, eps, 0), alpha)),
        "planar.dg": (eq(ap("gtilde", 1, sp.cos(alpha)), dg), lt(dg, 0)),
        "planar.tfi": (eq(Nsym, eps**2 * Nn + O(eps**3)), eq(Dsym, eps**2 * Dd + O(eps**3)),
                       *(eq(t, e) for t, e in zip(tt, printed))),
        "planar.ddgp": (eq(gpp, sp.Limit(ap("gbar", 2, x), K, 0)), eq(gpp, kt * pre * Nn / Dd),
                        eq(kt, ktv)),
        "planar.parallelogram_iff": (sp.Equivalent(eq(th1 - th2, sp.pi), eq(a, cc)),
                                     sp.Implies(eq(a, cc), eq(b, d))),
        "planar.numerator": (ne(th1 - th2, sp.pi), gt(tt[1], 0), gt(Nn, tt[0] + tt[1] * f**2),
                             eq(tt[0] + tt[1] * f**2,
                                4 * f**2 * sp.sin(th1)**2 * sd**2 * sp.sin(th2)**2),
                             gt(4 * f**2 * sp.sin(th1)**2 * sd**2 * sp.sin(th2)**2, 0)),
        "planar.denominator": (eq(Dd, a * b * cc * d * sp.sin(alpha) * sp.sin(gamma) / (l**2 - f**2)),
                               gt(Dd, 0)),
        "planar.positive": sp.Implies(sp.And(eq(a + b, cc + d), ne(th1 - th2, sp.pi)), gt(gpp, 0)),
        "planar.parallelogram": (eq(th1 - th2, sp.pi), eq(tt[0], 0), eq(tt[1], 0), eq(tt[3], 0),
                                 eq(tt[2], 4 * f**2 * sp.sin(th1)**2), eq(gpp, 0),
                                 eq(ap("g^e", 0, x), x)),
        "convexity.planar": (gt(ap("g", 2, x), 0), le(roots, 2), eq(ap("g", 0, x), x)),
    }


def _spring_claims(sp, k, c):
    eq = c["eq"]
    K, i, ap = c["K"], c["i"], c["ap"]
    t = sp.sqrt(K)
    O = sp.Function("O")
    a1, b1, c1, d1, q1 = sp.symbols("a_1 b_1 c_1 d_1 q_1", positive=True)
    be1, ah1, chat1 = sp.symbols("beta_1 alphahat_1 chat_1", positive=True)
    bL = sp.Symbol("beta_1^L")
    L, kS, ES, DS = sp.symbols("L k_S E_S Delta_S", positive=True)
    ai, bi = sp.IndexedBase("a")[i], sp.IndexedBase("b")[i]
    sab = sp.Sum(ai * bi, (i, 1, 4))
    ge = ap("g^e", 0, sp.cos(be1))
    inner = (sp.sin(b1 * t) * sp.sin(d1 * t) * (sp.sin(ah1) * sp.sin(be1)
                                                - sp.cos(ah1) * sp.cos(be1) * sp.cos(a1 * t))
             + sp.sin(a1 * t) * sp.sin(b1 * t) * sp.cos(d1 * t) * sp.cos(be1)
             + sp.cos(b1 * t) * (sp.cos(ah1) * sp.sin(a1 * t) * sp.sin(d1 * t)
                                 + sp.cos(a1 * t) * sp.cos(d1 * t)))
    es = sp.Rational(1, 8) * sab**2 * K**2 * sp.sin(be1)**4 + O(L**6 * K**3)
    es_ge = sp.Rational(1, 2) * (ge - sp.cos(be1))**2 + O(L**6 * K**3)
    half = sp.Rational(1, 2) * sab * K * sp.sin(be1)**2
    return {
        "spring.alpha_hat": eq(sp.cos(ah1), -ap("g_2", 0, ap("g_3", 0, ap("g_4", 0, sp.cos(be1))))),
        "spring.delta": eq(DS, sp.Abs(c1 - chat1)),
        "spring.betaL": (eq(sp.cos(q1 * t), sp.cos(a1 * t) * sp.cos(d1 * t)
                            + sp.sin(a1 * t) * sp.sin(d1 * t) * sp.cos(ah1)),
                         eq(sp.sin(bL), sp.sin(ah1) * sp.sin(d1 * t) / sp.sin(q1 * t)),
                         eq(sp.cos(bL), (sp.cos(d1 * t) - sp.cos(a1 * t) * sp.cos(q1 * t))
                            / (sp.sin(a1 * t) * sp.sin(q1 * t)))),
        "spring.c1hat": eq(chat1, sp.acos(inner) / t),
        "spring.hatc1b1": eq(chat1 / b1, c1 / b1 - half + O(L**4 * K**2)),
        "spring.gcosbeta1": eq(ge, sp.cos(be1) - half + O(L**4 * K**2)),
        "spring.es": eq(ES / (kS * b1**2), es),
        "spring.supl58": (eq(DS / b1, sp.Abs(ge - sp.cos(be1)) + O(L**4 * K**2)),
                          eq(ES / (kS * b1**2), es_ge)),
        "spring.taylor": (eq(ES / (kS * b1**2), es), eq(ES / (kS * b1**2), es_ge)),
        "spring.energy": eq(ES, kS / 2 * (c1 - chat1)**2),
        "spring.zeros": sp.Equivalent(eq(ES, 0), eq(ap("g", 0, sp.cos(be1)), sp.cos(be1))),
    }


def _area_claims(sp, k, c):
    eq, lt, le = c["eq"], c["lt"], c["le"]
    s, h, r = sp.symbols("s h r", positive=True)
    th, th0, ph0 = sp.symbols("theta theta_0 phi_0", positive=True)
    Ssq, Sdome = sp.symbols("S_squa S_dome", positive=True)
    LB, RB, RU, LU = sp.symbols("LB RB RU LU")
    tri = sp.Function("S_Delta")
    formula = 4 * sp.atan(sp.sin(s / 2)**2 * sp.sqrt(sp.sec(s)))
    return {
        "area.corners": (eq(th0, s / 2), eq(sp.sin(ph0), sp.tan(s / 2)), eq(ph0, sp.asin(sp.tan(s / 2))),
                         le(s, sp.pi / 2)),
        "area.angle": eq(sp.cos(th), -sp.tan(s / 2)**2),
        "area.girard": eq(sp.tan(Ssq / 4), sp.sin(s / 2)**2 * sp.sqrt(sp.sec(s))),
        "area.numeric": eq(formula, tri(LB, RB, RU) + tri(LB, RU, LU)),
        "area.dome": (eq(Sdome, 2 * sp.pi * r * h), eq(s, sp.Rational(93, 200) * sp.pi),
                      eq(h, sp.Rational(6, 5)), eq(r, 1),
                      lt(sp.Abs(Sdome / Ssq - 2), sp.Rational(1, 20))),
    }


def _hyperbolic_claims(sp, k, c):
    from sqk_symbolic import hyperbolic as H

    eq, lt, gt, le, x, ch, sh, R, P = (c["eq"], c["lt"], c["gt"], c["le"], c["x"], sp.cosh, sp.sinh,
                                       sp.Rational, H.printed_h())
    K, (a, b, cc, d), g = sp.Symbol("K", real=True), sp.symbols("a b c d", positive=True), sp.Function("gbar")
    ddg, al, be, ga, A, B = (sp.Derivative(g(x, K), x, 2), *sp.symbols("alpha beta gamma A B", positive=True))
    lam, g1, d2, ab = (a + b) * sp.sqrt(-K), sp.Derivative(g(x), x), sp.Derivative(g(x), x, 2), a + b
    j, (Pm, Qm), ge = c["j"], sp.symbols("P Q", positive=True), c["ap"]("g^e", 0, x)
    aj, bj = sp.IndexedBase("a")[j], sp.IndexedBase("b")[j]
    return {
        "hyperbolic.continuity": (eq(sp.Limit(g(x, K), K, 0, "-"), g(x, 0)),
                                  eq(sp.Limit(g(x, K), K, 0, "+"), g(x, 0))),
        "hyperbolic.witness_void": (eq(a, R(1, 2)), eq(b, R(3, 5)), eq(cc, R(7, 10)),
                                    eq(d, R(2, 5)), eq(K, -1), eq(a + b, cc + d)),
        "hyperbolic.not_convex": (lt(sp.Subs(ddg, (x, K), (R(1, 5), -1)), 0),
                                  gt(sp.Subs(ddg, (x, K), (R(1, 5), R(-1, 10))), 0)),
        "hyperbolic.share": lt(sp.Subs(ddg, K, -1), 0),
        "hyperbolic.laws": (eq(ch(cc), ch(a) * ch(b) - sh(a) * sh(b) * sp.cos(ga)),
                            eq(sp.sin(al) / sh(a), sp.sin(be) / sh(b)),
                            eq(sp.cos(ga), -sp.cos(al) * sp.cos(be) + sp.sin(al) * sp.sin(be) * ch(cc))),
        "hyperbolic.chain": (eq(g1, P["eq:supp-sp-dg"]), eq(d2, P["eq:kgbar"] * P["eq:supp-sp-ddg-bracket"])),
        "hyperbolic.substitution": (eq(A, sp.I * H.Ah), eq(sp.sin(A), sp.I * sh(H.Ah)), eq(sp.cos(A), ch(H.Ah))),
        "hyperbolic.reference": eq(sp.Function("gbar_closed")(x, K), sp.Function("gbar_hyperboloid")(x, K)),
        "hyperbolic.mobius": (eq(g(x), H.mobius_printed(x, ch(A), sh(A), ch(B), sh(B))), lt(d2, 0)),
        "hyperbolic.mobius_loop": (
            eq(ge, ((Pm + Qm) * x + Pm - Qm) / ((Pm + Qm) + (Pm - Qm) * x)), gt(Pm, Qm),
            *(eq(v, sp.Product(ch((aj + s * bj) * sp.sqrt(-K) / 2)**2, (j, 1, 4)))
              for v, s in ((Pm, 1), (Qm, -1))),
            sp.Implies(eq(ge, x), sp.Or(eq(x, -1), eq(x, 1))),
            eq(sp.Subs(sp.Derivative(ge, x), x, -1), Pm / Qm)),
        "hyperbolic.sufficient": sp.Implies(sp.And(lt(lam, 1), le(lam * ab, sp.Abs(a - cc)), eq(ab, cc + d)),
                                            gt(d2, 0)),
        "hyperbolic.sufficient_box": sp.Implies(sp.And(eq(5 * a, ab), eq(5 * cc, 3 * ab), eq(ab, cc + d),
                                                       le(lam, R(2, 5)), le(sp.Abs(x), R(1, 2))), gt(d2, 0)),
        **{s: eq(sp.Function("n_states")(sp.Symbol("P_star")), 3)
           for s in ("hyperbolic.three_states", "hyperbolic.three_states_pattern")},
        "hyperbolic.state_count": eq(sp.Function("max_states_found")(K), 3),
    }


_GROUPS = (_slit_claims, _convexity_claims, _mobius_claims, _planar_claims, _spring_claims,
           _area_claims, _hyperbolic_claims)


@functools.lru_cache(maxsize=None)
def _built():
    import sympy as sp

    k = _kit()
    i = sp.Symbol("i", integer=True, positive=True)
    j = sp.Symbol("j", integer=True, positive=True)
    c = dict(
        eq=lambda a, b: sp.Eq(a, b, evaluate=False),
        ne=lambda a, b: sp.Ne(a, b, evaluate=False),
        gt=lambda a, b: sp.StrictGreaterThan(a, b, evaluate=False),
        lt=lambda a, b: sp.StrictLessThan(a, b, evaluate=False),
        le=lambda a, b: sp.LessThan(a, b, evaluate=False),
        ap=lambda name, n, *args: k["Applied"](sp.Symbol(name), sp.Integer(n), *args),
        K=sp.Symbol("K", positive=True), x=sp.Symbol("x", real=True), y=sp.Symbol("y", real=True),
        i=i, j=j,
    )
    out, errors = {}, {}
    for group in _GROUPS:
        try:
            out.update(group(sp, k, c))
        except Exception as exc:  # one broken group must not hide the others' claims
            errors[group.__name__.strip("_")] = f"{type(exc).__name__}: {exc}"
    return out, errors


def claims():
    """The dict step id -> SymPy relation (or tuple of relations); built once, on first call."""
    return dict(_built()[0])


def claim_errors():
    """Groups of claims that could not be built: {group: error message} (empty normally)."""
    return dict(_built()[1])


class _LazyClaims(Mapping):
    """Read-only view of :func:`claims`, built on first access."""

    def __getitem__(self, key):
        return _built()[0][key]

    def __iter__(self):
        return iter(_built()[0])

    def __len__(self):
        return len(_built()[0])

    def __repr__(self):
        return f"<proofs.claims.CLAIMS: {len(self)} step claims>"


#: step id -> SymPy relation or tuple of relations (see the module docstring)
CLAIMS = _LazyClaims()


@functools.lru_cache(maxsize=None)
def _latex_of(step_id):
    import sympy as sp

    value = _built()[0][step_id]
    parts = value if isinstance(value, tuple) else (value,)
    return [sp.latex(p) for p in parts]


def claim_latex(step_id, fallback_text, *, joiner=r",\quad "):
    """LaTeX of the claim of ``step_id``.

    With an expression in :data:`CLAIMS`: ``ClaimLatex(math, True)``, ``math`` made by
    ``sympy.latex`` (the relations of a tuple joined by ``joiner``; math mode content, without
    delimiters).  Otherwise ``ClaimLatex(escape_latex(fallback_text), False)`` (text mode).
    """
    _check_text(step_id, "step_id")
    _check_text(fallback_text, "fallback_text")
    _check_text(joiner, "joiner")
    if step_id in _built()[0]:
        return ClaimLatex(joiner.join(_latex_of(step_id)), True)
    return ClaimLatex(escape_latex(fallback_text), False)


def claim_latex_parts(step_id):
    """The LaTeX of each relation of the claim of ``step_id`` (a list), or None without one."""
    _check_text(step_id, "step_id")
    if step_id in _built()[0]:
        return list(_latex_of(step_id))
    return None

