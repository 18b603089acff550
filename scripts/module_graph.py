#!/usr/bin/env python3
"""Which modules of a Rust crate use which, and whether any of them import each other.

    scripts/module_graph.py CRATE_DIR [CRATE_DIR ...] [--edges]

Reads the crate's module tree from `src/lib.rs` (or `src/main.rs`) through its `mod NAME;`
declarations, then every path a module names: `use` trees (groups included) and paths written in
the code (`crate::a::b`, `super::x`, `self::y`, and a child module's name). Each path is followed
through the module tree as far as it names modules; the module reached is the one used (`use
crate::shapes::Shape` uses `shapes`; `use crate::Pose` uses the crate root). Inline modules
(`mod tests { ... }`) are modules of their own, children of the file's module. Declaring a module (`mod x;`) is
not a use.

Prints each module's uses with `--edges`, then every circle (a strongly connected group of more
than one module) and exits 1 if there is one; 0 and "no circles" otherwise.
"""

import re
import sys
from pathlib import Path

IDENT = r"[A-Za-z_][A-Za-z0-9_]*"


def strip_comments_and_strings(text):
    """The text with comments, string and char literals blanked (lengths kept)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            depth, j = 1, i + 2
            while j < n and depth:
                if text.startswith("/*", j):
                    depth, j = depth + 1, j + 2
                elif text.startswith("*/", j):
                    depth, j = depth - 1, j + 2
                else:
                    j += 1
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == "r" and re.match(r'r#*"', text[i:]) and (i == 0 or not text[i - 1].isalnum()):
            hashes = re.match(r"r(#*)\"", text[i:]).group(1)
            end = text.find('"' + hashes, i + 2 + len(hashes))
            j = n if end < 0 else end + 1 + len(hashes)
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            out.append(re.sub(r"[^\n]", " ", text[i : j + 1]))
            i = j + 1
        elif c == "'" and re.match(r"'(\\.|[^\\'])'", text[i:]):
            m = re.match(r"'(\\.|[^\\'])'", text[i:])
            out.append(" " * len(m.group(0)))
            i += len(m.group(0))
        else:
            out.append(c)
            i += 1
    return "".join(out)


class Module:
    def __init__(self, path, file, directory):
        self.path = path  # ("crate", "environment", "read")
        self.file = file
        self.directory = directory  # where its child modules' files are
        self.children = {}
        self.inline = []
        self.code = ""

    @property
    def name(self):
        return "::".join(self.path)


def load_tree(crate_dir):
    src = Path(crate_dir) / "src"
    root_file = src / "lib.rs" if (src / "lib.rs").exists() else src / "main.rs"
    root = Module(("crate",), root_file, src)
    modules = []

    def visit(module):
        modules.append(module)
        if module.code == "":
            module.code = strip_comments_and_strings(module.file.read_text())
        carve_inline_modules(module)
        for m in re.finditer(r"^\s*(?:pub(?:\([^)]*\))?\s+)?mod\s+(" + IDENT + r")\s*;", module.code, re.M):
            name = m.group(1)
            candidates = [module.directory / f"{name}.rs", module.directory / name / "mod.rs"]
            file = next((c for c in candidates if c.exists()), None)
            if file is None:
                continue
            directory = file.parent if file.name == "mod.rs" else module.directory / name
            child = Module(module.path + (name,), file, directory)
            module.children[name] = child
            visit(child)
        for inner in list(module.inline):
            visit(inner)

    if not root_file.exists():
        raise SystemExit(f"{crate_dir}: no src/lib.rs or src/main.rs")
    visit(root)
    return root, modules


def carve_inline_modules(module):
    """Moves each `mod NAME { ... }` out of the module's code into a child module of its own."""
    while True:
        m = re.search(r"\bmod\s+(" + IDENT + r")\s*\{", module.code)
        if m is None:
            return
        depth, j = 0, m.end() - 1
        while j < len(module.code):
            depth += module.code[j] == "{"
            depth -= module.code[j] == "}"
            j += 1
            if depth == 0:
                break
        inner = Module(module.path + (m.group(1),), module.file, module.directory)
        inner.code = module.code[m.end() : j - 1]
        module.code = module.code[: m.start()] + " " * (j - m.start()) + module.code[j:]
        module.children[m.group(1)] = inner
        module.inline.append(inner)


