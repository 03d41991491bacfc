#!/usr/bin/env python3
"""Every relative link and image of the documentation (README.md, docs/*.md, bench/README.md, tools/ and
examples/ READMEs) points to a file or folder of the repository; prints each broken one and exits 1 if any."""
import glob
import os
import re
import sys

root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), ".."))
pages = [os.path.join(root, "README.md"), os.path.join(root, "bench", "README.md")]
pages += sorted(glob.glob(os.path.join(root, "docs", "**", "*.md"), recursive=True))
pages += sorted(glob.glob(os.path.join(root, "tools", "*.md")) + glob.glob(os.path.join(root, "examples", "**", "*.md"), recursive=True))
link = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
broken, checked = [], 0
for page in pages:
    if not os.path.exists(page):
        broken.append(f"{os.path.relpath(page, root)}: missing")
        continue
    in_code = False
    for n, line in enumerate(open(page, encoding="utf-8"), 1):
        if line.lstrip().startswith("```"):
            in_code = not in_code
        if in_code:
            continue
        for target in link.findall(line):
            if re.match(r"^[a-z]+:", target) or target.startswith("#"):
                continue  # a web address or an anchor on the same page
            checked += 1
            path = os.path.normpath(os.path.join(os.path.dirname(page), target.split("#")[0]))
            if not path.startswith(root) or not os.path.exists(path):
                broken.append(f"{os.path.relpath(page, root)}:{n}: {target} does not resolve")
for b in broken:
    print(b)
print(f"{checked} links in {len(pages)} pages, {len(broken)} broken")
sys.exit(1 if broken or checked == 0 else 0)
