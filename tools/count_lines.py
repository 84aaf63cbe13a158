#!/usr/bin/env python3
"""Production lines of src/: the count issue 9 asks for.

Counts non-blank lines that are not comments (`//`, `///`, `//!`) in every
`.rs` file under src/, leaving out test code: files named `tests.rs` or
`*_tests.rs`, and every `#[cfg(test)]` item (the braces after it are matched).
Run from the project root: `python3 tools/count_lines.py [--files]`.
"""
import pathlib
import sys


def production_lines(text):
    lines = text.splitlines()
    count = 0
    i = 0
    while i < len(lines):
        stripped = lines[i].strip()
        if stripped.startswith("#[cfg(test)]"):
            # Skip the item that follows: to the matching closing brace, or
            # one line for `mod tests;`.
            depth = 0
            opened = False
            i += 1
            while i < len(lines):
                code = lines[i].split("//")[0]
                depth += code.count("{") - code.count("}")
                opened = opened or "{" in code
                i += 1
                if (opened and depth <= 0) or (not opened and code.strip().endswith(";")):
                    break
            continue
        if stripped and not stripped.startswith("//"):
            count += 1
        i += 1
    return count


def main():
    per_file = []
    for path in sorted(pathlib.Path("src").rglob("*.rs")):
        if path.name == "tests.rs" or path.name.endswith("_tests.rs"):
            continue
        per_file.append((production_lines(path.read_text()), str(path)))
    if "--files" in sys.argv:
        for count, name in sorted(per_file):
            print(f"{count:6} {name}")
    print(f"{sum(c for c, _ in per_file):6} total")


if __name__ == "__main__":
    main()
