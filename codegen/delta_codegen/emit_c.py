"""emit_c.py -- ANSI C (C99, math.h only, no allocation) from SymPy expressions, with common
subexpression elimination. Same input, same bytes: temporaries are numbered in the order
sympy.cse returns them (run under PYTHONHASHSEED=0), numbers printed with repr()."""
from dataclasses import dataclass, field

import sympy as sp
from sympy.printing.c import C99CodePrinter
from sympy.printing.precedence import precedence

from .params import c_name


class _Printer(C99CodePrinter):
    """C99 printer: parameters as P->name, arrays as name[k], integer powers as products,
    constant irrational numbers as double literals."""

    def __init__(self, names):
        super().__init__()
        self._names = names

    def _print_Symbol(self, expr):
        if expr in self._names:
            return self._names[expr]
        param = c_name(expr)
        return param if param is not None else expr.name

    def _print_copysign(self, expr):
        return "copysign(%s, %s)" % (self._print(expr.args[0]), self._print(expr.args[1]))

    def _print_Float(self, expr):
        return repr(float(expr))

    def _print_Rational(self, expr):
        return "%d.0/%d.0" % (expr.p, expr.q)

    def _print_Mul(self, expr):
        # An irrational constant factor (sqrt(3)/2, ...) becomes one literal.
        num = [a for a in expr.args if a.is_number]
        if not num or all(a.is_Rational for a in num):
            return super()._print_Mul(expr)
        rest = sp.Mul(*[a for a in expr.args if not a.is_number])
        lit = repr(float(sp.Mul(*num)))
        if rest == 1:
            return lit
        return "%s*%s" % (lit, self.parenthesize(rest, precedence(expr)))

    def _print_Pow(self, expr):
        base, e = expr.base, expr.exp
        if base.is_number and not base.free_symbols:
            return repr(float(expr))
        b = self.parenthesize(base, 100)
        if e.is_Integer and 1 < abs(int(e)) <= 8:
            prod = "*".join([b] * abs(int(e)))
            return "(%s)" % prod if e > 0 else "(1.0/(%s))" % prod
        if e == -1:
            return "(1.0/%s)" % b
        if e.is_Rational and e.q == 2 and abs(e.p) <= 5:
            root = "sqrt(%s)" % self._print(base)
            k = (abs(int(e.p)) - 1) // 2
            prod = "*".join([root] + [b] * k)
            return "(%s)" % prod if e > 0 else "(1.0/(%s))" % prod
        return "pow(%s, %s)" % (self._print(base), self._print(sp.Float(e)))



@dataclass
class Arg:
    """One C argument: name, C declaration, and the symbols it carries (index = position)."""
    name: str
    decl: str
    symbols: tuple = ()
    doc: str = ""


@dataclass
class Output:
    """One result. kind "array": `double name[n]` argument; "scalar": `double *name`
    argument (a named measure the caller needs, e.g. |Phi|); "measure": a local
    `const double name` that only the function's status checks read."""
    name: str
    exprs: list
    doc: str = ""
    kind: str = "array"


@dataclass
class Function:
    name: str
    summary: str
    inputs: list
    outputs: list
    notes: list = field(default_factory=list)
    # Named intermediate steps, in order: each stage a list of (Symbol, expr) whose
    # expressions may use the inputs and every earlier stage's symbols. Each stage gets its
    # own common subexpressions; a step nothing reads is dropped.
    stages: list = field(default_factory=list)
    # The status checks, in order, after every output is written: (C condition on the
    # outputs and measures, C expression of the DeltaStatus returned when it holds). The
    # function returns DELTA_OK when none holds (status.py: the one status convention).
    checks: list = field(default_factory=list)
    # One common-subexpression pass over every stage and output at once (after pulling out
    # common factors, with cse's "basic" optimisations), instead of one per stage: fewer
    # operations for a kernel called in an inner loop (the plant's delta_theta_model),
    # slower to generate. The others keep the per-stage pass (and their bytes).
    joint_cse: bool = False


def _out_decl(o):
    if o.kind == "scalar":
        return "double *%s" % o.name
    return "double %s[%d]" % (o.name, len(o.exprs))


def _signature(fn):
    args = ["const RobotParameter *P"] + [a.decl for a in fn.inputs]
    args += [_out_decl(o) for o in fn.outputs if o.kind != "measure"]
    return "DeltaStatus %s(%s)" % (fn.name, ", ".join(args))


