"""Guard expressions (``when: "leg.park and data.retries < 3"``): parsed, typed and evaluated here.

A small language of our own, never ``eval``: numbers, quoted strings, ``true``/``false``, dotted
names (``data.*``, ``leg.*``, ...), ``+ -``, one comparison (``== != < <= > >=``), ``and or not``
and parentheses. Every name has a type known before the run, so a misspelt name, a number used
as a condition or a comparison of a string with a number is an error of ``ateks check``, located
at its column inside the expression.

A name may be *unset* (``leg.park`` on a leg that parks nowhere, any ``leg.*`` before the first
leg): an unset value is false as a condition, ``==``/``!=`` compare it as Python compares
``None``, ordering comparisons with it are false and arithmetic with it is unset.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

#: Longest expression and deepest nesting accepted, so a hostile chart costs nothing.
MAX_LENGTH = 500
MAX_DEPTH = 32
KEYWORDS = frozenset({"and", "or", "not", "true", "false"})

_TOKEN = re.compile(r"""
    (?P<space>\s+)
  | (?P<number>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)
  | (?P<string>'[^'\\]*'|"[^"\\]*")
  | (?P<name>[A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z_][A-Za-z0-9_]*)*)
  | (?P<op>==|!=|<=|>=|<|>|\+|-|\(|\))
""", re.VERBOSE)  # fmt: skip
_COMPARISONS = ("==", "!=", "<", "<=", ">", ">=")


class ExprError(ValueError):
    """A problem in an expression, at character ``offset`` (0-based) of its text."""

    def __init__(self, message: str, offset: int):
        super().__init__(message)
        self.offset = offset


@dataclass(frozen=True)
class Type:
    """What a name or a sub-expression holds; ``optional``: it may be unset; ``values``: an enum's."""

    kind: str  # "number" | "string" | "bool"
    optional: bool = False
    values: tuple[str, ...] | None = None

    def describe(self) -> str:
        text = f"one of {', '.join(self.values)}" if self.values else f"a {self.kind}"
        return text + (" (may be unset)" if self.optional else "")


NUMBER, STRING, BOOL = Type("number"), Type("string"), Type("bool")


@dataclass(frozen=True)
class Token:
    kind: str
    text: str
    offset: int


def tokens(text: str) -> list[Token]:
    """The expression's tokens, ending with one of kind ``end``."""
    found, offset = [], 0
    while offset < len(text):
        match = _TOKEN.match(text, offset)
        if match is None:
            quote = text[offset] in "'\""
            raise ExprError("unterminated string (no escapes; use the other quote inside)" if quote
                            else f"unexpected character {text[offset]!r}", offset)  # fmt: skip
        kind = match.lastgroup or ""
        if kind != "space":
            value = match.group()
            found.append(Token("keyword" if value in KEYWORDS else kind, value, offset))
        offset = match.end()
    found.append(Token("end", "", len(text)))
    return found


class Expr:
    """A parsed expression: ``check`` types it against the names, ``evaluate`` runs it."""

    offset: int

    def check(self, names: Mapping[str, Type]) -> Type:
        raise NotImplementedError

    def evaluate(self, lookup: Callable[[str], Any]) -> Any:
        raise NotImplementedError

    def names(self) -> set[str]:
        return set()


@dataclass(frozen=True)
class Literal(Expr):
    value: Any
    offset: int

    def check(self, names: Mapping[str, Type]) -> Type:
        if isinstance(self.value, bool):
            return BOOL
        return STRING if isinstance(self.value, str) else NUMBER

    def evaluate(self, lookup: Callable[[str], Any]) -> Any:
        return self.value


@dataclass(frozen=True)
class Name(Expr):
    name: str
    offset: int

    def check(self, names: Mapping[str, Type]) -> Type:
        if self.name in names:
            return names[self.name]
        hint = difflib.get_close_matches(self.name, list(names), n=1)
        prefixes = sorted({name.split(".")[0] + ".*" for name in names})
        raise ExprError(f"unknown name {self.name!r}"
                        + (f" (did you mean {hint[0]!r}?)" if hint else "")
                        + f"; names are {', '.join(prefixes)} (docs/charts.md)", self.offset)  # fmt: skip

    def evaluate(self, lookup: Callable[[str], Any]) -> Any:
        return lookup(self.name)

    def names(self) -> set[str]:
        return {self.name}


def _condition(node: Expr, kind: Type, word: str) -> None:
    """``and``/``or``/``not``/``when`` take booleans, or values that may be unset (set = true)."""
    if kind.kind != "bool" and not kind.optional:
        what = node.name if isinstance(node, Name) else "this"
        how = f"e.g. {what} > 0" if kind.kind == "number" else "with == or !="
        raise ExprError(f"{word} needs a condition, but {what!r} is {kind.describe()}; compare it "
                        f"({how})", node.offset)  # fmt: skip


@dataclass(frozen=True)
class Unary(Expr):
    op: str
    operand: Expr
    offset: int

    def check(self, names: Mapping[str, Type]) -> Type:
        kind = self.operand.check(names)
        if self.op == "not":
            _condition(self.operand, kind, "not")
            return BOOL
        if kind.kind != "number":
            raise ExprError(f"'-' needs a number, not {kind.describe()}", self.operand.offset)
        return Type("number", kind.optional)

    def evaluate(self, lookup: Callable[[str], Any]) -> Any:
        value = self.operand.evaluate(lookup)
        if self.op == "not":
            return not truth(value)
        return None if value is None else -value

    def names(self) -> set[str]:
        return self.operand.names()


