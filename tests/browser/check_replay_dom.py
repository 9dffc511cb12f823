#!/usr/bin/env python3
"""Checks a replay page's DOM, as headless Chromium dumped it, against the trace it shows.

  check_replay_dom.py pick TRACE              prints "K R C": a step index K > 0 (the first
                                              service, else 1) and a cell R C to hover (the
                                              serviced target's cell, else the step's cell)
  check_replay_dom.py safe DOM                the page's policy, and no sign of injected markup
  check_replay_dom.py step DOM TRACE K R C    at step K with cell R C hovered: the energies and
                                              every name shown are the trace's, as written

Exits 1 with one line per problem. Only the Python standard library is used.
"""
import base64
import hashlib
import json
import sys
from html.parser import HTMLParser

VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source", "track", "wbr"}


class Node:
    def __init__(self, tag, attrs, parent):
        self.tag, self.attrs, self.parent, self.children = tag, dict(attrs), parent, []

    def text(self):
        return "".join(c if isinstance(c, str) else c.text() for c in self.children)

    def walk(self):
        yield self
        for c in self.children:
            if isinstance(c, Node):
                yield from c.walk()


class TreeBuilder(HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.root = Node("#document", [], None)
        self.at = self.root

    def handle_starttag(self, tag, attrs):
        node = Node(tag, attrs, self.at)
        self.at.children.append(node)
        if tag not in VOID:
            self.at = node

    def handle_startendtag(self, tag, attrs):
        self.at.children.append(Node(tag, attrs, self.at))

    def handle_endtag(self, tag):
        node = self.at
        while node is not self.root and node.tag != tag:
            node = node.parent
        if node is not self.root:
            self.at = node.parent

    def handle_data(self, data):
        self.at.children.append(data)


def parse(path):
    builder = TreeBuilder()
    with open(path, encoding="utf-8") as f:
        builder.feed(f.read())
    builder.close()
    return list(builder.root.walk())


def by_id(nodes, ident):
    found = [n for n in nodes if n.attrs.get("id") == ident]
    return found[0] if found else None


def by_class(nodes, name):
    return [n for n in nodes if name in (n.attrs.get("class") or "").split()]


def pretty(symbol):
    return "?" if symbol is None else symbol.replace("_", " ")


def csp_hash(text):
    return "'sha256-" + base64.b64encode(hashlib.sha256(text.encode("utf-8")).digest()).decode() + "'"


def check_safe(nodes):
    problems = []
    metas = [n for n in nodes if n.tag == "meta" and n.attrs.get("http-equiv", "").lower() == "content-security-policy"]
    if len(metas) != 1:
        return ["expected one Content-Security-Policy meta, found %d" % len(metas)]
    policy = {d.split()[0]: d.split()[1:] for d in metas[0].attrs.get("content", "").split(";") if d.strip()}
    if policy.get("default-src") != ["'none'"]:
        problems.append("default-src is %s, want 'none'" % policy.get("default-src"))
    scripts = [n for n in nodes if n.tag == "script"]
    code = [n.text() for n in scripts if n.attrs.get("type") is None]
    styles = [n.text() for n in nodes if n.tag == "style"]
    # The hashes are computed here with Python's hashlib, independently of the C++ SHA-256.
    if len(code) != 1 or policy.get("script-src") != [csp_hash(code[0])]:
        problems.append("script-src %s does not name the page's one script by its hash" % policy.get("script-src"))
    if len(styles) != 1 or policy.get("style-src") != [csp_hash(styles[0])]:
        problems.append("style-src %s does not name the page's one style sheet by its hash" % policy.get("style-src"))
    if len(scripts) != 2:
        problems.append("%d script elements, want 2 (the data and the page's script)" % len(scripts))
    for n in nodes:
        if "data-pwned" in n.attrs:
            problems.append("injected script ran: <%s data-pwned=%r>" % (n.tag, n.attrs["data-pwned"]))
        if n.tag in ("img", "iframe", "object", "embed", "foreignobject"):
            problems.append("an injected <%s> element is in the page" % n.tag)
        handlers = [a for a in n.attrs if a.startswith("on")]
        if handlers:
            problems.append("<%s> has event handler attributes %s" % (n.tag, handlers))
    return problems


def pick(trace):
    steps = trace["steps"]
    for k, s in enumerate(steps):
        if k > 0 and s["serviced"]:
            return k, s["cell"][0], s["cell"][1]
    k = 1 if len(steps) > 1 else 0
    return k, steps[k]["cell"][0], steps[k]["cell"][1]


def check_energies(nodes, step):
    problems = []

    def shown(ident):
        node = by_id(nodes, ident)
        return None if node is None else node.text()

    want = {"energy-left": step["energy_left"], "motion-left": step["motion_energy_left"],
            "service-left": step["service_energy_left"]}
    for ident, value in want.items():
        expected = None if value is None else str(value)
        if shown(ident) != expected:
            problems.append("#%s shows %r, the trace says %r" % (ident, shown(ident), expected))
    bars = len(by_class(nodes, "energy-bar"))
    if bars != (1 if step["motion_energy_left"] is None else 2):
        problems.append("%d energy bars for motion %r" % (bars, step["motion_energy_left"]))
    return problems


def check_names(nodes, trace, k, r, c):
    problems = []
    step, env = trace["steps"][k], trace["environment"]
    tip = [n.text() for n in by_class(nodes, "tip-line")]
    chain = " \u2192 ".join(pretty(s) for s in env[r][c])
    if not any(t.startswith("hidden truth: " + chain) for t in tip):
        problems.append("hover on [%d, %d] does not show the chain %r: %r" % (r, c, chain, tip))
    m = step["knowledge"][r][c]
    seen = "knowledge: " + (pretty(m["symbol"]) + " (level %d)" % m["level"] if m["symbol"] is not None
                            else "unobserved (root, level %d)" % m["level"])
    if seen not in tip:
        problems.append("hover on [%d, %d] does not show %r: %r" % (r, c, seen, tip))
    texts = {(int(n.attrs["data-row"]), int(n.attrs["data-col"])): n.text() for n in by_class(nodes, "knowledge")}
    for i, row in enumerate(step["knowledge"]):
        for j, cell in enumerate(row):
            want = "blocked" if cell is None else pretty(cell["symbol"])
            if texts.get((i, j)) != want:
                problems.append("cell [%d, %d] shows %r, the trace's knowledge is %r" % (i, j, texts.get((i, j)), want))
    keys = [n.text() for n in by_class(nodes, "key-text")]
    for name in trace["targets"]:
        if not any(t.startswith(pretty(name) + ": reward ") for t in keys):
            problems.append("the key does not name target %r" % name)
    served = [n.text() for n in by_class(nodes, "serviced-item")]
    wanted = [pretty(s["serviced"]["symbol"]) for s in trace["steps"][:k + 1] if s["serviced"]]
    if len(served) != len(wanted) or any(w not in t for w, t in zip(wanted, served)):
        problems.append("serviced list %r, want the names %r" % (served, wanted))
    title = by_id(nodes, "title").text()
    if step["serviced"] and "serviced " + pretty(step["serviced"]["symbol"]) + " (+" not in title:
        problems.append("title %r does not name the serviced %r" % (title, step["serviced"]["symbol"]))
    policy = by_id(nodes, "policy")
    want_policy = trace.get("policy", {}).get("name")
    if (None if policy is None else policy.text()) != want_policy:
        problems.append("policy shown %r, the trace says %r" % (policy and policy.text(), want_policy))
    return problems


def main(argv):
    if len(argv) == 3 and argv[1] == "pick":
        with open(argv[2], encoding="utf-8") as f:
            print("%d %d %d" % pick(json.load(f)))
        return 0
    if len(argv) == 3 and argv[1] == "safe":
        problems = check_safe(parse(argv[2]))
    elif len(argv) == 7 and argv[1] == "step":
        nodes = parse(argv[2])
        with open(argv[3], encoding="utf-8") as f:
            trace = json.load(f)
        k, r, c = int(argv[4]), int(argv[5]), int(argv[6])
        problems = check_safe(nodes) + check_energies(nodes, trace["steps"][k]) + check_names(nodes, trace, k, r, c)
    else:
        print(__doc__, file=sys.stderr)
        return 2
    for p in problems:
        print("check_replay_dom: " + p, file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