def _wrap(text, indent, width=92):
    """Breaks a long C statement at ' + ' / ' - ' / '*' so lines stay readable."""
    if len(text) <= width:
        return [text]
    lines, cur = [], text
    while len(cur) > width:
        cut = max(cur.rfind(" + ", 0, width), cur.rfind(" - ", 0, width))
        if cut <= len(indent) + 8:
            cut = cur.rfind("*", 0, width)
        if cut <= len(indent) + 8:
            break
        lines.append(cur[:cut].rstrip())
        cur = indent + "    " + cur[cut:].lstrip()
    lines.append(cur)
    return lines


class copysign(sp.Function):
    """C99 copysign(x, y): |x| with the sign of y (y = +0 counts as positive)."""
    nargs = 2


def _split_stages(stages):
    """Splits a stage where a step reads a symbol of the same stage (its temporaries
    would otherwise be emitted before that symbol is assigned)."""
    out = []
    for stage in stages:
        cur, names = [], set()
        for sym, e in stage:
            if sp.sympify(e).free_symbols & names:
                out.append(cur)
                cur, names = [], set()
            cur.append((sym, e))
            names.add(sym)
        if cur:
            out.append(cur)
    return out


def _joint_assignments(fn):
    """_assignments with one cse over all stages and outputs: each temporary is emitted
    just before the first step (or output) that reads it. A temporary is a subexpression
    of a step, so it reads only inputs and earlier steps: the order is valid."""
    steps = [a for stage in fn.stages for a in stage]
    exprs = [sp.factor_terms(sp.sympify(e)) for _, e in steps]
    exprs += [sp.sympify(e) for o in fn.outputs for e in o.exprs]
    temps, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("t"), order="canonical",
                            optimizations="basic")
    defs, done, seq = dict(temps), set(), []

    def need(e):
        for s in sorted(e.free_symbols, key=lambda s: s.name):
            if s in defs and s not in done:
                need(defs[s])
                done.add(s)
                seq.append((s, defs[s]))

    for (sym, _), e in zip(steps, reduced):
        need(e)
        seq.append((sym, e))
    outs = reduced[len(steps):]
    for e in outs:
        need(e)
    return seq, outs


def _assignments(fn):
    """(symbol, expr) in evaluation order: per stage its cse temporaries then its steps,
    last the outputs' temporaries; plus the reduced output expressions."""
    if fn.joint_cse:
        return _joint_assignments(fn)
    tnames = sp.numbered_symbols("t")
    seq = []
    for stage in _split_stages(fn.stages):
        syms = [a for a, _ in stage]
        temps, reduced = sp.cse([e for _, e in stage], symbols=tnames, order="canonical")
        seq += temps + list(zip(syms, reduced))
    flat = [sp.sympify(e) for o in fn.outputs for e in o.exprs]
    temps, reduced = sp.cse(flat, symbols=tnames, order="canonical")
    seq += temps
    return seq, reduced


def _live(seq, reduced):
    """Drops assignments nothing reads (cse may leave some; a step may be unused)."""
    used = set()
    for e in reduced:
        used |= e.free_symbols
    kept = []
    for t, e in reversed(seq):
        if t in used:
            kept.append((t, e))
            used |= e.free_symbols
    return kept[::-1], used


def function_body(fn):
    """C definition of fn: stages and cse temporaries, then every output entry."""
    names = {}
    for a in fn.inputs:
        for k, s in enumerate(a.symbols):
            names[s] = "%s[%d]" % (a.name, k)
    seq, reduced = _assignments(fn)
    temps, used = _live(seq, reduced)
    pr = _Printer(names)
    lines = [_signature(fn), "{"]
    for a in fn.inputs:
        if not any(s in used for s in a.symbols):
            lines.append("    (void)%s;" % a.name)
    if not any(c_name(s) for s in used):
        lines.append("    (void)P;")
    for t, e in temps:
        lines += _wrap("    const double %s = %s;" % (t.name, pr.doprint(e)), "    ")
    k = 0
    for o in fn.outputs:
        for j in range(len(o.exprs)):
            lhs = {"array": "%s[%d]" % (o.name, j), "scalar": "*" + o.name,
                   "measure": "const double " + o.name}[o.kind]
            lines += _wrap("    %s = %s;" % (lhs, pr.doprint(reduced[k])), "    ")
            k += 1
    for cond, status in fn.checks:
        lines += ["    if (%s)" % cond, "        return %s;" % status]
    lines.append("    return DELTA_OK;")
    lines.append("}")
    return "\n".join(lines) + "\n", len(temps)


