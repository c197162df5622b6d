#!/usr/bin/env python3
"""ctest check of the Catch2 test names (tests/CMakeLists.txt): catch_discover_tests hands
each name to ctest, which splits a name at ';' into two tests that both fail, and Catch2
reads '[' ... ']' in a name filter as tags. Every TEST_CASE name, with its adjacent string
literals joined, must be free of the three characters.

    check_test_names.py TESTS_DIR     exit 0, or 1 listing each bad name with its file and line
"""
import os
import re
import sys

NAME = re.compile(r'TEST_CASE\(\s*((?:"(?:[^"\\]|\\.)*"\s*)+),')
LITERAL = re.compile(r'"((?:[^"\\]|\\.)*)"')


def main(root):
    bad, count = [], 0
    for folder, _, files in os.walk(root):
        for name in sorted(files):
            if not name.endswith(".cpp"):
                continue
            path = os.path.join(folder, name)
            with open(path, encoding="utf-8") as f:
                text = f.read()
            for match in NAME.finditer(text):
                count += 1
                test = "".join(LITERAL.findall(match.group(1)))
                if any(c in test for c in ";[]"):
                    line = text.count("\n", 0, match.start()) + 1
                    bad.append(f"{path}:{line}: {test!r}")
    for b in bad:
        print("bad test name (';', '[' or ']'):", b)
    print(f"{count} test names read, {len(bad)} bad")
    return 1 if bad or count == 0 else 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: check_test_names.py TESTS_DIR")
    sys.exit(main(sys.argv[1]))