def truth(value: Any) -> bool:
    """A value as a condition: a bool is itself, any other value is true when it is set."""
    return value is True if isinstance(value, bool) else value is not None


@dataclass(frozen=True)
class Binary(Expr):
    op: str
    left: Expr
    right: Expr
    offset: int

    def check(self, names: Mapping[str, Type]) -> Type:
        left, right = self.left.check(names), self.right.check(names)
        if self.op in ("and", "or"):
            _condition(self.left, left, self.op)
            _condition(self.right, right, self.op)
            return BOOL
        if self.op in ("+", "-"):
            for side, kind in ((self.left, left), (self.right, right)):
                if kind.kind != "number":
                    raise ExprError(f"{self.op!r} needs numbers, not {kind.describe()}", side.offset)
            return Type("number", left.optional or right.optional)
        if self.op not in ("==", "!="):
            for side, kind in ((self.left, left), (self.right, right)):
                if kind.kind != "number":
                    raise ExprError(f"{self.op!r} orders numbers, not {kind.describe()}",
                                    side.offset)  # fmt: skip
        elif left.kind != right.kind:
            raise ExprError(f"{self.op!r} compares {left.describe()} with {right.describe()}",
                            self.right.offset)  # fmt: skip
        for enum, other in ((left, self.right), (right, self.left)):
            if enum.values and isinstance(other, Literal) and other.value not in enum.values:
                raise ExprError(f"{other.value!r} is not one of {', '.join(enum.values)}",
                                other.offset)  # fmt: skip
        return BOOL

    def evaluate(self, lookup: Callable[[str], Any]) -> Any:
        if self.op == "and":
            return truth(self.left.evaluate(lookup)) and truth(self.right.evaluate(lookup))
        if self.op == "or":
            return truth(self.left.evaluate(lookup)) or truth(self.right.evaluate(lookup))
        left, right = self.left.evaluate(lookup), self.right.evaluate(lookup)
        if self.op == "==":
            return left == right
        if self.op == "!=":
            return left != right
        if left is None or right is None:
            return None if self.op in ("+", "-") else False
        return {"+": lambda: left + right, "-": lambda: left - right,
                "<": lambda: left < right, "<=": lambda: left <= right,
                ">": lambda: left > right, ">=": lambda: left >= right}[self.op]()  # fmt: skip

    def names(self) -> set[str]:
        return self.left.names() | self.right.names()


class _Parser:
    """Recursive descent: or -> and -> not -> comparison -> sum -> atom."""

    def __init__(self, text: str):
        self.tokens = tokens(text)
        self.index = 0
        self.depth = 0

    @property
    def token(self) -> Token:
        return self.tokens[self.index]

    def take(self) -> Token:
        token = self.tokens[self.index]
        self.index += 1
        return token

    def parse(self) -> Expr:
        expr = self.disjunction()
        if self.token.kind != "end":
            raise ExprError(f"unexpected {self.token.text!r} (a second comparison needs and/or)"
                            if self.token.text in _COMPARISONS else
                            f"unexpected {self.token.text!r}", self.token.offset)  # fmt: skip
        return expr

    def disjunction(self) -> Expr:
        left = self.conjunction()
        while self.token.text == "or":
            offset = self.take().offset
            left = Binary("or", left, self.conjunction(), offset)
        return left

    def conjunction(self) -> Expr:
        left = self.negation()
        while self.token.text == "and":
            offset = self.take().offset
            left = Binary("and", left, self.negation(), offset)
        return left

    def negation(self) -> Expr:
        if self.token.text == "not":
            offset = self.take().offset
            return Unary("not", self.nested(self.negation), offset)
        return self.comparison()

    def comparison(self) -> Expr:
        left = self.sum()
        if self.token.kind == "op" and self.token.text in _COMPARISONS:
            token = self.take()
            left = Binary(token.text, left, self.sum(), token.offset)
        return left

    def sum(self) -> Expr:
        left = self.atom()
        while self.token.text in ("+", "-"):
            token = self.take()
            left = Binary(token.text, left, self.atom(), token.offset)
        return left

    def nested(self, rule: Callable[[], Expr]) -> Expr:
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise ExprError(f"nested more than {MAX_DEPTH} deep", self.token.offset)
        try:
            return rule()
        finally:
            self.depth -= 1

    def atom(self) -> Expr:
        token = self.take()
        if token.kind == "number":
            return Literal(float(token.text), token.offset)
        if token.kind == "string":
            return Literal(token.text[1:-1], token.offset)
        if token.text in ("true", "false"):
            return Literal(token.text == "true", token.offset)
        if token.kind == "name":
            return Name(token.text, token.offset)
        if token.text == "-":
            return Unary("-", self.nested(self.atom), token.offset)
        if token.text == "(":
            inner = self.nested(self.disjunction)
            if self.token.text != ")":
                raise ExprError("missing ')'", self.token.offset)
            self.take()
            return inner
        if token.kind == "end":
            raise ExprError("the expression ends too soon", token.offset)
        raise ExprError(f"unexpected {token.text!r}", token.offset)


def parse(text: str) -> Expr:
    """The expression ``text``; raises :class:`ExprError` with the offset of the problem."""
    if len(text) > MAX_LENGTH:
        raise ExprError(f"an expression is at most {MAX_LENGTH} characters", MAX_LENGTH)
    if not text.strip():
        raise ExprError("an empty expression", 0)
    return _Parser(text).parse()


def parse_condition(text: str, names: Mapping[str, Type]) -> Expr:
    """A guard: parsed and typed as a condition against ``names``."""
    expr = parse(text)
    _condition(expr, expr.check(names), "when")
    return expr