def doc_comment(fn):
    """The comment above a function: what, inputs, outputs, state."""
    out = ["/* %s -- %s" % (fn.name, fn.summary)]
    out.append(" * Inputs:  P  the parameter set (read at run time, never cached)")
    for a in fn.inputs:
        out.append(" *          %-3s%s" % (a.name, a.doc))
    out.append(" * Outputs:")
    for o in fn.outputs:
        if o.kind == "array":
            out.append(" *          %s[%d] %s" % (o.name, len(o.exprs), o.doc))
        elif o.kind == "scalar":
            out.append(" *          *%s %s" % (o.name, o.doc))
    out.append(" * Returns: %s" % returns_doc(fn))
    out.append(" * State:   none (pure function of its arguments)")
    for n in fn.notes:
        out.append(" * " + n)
    out.append(" */")
    return "\n".join(out) + "\n"


GENERATED_BY = "codegen/generate.py (run `make codegen`)"


def returns_doc(fn):
    """The statuses fn can return, in the order it checks them."""
    names = []
    for _, status in fn.checks:
        for word in status.replace("?", " ").replace(":", " ").split():
            if word.startswith("DELTA_") and word not in names:
                names.append(word)
    return ", ".join(["DELTA_OK"] + names) if names else "DELTA_OK (nothing can fail)"


def banner_api(functions):
    """The banner's summary of each function: what it computes, inputs, outputs, state
    (the full description stands above the function)."""
    out = [" *"]
    for fn in functions:
        ins = ["P"] + [a.decl.split()[-1] for a in fn.inputs]
        outs = [("*%s" if o.kind == "scalar" else "%s[%d]" % ("%s", len(o.exprs))) % o.name
                for o in fn.outputs if o.kind != "measure"]
        out.append(" * %s: %s." % (fn.name, fn.summary))
        out.append(" *   inputs  %s" % ", ".join(ins))
        out.append(" *   outputs %s; no internal state" % ", ".join(outs))
        out.append(" *   returns %s" % returns_doc(fn))
    return out


def c_file(title, purpose, functions, header):
    """A complete .c file: generated-file banner, includes, the functions."""
    banner = ["/* %s -- %s" % (title, purpose[0])]
    banner += [" * " + line for line in purpose[1:]]
    banner += banner_api(functions)
    banner += [" *",
               " * GENERATED by %s from the symbolic model of" % GENERATED_BY,
               " * shared/MODEL.md. Do not edit: change codegen/ and regenerate.",
               " * Uses only math.h, allocates nothing, keeps no state. */"]
    parts = ["\n".join(banner) + "\n", "#include <math.h>\n", '#include "generated/%s"\n' % header]
    for fn in functions:
        body, _ = function_body(fn)
        parts.append("\n" + doc_comment(fn) + body)
    return "".join(parts)


def h_file(title, purpose, functions, defines, guard):
    banner = ["/* %s -- %s" % (title, purpose[0])]
    banner += [" * " + line for line in purpose[1:]]
    banner += banner_api(functions)
    banner += [" *",
               " * GENERATED by %s. Do not edit. */" % GENERATED_BY]
    parts = ["\n".join(banner) + "\n", "#ifndef %s\n#define %s\n\n" % (guard, guard),
             '#include "generated/delta_param.h"\n#include "generated/delta_status.h"\n\n']
    for name, value, doc in defines:
        parts.append("#define %s %s /* %s */\n" % (name, value, doc))
    for fn in functions:
        parts.append("\n" + doc_comment(fn) + _signature(fn) + ";\n")
    parts.append("\n#endif\n")
    return "".join(parts)


def file_pair(title, purpose, functions, guard):
    """[(title.h, make), (title.c, make)] for generate.py: one header and one source of the
    same banner, the functions built (functions are callables) only when written."""
    def c():
        return c_file(title + ".c", purpose, [f() for f in functions], title + ".h")

    def h():
        return h_file(title + ".h", purpose, [f() for f in functions], [], guard)
    return [(title + ".h", h), (title + ".c", c)]
