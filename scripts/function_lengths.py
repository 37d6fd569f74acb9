#!/usr/bin/env python3
"""Lists the C++ functions of the given folders by length, longest first.

    scripts/function_lengths.py [--over N] DIR...

A function is a definition that opens at brace depth 0 or inside a namespace/class (a line
ending in '{' after a ')' or a 'const'/'override' qualifier), counted from its signature's
first line to its closing brace. Heuristic (no parser): comments and strings are stripped of
braces first. A reason for a long function is expected as a comment right above it that
contains "long:"; such functions are marked.
"""
import argparse
import os
import re
import sys


def strip(line):
    line = re.sub(r'"(\\.|[^"\\])*"', '""', line)
    line = re.sub(r"'(\\.|[^'\\])*'", "''", line)
    return line.split('//')[0]


def functions(path):
    lines = open(path, encoding='utf-8', errors='replace').read().split('\n')
    out = []
    depth = 0
    scopes = []  # (kind, depth at open)
    i = 0
    in_block_comment = False
    while i < len(lines):
        raw = lines[i]
        code = raw
        if in_block_comment:
            if '*/' in code:
                code = code.split('*/', 1)[1]
                in_block_comment = False
            else:
                i += 1
                continue
        if '/*' in code and '*/' not in code:
            in_block_comment = True
            code = code.split('/*', 1)[0]
        code = strip(code)
        stripped = code.strip()
        opens_fn = False
        if stripped.endswith('{') and not re.match(r'^(namespace|struct|class|enum|union)\b', stripped) \
                and not re.search(r'\b(if|for|while|switch|else|do|try|catch)\b\s*\(?[^)]*\{$', stripped) \
                and not stripped.startswith(('}', '=')) and '=' not in stripped.split('(')[0] \
                and all(kind != 'fn' for kind, _ in scopes):
            # A function: the signature may start a few lines up.
            if re.search(r'\)\s*(const)?\s*(override)?\s*(noexcept)?\s*(->\s*[\w:<>]+)?\s*\{$', stripped) \
                    or re.search(r'\)\s*:\s*.*\{$', stripped) or stripped.endswith(') {'):
                opens_fn = True
            elif re.search(r'^\s*[:,]\s*\w', code):  # end of a constructor's init list
                opens_fn = True
        if opens_fn:
            start = i
            # walk up to the signature's first line (a line after a blank, ';', '}' or comment)
            while start > 0:
                prev = lines[start - 1].strip()
                if not prev or prev.endswith((';', '}', '{')) or prev.startswith(('//', '#', 'template', 'public:', 'private:', 'protected:')):
                    break
                start -= 1
            scopes.append(('fn', depth))
            name_line = ' '.join(l.strip() for l in lines[start:i + 1])
            m = re.search(r'([\w:~]+)\s*\(', name_line)
            reason = False
            j = start - 1
            while j >= 0 and lines[j].strip().startswith('//'):
                if 'long:' in lines[j]:
                    reason = True
                j -= 1
            fn = {'name': m.group(1) if m else name_line[:40], 'start': start + 1, 'reason': reason}
        for ch in code:
            if ch == '{':
                depth += 1
            elif ch == '}':
                depth -= 1
                if scopes and scopes[-1][0] == 'fn' and depth == scopes[-1][1]:
                    scopes.pop()
                    fn['end'] = i + 1
                    out.append(fn)
        i += 1
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--over', type=int, default=0)
    ap.add_argument('dirs', nargs='+')
    a = ap.parse_args()
    rows = []
    for d in a.dirs:
        for root, _, files in os.walk(d):
            for f in files:
                if f.endswith(('.cc', '.h')):
                    p = os.path.join(root, f)
                    for fn in functions(p):
                        n = fn['end'] - fn['start'] + 1
                        if n > a.over:
                            rows.append((n, p, fn))
    rows.sort(key=lambda r: -r[0])
    for n, p, fn in rows:
        print(f"{n:5d} {p}:{fn['start']} {fn['name']}{'  (reason stated)' if fn['reason'] else ''}")
    return 0


if __name__ == '__main__':
    sys.exit(main())
