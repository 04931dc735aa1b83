#!/usr/bin/env python3
"""Checks every relative markdown link of the repository's .md files (outside
build/): the target exists and, for a .md target with #anchor, the anchor is
one of its headings' GitHub slugs."""
import os, re, sys, urllib.parse

root = sys.argv[1] if len(sys.argv) > 1 else "."
link_re = re.compile(r'(?<!!)\[(?:[^\]\\]|\\.)*\]\(\s*<?([^)\s>]+)>?(?:\s+"[^"]*")?\s*\)')
img_re = re.compile(r'!\[(?:[^\]\\]|\\.)*\]\(\s*<?([^)\s>]+)>?(?:\s+"[^"]*")?\s*\)')
heading_re = re.compile(r'^(#{1,6})\s+(.*?)\s*#*\s*$')

def slug(text):
    t = text.strip().lower()
    # markdown inline formatting GitHub drops from the anchor text
    t = re.sub(r'`', '', t)
    t = re.sub(r'\[([^\]]*)\]\([^)]*\)', r'\1', t)
    t = t.replace('*', '')
    out = []
    for ch in t:
        if ch.isalnum() or ch in '-_' or ch == ' ':
            out.append(ch)
        # every other character (punctuation, symbols) is dropped
    return ''.join(out).replace(' ', '-')

anchor_cache = {}
def anchors(path):
    if path in anchor_cache:
        return anchor_cache[path]
    seen = {}
    result = set()
    in_code = False
    with open(path, encoding='utf-8') as f:
        for line in f:
            if line.lstrip().startswith('```'):
                in_code = not in_code
                continue
            if in_code:
                continue
            m = heading_re.match(line)
            if not m:
                continue
            s = slug(m.group(2))
            n = seen.get(s, 0)
            result.add(s if n == 0 else f"{s}-{n}")
            seen[s] = n + 1
    anchor_cache[path] = result
    return result

def md_files():
    for d, dirs, files in os.walk(root):
        rel = os.path.relpath(d, root)
        parts = rel.split(os.sep)
        if parts[0] in ('build', '.git') or parts[0].startswith('build-') or '.mirror' in parts:
            dirs[:] = []
            continue
        for name in files:
            if name.endswith('.md'):
                yield os.path.join(d, name)

problems = 0
checked = 0
for path in sorted(md_files()):
    in_code = False
    with open(path, encoding='utf-8') as f:
        lines = f.readlines()
    for no, line in enumerate(lines, 1):
        if line.lstrip().startswith('```'):
            in_code = not in_code
            continue
        if in_code:
            continue
        stripped = re.sub(r'`[^`]*`', '', line)   # inline code is not a link
        for rx in (link_re, img_re):
            for m in rx.finditer(stripped):
                target = m.group(1)
                if re.match(r'^[a-z][a-z0-9+.-]*:', target, re.I):
                    continue   # http:, https:, mailto:
                checked += 1
                file_part, _, anchor = target.partition('#')
                file_part = urllib.parse.unquote(file_part)
                if file_part == '':
                    dest = path
                else:
                    dest = os.path.normpath(os.path.join(os.path.dirname(path), file_part))
                if not os.path.exists(dest):
                    print(f"{os.path.relpath(path, root)}:{no}: missing target {target}")
                    problems += 1
                    continue
                if anchor and dest.endswith('.md'):
                    if urllib.parse.unquote(anchor).lower() not in anchors(dest):
                        print(f"{os.path.relpath(path, root)}:{no}: no heading for #{anchor} in {os.path.relpath(dest, root)}")
                        problems += 1
print(f"{checked} relative links checked, {problems} problems")
sys.exit(1 if problems else 0)
