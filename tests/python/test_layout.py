"""Source layout rules of susp-core that the compiler does not enforce: no import circle between
modules (a module may use its ancestors, whose traits it implements, but two modules that are
not ancestor and descendant must not use each other, directly or through others)."""

from __future__ import annotations

import re
from pathlib import Path

from support import ROOT

SRC = ROOT / "crates" / "susp-core" / "src"
PATH = re.compile(r"\b(crate|super)((?:::[a-z_][a-z0-9_]*)+)")


def module_of(path: Path) -> tuple[str, ...]:
    parts = path.relative_to(SRC).with_suffix("").parts
    if parts[-1] in ("mod", "lib"):
        parts = parts[:-1]
    return tuple(parts)


def modules() -> dict[tuple[str, ...], Path]:
    return {module_of(p): p for p in SRC.rglob("*.rs")}


def code(text: str) -> str:
    """The source without comments and without its `#[cfg(test)] mod tests` block."""
    text = re.sub(r"//[^\n]*", "", text)
    cut = text.find("#[cfg(test)]\nmod tests")
    return text if cut < 0 else text[:cut]


def edges(mods: dict[tuple[str, ...], Path]) -> dict[tuple[str, ...], set[tuple[str, ...]]]:
    out: dict[tuple[str, ...], set[tuple[str, ...]]] = {}
    for mod, path in mods.items():
        deps: set[tuple[str, ...]] = set()
        for root, rest in PATH.findall(code(path.read_text())):
            names = tuple(rest.split("::")[1:])
            if root == "crate":
                base: tuple[str, ...] = ()
            else:
                # `super` of a file module is its parent; of a mod.rs, the grandparent.
                base = mod[:-1]
                while names and names[0] == "super":
                    base, names = base[:-1], names[1:]
            full = base + names
            # The longest prefix that is a module is what is used.
            target = next((full[:n] for n in range(len(full), -1, -1) if full[:n] in mods), ())
            is_ancestor = mod[: len(target)] == target
            is_child = target[: len(mod)] == mod
            if not is_ancestor and not is_child:
                deps.add(target)
        out[mod] = deps
    return out


def cycles(graph: dict[tuple[str, ...], set[tuple[str, ...]]]) -> list[list[str]]:
    """One cycle per strongly connected component of more than one module (Tarjan)."""
    index: dict[tuple[str, ...], int] = {}
    low: dict[tuple[str, ...], int] = {}
    stack: list[tuple[str, ...]] = []
    found: list[list[str]] = []

    def visit(v: tuple[str, ...]) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                comp.append("::".join(w) or "crate")
                if w == v:
                    break
            if len(comp) > 1:
                found.append(sorted(comp))

    for v in graph:
        if v not in index:
            visit(v)
    return found


def test_no_import_circles() -> None:
    assert cycles(edges(modules())) == []


def test_a_circle_is_found() -> None:
    """The check can fail: two sibling modules that use each other."""
    a, b, c = ("control", "a"), ("control", "b"), ("control",)
    assert cycles({a: {b}, b: {a}, c: set()}) == [["control::a", "control::b"]]
    assert cycles({a: {b}, b: set()}) == []