def use_paths(tree):
    """The paths of a use tree (`a::{b, c::d}` gives a::b and a::c::d), as lists of segments."""
    tree = tree.strip()
    if not tree:
        return []
    if tree.startswith("{") and tree.endswith("}"):
        return [p for part in split_top(tree[1:-1]) for p in use_paths(part)]
    depth = 0
    for i in range(len(tree) - 1):
        ch = tree[i]
        depth += ch == "{"
        depth -= ch == "}"
        if depth == 0 and tree.startswith("::", i):
            head = tree[:i].strip()
            return [[head] + rest for rest in use_paths(tree[i + 2 :])] or [[head]]
    last = re.split(r"\s+as\s+", tree)[0].strip()
    return [[last]]


def split_top(text):
    parts, depth, start = [], 0, 0
    for i, ch in enumerate(text):
        depth += ch == "{"
        depth -= ch == "}"
        if ch == "," and depth == 0:
            parts.append(text[start:i])
            start = i + 1
    parts.append(text[start:])
    return [p for p in parts if p.strip()]


def resolve(module, segments, by_path):
    """The module a path from `module` reaches, or None if it does not start at a module."""
    first = segments[0]
    if first == "crate":
        at = by_path[("crate",)]
    elif first == "super":
        at = by_path[module.path[:-1]] if len(module.path) > 1 else None
    elif first == "self":
        at = module
    elif first in module.children:
        at = module.children[first]
    else:
        return None
    rest = segments[1:]
    while at is not None and rest:
        head = rest[0]
        if head == "super":
            at = by_path.get(at.path[:-1])
        elif head == "self":
            pass
        elif head in at.children:
            at = at.children[head]
        else:
            break
        rest = rest[1:]
    return at


def uses_of(module, by_path):
    used = set()
    code = module.code
    for m in re.finditer(r"\buse\s+([^;]+);", code):
        for segments in use_paths(m.group(1)):
            target = resolve(module, segments, by_path)
            if target is not None:
                used.add(target.name)
    for m in re.finditer(r"(?<![A-Za-z0-9_:])(" + IDENT + r"(?:\s*::\s*" + IDENT + r")+)", code):
        segments = [s.strip() for s in m.group(1).split("::")]
        if segments[0] in ("crate", "super", "self") or segments[0] in module.children:
            target = resolve(module, segments, by_path)
            if target is not None:
                used.add(target.name)
    used.discard(module.name)
    return used


def circles(graph):
    """Tarjan's strongly connected components with more than one module."""
    index, low, stack, on_stack, out = {}, {}, [], set(), []
    counter = [0]

    def strongconnect(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                strongconnect(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                group.append(w)
                if w == v:
                    break
            if len(group) > 1:
                out.append(sorted(group))

    for v in sorted(graph):
        if v not in index:
            strongconnect(v)
    return out


def main(argv):
    show_edges = "--edges" in argv
    crates = [a for a in argv if not a.startswith("--")]
    if not crates:
        print(__doc__.strip())
        return 2
    found = False
    for crate in crates:
        root, modules = load_tree(crate)
        by_path = {m.path: m for m in modules}
        graph = {m.name: uses_of(m, by_path) for m in modules}
        print(f"{crate}: {len(modules)} modules, {sum(len(v) for v in graph.values())} uses")
        if show_edges:
            for name in sorted(graph):
                print(f"  {name} -> {', '.join(sorted(graph[name])) or '(nothing)'}")
        groups = circles(graph)
        for group in groups:
            found = True
            print(f"  circle: {' <-> '.join(group)}")
        if not groups:
            print("  no circles")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
