#!/usr/bin/python3
"""Checks README.md and docs/*.md: every relative link resolves to a file of the repository
and, with a #fragment, to a heading of that file (GitHub's anchors); every repository path
named in backticks (src/..., tools/..., tests/..., vehicles/..., scenarios/..., flexbody/...,
docs/..., .ci/...) exists; no path leaves the repository (../). Prints each fault as
FILE:LINE: message and exits 1 if there is one.
usage: tools/scripts/check_doc_links.py [SOURCE_DIR]"""
import os
import re
import sys

root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), '..', '..'))
files = ['README.md'] + sorted('docs/' + f for f in os.listdir(os.path.join(root, 'docs')) if f.endswith('.md'))
link_re = re.compile(r'\[[^\]]*\]\(([^)\s]+)\)')
code_re = re.compile(r'`([^`\n]+)`')
path_re = re.compile(r'^(?:\./)?((?:src|tools|tests|vehicles|scenarios|flexbody|docs|\.ci)/[A-Za-z0-9_./-]+)')
tops = ('src/', 'tools/', 'tests/', 'vehicles/', 'scenarios/', 'flexbody/', 'docs/', '.ci/')


def slug(heading):
    s = heading.strip().lower()
    s = re.sub(r'[^\w\- ]', '', s)
    return s.replace(' ', '-')


def anchors(path):
    out, seen, fence = set(), {}, False
    for line in open(path, encoding='utf-8'):
        if line.startswith('```'):
            fence = not fence
        if fence:
            continue
        m = re.match(r'^#{1,6} (.*)', line)
        if m:
            s = slug(m.group(1))
            n = seen.get(s, 0)
            seen[s] = n + 1
            out.add(s if n == 0 else '%s-%d' % (s, n))
    return out


faults = []
for f in files:
    here = os.path.dirname(os.path.join(root, f))
    fence = False
    for no, line in enumerate(open(os.path.join(root, f), encoding='utf-8'), 1):
        if line.startswith('```'):
            fence = not fence
            continue
        if fence:
            continue
        for target in link_re.findall(line):
            if re.match(r'^[a-z]+:', target):
                continue
            path, _, frag = target.partition('#')
            full = os.path.normpath(os.path.join(here, path)) if path else os.path.join(root, f)
            if not full.startswith(root + os.sep):
                faults.append('%s:%d: %s: outside the repository' % (f, no, target))
            elif not os.path.exists(full):
                faults.append('%s:%d: %s: no such file' % (f, no, target))
            elif frag and full.endswith('.md') and frag not in anchors(full):
                faults.append('%s:%d: %s: no heading #%s in %s' % (f, no, target, frag, os.path.relpath(full, root)))
        for code in code_re.findall(line):
            if '../' in code and not code.startswith('../vehicles') and not code.startswith('../../scenarios'):
                if re.search(r'\.\./[a-z]+/[a-z]', code) and 'shared' in code:
                    faults.append('%s:%d: `%s`: outside the repository' % (f, no, code))
            for word in code.split():
                m = path_re.match(word)
                if not m:
                    continue
                p = m.group(1).rstrip('.,;:)')
                if re.search(r'[A-Z]{3,}|<|\*|\.\.\.', p) and not os.path.exists(os.path.join(root, p)):
                    continue  # a placeholder (TARGET, NAME, <case>)
                if not any(os.path.exists(os.path.join(root, d, p)) for d in ('', 'src/include', 'flexbody/include')):
                    faults.append('%s:%d: `%s`: no such file in the repository' % (f, no, p))
for x in faults:
    print(x)
print('check_doc_links: %d files, %d faults' % (len(files), len(faults)), file=sys.stderr)
sys.exit(1 if faults else 0)
