#!/usr/bin/env python3
"""Labels the bundled scenario families with the reference implementation's effort closed forms.

For every member of domains/{serving,pouring,handover}/*.irsp this script evaluates the closed
forms of shared/reference/reference-implementation.md §3.4 (the effort of the plan breadth-first
search finds without and with the auxiliary object), labels the member 1 when the auxiliary
lowers the effort (ETT = counterfactual - direct < 0, ties give 0, as in the reference), and
measures the starter rules of rules/*.irs on those labels: a rule's support is the number of
members it matches, its confidence the fraction of those members whose label agrees with its
verdict. It also decides every member with "the matching rule of highest confidence wins, no match
means avoid" and reports the members decided wrongly.

Scene coordinates are not duplicated here: the script reads the `param` and `body` items of the
family files with a small evaluator for the problem language's expressions, so it always measures
the files as they are. Two numbers come from the reference study instead, because they are
forward kinematics: the start position of the PR2's gripper pr2R (relative to its base) and of the
Panda's gripper marker (§2.1). The starter rules are mirrored below as Python predicates; keep
them in step with rules/*.irs.

Usage: python3 benches/reference_labels.py [--members] [--root DIR]
Standard library only.
"""

import argparse
import itertools
import math
import os
import re
import sys

# Forward kinematics results from reference-implementation.md §2.1 (derived there in rai and
# reproduced by the joint chains of the family files): pr2R relative to a PR2 base standing at the
# origin with heading 90°, and the Panda's gripper marker in the handover scene.
PR2R_OFFSET = (0.2594, 0.4841, 0.9889 - 0.05)
PANDA_GRIPPER = (2.2101, 0.0, 1.4552)


# ---------------------------------------------------------------------------------------------
# A small reader for the problem language: enough for `param`, `body` and `robot ... base`.
# ---------------------------------------------------------------------------------------------

TOKEN = re.compile(
    r"(?P<ws>[ \t\r\n]+)|(?P<comment>#[^\n]*)"
    r"|(?P<num>[0-9]+(?:\.[0-9]+)?(?:[eE][+-]?[0-9]+)?)"
    r"|(?P<ident>[A-Za-z_][A-Za-z0-9_]*(?:-[A-Za-z][A-Za-z0-9_]*)*)"
    r"|(?P<punct>\.\.|[()\[\]{},:.=+\-*/])"
)
ITEM_KEYWORDS = {"param", "object", "init", "goal", "body", "robot"}


def tokenize(text):
    """Returns (kind, text, adjacent, line_start) tuples; `adjacent` means no space before."""
    tokens = []
    pos = 0
    prev_end = -1
    line_start = True
    while pos < len(text):
        match = TOKEN.match(text, pos)
        if match is None:
            raise SyntaxError(f"unexpected character {text[pos]!r} at offset {pos}")
        kind = match.lastgroup
        if kind in ("ws", "comment"):
            if "\n" in match.group():
                line_start = True
        else:
            tokens.append((kind, match.group(), match.start() == prev_end, line_start))
            line_start = False
            prev_end = match.end()
        pos = match.end()
    return tokens


def split_items(tokens):
    """Splits a file's tokens into items: an item keyword first on a line, not followed by `(`."""
    items = []
    for index, token in enumerate(tokens):
        following = tokens[index + 1][1] if index + 1 < len(tokens) else ""
        if token[3] and token[1] in ITEM_KEYWORDS and following != "(":
            items.append([])
        if items:
            items[-1].append(token)
    return items


class Parser:
    """Recursive descent over one item's tokens, producing expression trees as tuples."""

    def __init__(self, tokens):
        self.tokens = tokens
        self.pos = 0

    def peek(self, offset=0):
        index = self.pos + offset
        return self.tokens[index] if index < len(self.tokens) else ("eof", "", False, False)

    def next(self):
        token = self.peek()
        self.pos += 1
        return token

    def expect(self, text):
        token = self.next()
        if token[1] != text:
            raise SyntaxError(f"expected {text!r}, found {token[1]!r}")
        return token

    def accept(self, text):
        if self.peek()[1] == text:
            self.pos += 1
            return True
        return False

    def expr(self):
        left = self.product()
        while self.peek()[1] in ("+", "-"):
            op = self.next()[1]
            left = ("bin", op, left, self.product())
        return left

    def product(self):
        left = self.unary()
        while self.peek()[1] in ("*", "/"):
            op = self.next()[1]
            left = ("bin", op, left, self.unary())
        return left

    def unary(self):
        if self.accept("-"):
            return ("neg", self.unary())
        return self.postfix()

    def postfix(self):
        node = self.atom()
        while True:
            if self.peek()[1] == "." and self.peek(1)[0] == "num":
                self.next()
                node = ("field", node, int(self.next()[1]))
            elif self.accept("["):
                index = self.expr()
                self.expect("]")
                node = ("index", node, index)
            else:
                return node

    def atom(self):
        token = self.peek()
        if token[0] == "num":
            self.next()
            text = token[1]
            return ("num", int(text) if re.fullmatch(r"[0-9]+", text) else float(text))
        if token[1] == "(":
            self.next()
            items = [self.expr()]
            while self.accept(","):
                items.append(self.expr())
            self.expect(")")
            return items[0] if len(items) == 1 else ("tuple", items)
        if token[0] == "ident" and self.peek(1)[1] == "(" and self.peek(1)[2]:
            name = self.next()[1]
            self.next()
            args = [self.expr()]
            while self.accept(","):
                args.append(self.expr())
            self.expect(")")
            return ("call", name, args)
        return self.name()

    def name(self):
        parts = []
        while True:
            token = self.peek()
            if parts and not token[2]:
                break
            if token[1] == "{":
                self.next()
                parts.append(("expr", self.expr()))
                self.expect("}")
            elif token[0] in ("ident", "num") and (parts or token[0] == "ident"):
                self.next()
                parts.append(("lit", token[1]))
            else:
                break
        if not parts:
            raise SyntaxError(f"expected an expression, found {self.peek()[1]!r}")
        return ("name", parts)

    def comprehensions(self):
        comps = []
        while self.accept("for"):
            var = self.next()[1]
            self.expect("in")
            low = self.expr()
            self.expect("..")
            comps.append((var, low, self.expr()))
        return comps


def evaluate(node, env):
    kind = node[0]
    if kind == "num":
        return node[1]
    if kind == "tuple":
        return tuple(evaluate(item, env) for item in node[1])
    if kind == "neg":
        return -evaluate(node[1], env)
    if kind == "bin":
        left, right = evaluate(node[2], env), evaluate(node[3], env)
        return {"+": left + right, "-": left - right, "*": left * right}.get(node[1]) \
            if node[1] != "/" else left / right
    if kind == "field":
        return evaluate(node[1], env)[node[2]]
    if kind == "index":
        return evaluate(node[1], env)[evaluate(node[2], env)]
    if kind == "call":
        if node[1] == "len":
            return len(evaluate(node[2][0], env))
        raise ValueError(f"unknown function {node[1]}")
    if kind == "name":
        parts = node[1]
        if len(parts) == 1 and parts[0][0] == "lit":
            return env.get(parts[0][1], parts[0][1])
        return "".join(part[1] if part[0] == "lit" else str(evaluate(part[1], env)) for part in parts)
    raise ValueError(f"unknown expression {kind}")


def expand(comps, env):
    """Yields one environment per binding of nested inclusive `for` clauses."""
    if not comps:
        yield env
        return
    var, low, high = comps[0]
    for value in range(evaluate(low, env), evaluate(high, env) + 1):
        yield from expand(comps[1:], {**env, var: value})


class Family:
    """The params, bodies and robot bases of one problem file."""

    def __init__(self, path):
        self.params = []   # (name, [(label, value)])
        self.bodies = []   # (name node, at node, on node or None, comps)
        self.bases = {}    # robot name -> (at node, yaw node or None)
        with open(path, encoding="utf-8") as file:
            items = split_items(tokenize(file.read()))
        for item in items:
            parser = Parser(item)
            keyword = parser.next()[1]
            if keyword == "param":
                self.params.append(self.param(parser))
            elif keyword == "body":
                self.bodies.append(self.body(parser))
            elif keyword == "robot":
                name = parser.next()[1]
                while parser.peek()[0] != "eof":
                    if parser.next()[1] == "base" and parser.peek()[1] in ("planar", "fixed"):
                        parser.next()
                        parser.expect("at")
                        at = parser.expr()
                        yaw = parser.expr() if parser.accept("yaw") else None
                        self.bases[name] = (at, yaw)

    @staticmethod
    def param(parser):
        name = parser.next()[1]
        parser.expect("in")
        if not parser.accept("["):
            low = evaluate(parser.expr(), {})
            parser.expect("..")
            high = evaluate(parser.expr(), {})
            return name, [(str(value), value) for value in range(low, high + 1)]
        values = []
        while True:
            label = None
            if parser.peek()[0] == "ident" and parser.peek(1)[1] == "=":
                label = parser.next()[1]
                parser.next()
            value = evaluate(parser.expr(), {})
            if label is None:
                label = str(value) if isinstance(value, (int, float, str)) else str(len(values))
            values.append((label, value))
            if not parser.accept(","):
                break
        parser.expect("]")
        return name, values

    @staticmethod
    def body(parser):
        name = parser.name()
        parser.expect(":")
        parser.atom()  # the shape: not needed for positions
        parser.expect("at")
        at = parser.expr()
        if parser.accept("yaw"):
            parser.expr()
        on = parser.expr() if parser.accept("on") else None
        return name, at, on, parser.comprehensions()

    def members(self):
        """Yields (member name, {body: (position, support)}, env) in declaration order."""
        names = [name for name, _ in self.params]
        for combo in itertools.product(*(values for _, values in self.params)):
            env = {name: value for name, (_, value) in zip(names, combo)}
            member = ",".join(f"{name}={label}" for name, (label, _) in zip(names, combo))
            bodies = {}
            for name, at, on, comps in self.bodies:
                for local in expand(comps, env):
                    support = evaluate(on, local) if on is not None else None
                    bodies[evaluate(name, local)] = (evaluate(at, local), support)
            yield member, bodies, env


def d2(a, b):
    return math.dist(a, b)


def d1(a, b):
    return sum(abs(x - y) for x, y in zip(a, b))


def numbered(bodies, prefix):
    """Bodies named prefix0, prefix1, ... in index order (the order BFS tries them)."""
    found = sorted((int(name[len(prefix):]), name) for name in bodies if re.fullmatch(prefix + r"[0-9]+", name))
    return [bodies[name] for _, name in found]


def pr2r(family, env):
    at, _ = family.bases["pr2"]
    base = evaluate(at, env)
    return tuple(b + o for b, o in zip(base, PR2R_OFFSET))


# ---------------------------------------------------------------------------------------------
# The closed forms of reference-implementation.md §3.4 (natural object order)
# ---------------------------------------------------------------------------------------------

def serving_ett(family, bodies, env):
    objects = [pos for pos, _ in numbered(bodies, "obj")]
    goal = bodies[env["goal_at"][0]][0]
    tray = bodies["tray"][0]
    robot = pr2r(family, env)
    chain = d2(robot, objects[-1]) + sum(d2(objects[i + 1], objects[i]) for i in range(len(objects) - 1))
    direct = sum(d2(o, goal) for o in objects) + chain
    with_tray = d2(tray, goal) + d2(robot, tray) + sum(d2(o, tray) for o in objects) + d2(tray, objects[-1]) \
        + sum(d2(objects[i + 1], objects[i]) for i in range(len(objects) - 1))
    return with_tray - direct


def pouring_ett(family, bodies, env):
    glasses = [pos for pos, _ in numbered(bodies, "glass")]
    source = bodies["water_source"][0]
    pitcher = bodies["pitcher"][0]
    robot = pr2r(family, env)
    direct = d2(robot, source) + d2(source, glasses[0]) + 2 * sum(d2(source, g) for g in glasses[1:])
    with_pitcher = d2(robot, glasses[-1]) + sum(d2(glasses[i + 1], glasses[i]) for i in range(len(glasses) - 1)) \
        + d2(glasses[0], pitcher) + 2 * d2(pitcher, source)
    return with_pitcher - direct


# The reference's handover position typos (§2.4): the first object of entries 7..10 at relative
# {2, 0} on table_north and of entry 11 at {-2, 0} on table_south. The family file fixes them;
# --reference-typos puts them back to reproduce the reference's labels.
HANDOVER_TYPOS = {"nnn": (0, -0.5, 0.75), "nne": (0, -0.5, 0.75), "nns": (0, -0.5, 0.75),
                  "nss": (0, -0.5, 0.75), "sss": (0, 0.5, 0.75)}


def handover_ett(family, bodies, env, typos=False, label=""):
    objects = [pos for pos, _ in numbered(bodies, "obj")]
    if typos and label in HANDOVER_TYPOS:
        objects[0] = HANDOVER_TYPOS[label]
    zone = bodies["table_panda"][0]
    goal = bodies["goal_area"][0]
    helper_travel = 0.5 * d2(PANDA_GRIPPER, goal)
    return sum(helper_travel + d1(o, zone) - d1(o, goal) for o in objects)


# ---------------------------------------------------------------------------------------------
# The starter rules of rules/*.irs, mirrored: (name, verdict, predicate over a member's facts).
# A member's facts: `on` maps every object to the surface it starts on, `goal` names the goal
# surface, `n` counts the goal objects.
# ---------------------------------------------------------------------------------------------

def count_on(facts, surface, prefix):
    return sum(1 for obj, where in facts["on"].items() if obj.startswith(prefix) and where == surface)


RULES = {
    "serving": [
        ("close_goal", "avoid", lambda f: f["goal"] == "kitchen_counter_goal"),
        ("tray_far_from_items", "avoid", lambda f: f["on"]["tray"] == "dining_table"),
        ("single_item", "avoid", lambda f: f["n"] == 1),
        ("far_goal", "use", lambda f: f["goal"] == "dining_goal"),
        ("far_goal_tray_near", "use",
         lambda f: f["goal"] == "dining_goal" and f["on"]["tray"] != "dining_table"
         and count_on(f, "kitchen_counter", "obj") >= 2),
        ("kitchen_goal_tray_beside", "use",
         lambda f: f["goal"] == "kitchen_goal" and f["on"]["tray"] == "kitchen_table" and f["n"] >= 4),
    ],
    "pouring": [
        ("single_glass", "avoid", lambda f: f["n"] == 1),
        ("two_glasses", "avoid", lambda f: f["n"] == 2),
        ("two_glasses_on_table_3", "use", lambda f: f["n"] == 2 and count_on(f, "table_3", "glass") == 2),
        ("two_glasses_jug_on_table_1", "use",
         lambda f: f["n"] == 2 and f["on"]["pitcher"] == "table_1" and count_on(f, "table_1", "glass") >= 1
         and count_on(f, "table_2", "glass") == 0),
        ("two_glasses_jug_on_table_2", "use",
         lambda f: f["n"] == 2 and f["on"]["pitcher"] == "table_2" and count_on(f, "table_2", "glass") >= 1
         and count_on(f, "table_1", "glass") == 0),
        ("three_glasses", "use", lambda f: f["n"] == 3),
        ("three_glasses_split_jug_away", "avoid",
         lambda f: f["n"] == 3 and count_on(f, "table_1", "glass") >= 1 and count_on(f, "table_2", "glass") >= 1
         and f["on"]["pitcher"] != "table_1"),
        ("many_glasses", "use", lambda f: f["n"] >= 4),
    ],
    "handover": [
        ("item_on_north_table", "avoid", lambda f: count_on(f, "table_north", "obj") >= 1),
        ("no_item_on_north_table", "use", lambda f: count_on(f, "table_north", "obj") == 0),
        ("first_item_on_south_table", "use", lambda f: f["on"].get("obj0") == "table_south"),
    ],
}


def facts_of(task, bodies, env):
    on = {name: support for name, (_, support) in bodies.items() if support is not None}
    if task == "serving":
        return {"on": on, "goal": env["goal_at"][0], "n": len(numbered(bodies, "obj"))}
    if task == "pouring":
        return {"on": on, "goal": None, "n": len(numbered(bodies, "glass"))}
    return {"on": on, "goal": "goal_area", "n": len(numbered(bodies, "obj"))}


def measure(task, rows, rules):
    """Prints support and confidence per rule and the members the rule set decides wrongly."""
    print(f"  rules ({len(rules)}):")
    measured = []
    for name, verdict, predicate in rules:
        matched = [row for row in rows if predicate(row["facts"])]
        agree = sum(1 for row in matched if row["label"] == (1 if verdict == "use" else 0))
        confidence = agree / len(matched) if matched else 0.0
        measured.append((name, verdict, predicate, confidence))
        print(f"    {name:28} {verdict:5} support {len(matched):3}  confidence {confidence:.4f}"
              f"  ({agree}/{len(matched)})")
    wrong = []
    ties = []
    for row in rows:
        matching = [(conf, verdict, name) for name, verdict, predicate, conf in measured if predicate(row["facts"])]
        if not matching:
            decision = 0
        else:
            best = max(conf for conf, _, _ in matching)
            verdicts = {verdict for conf, verdict, _ in matching if conf == best}
            if len(verdicts) > 1:
                ties.append(row["member"])
            decision = 1 if "use" in verdicts and len(verdicts) == 1 else 0
        if decision != row["label"]:
            wrong.append(row["member"])
    print(f"  decided by the rules: {len(rows) - len(wrong)}/{len(rows)} correct"
          + (f", wrong: {', '.join(wrong)}" if wrong else "")
          + (f"; ties between use and avoid: {', '.join(ties)}" if ties else ""))


def report(task, rows, show_members):
    ones = [row for row in rows if row["label"] == 1]
    print(f"  members {len(rows)}: label 1 {len(ones)}, label 0 {len(rows) - len(ones)}")
    if show_members:
        for row in rows:
            print(f"    {row['label']}  ETT {row['ett']:+8.3f}  {row['member']}")
    else:
        for label in (1, 0):
            listed = [row["member"] for row in rows if row["label"] == label]
            print(f"  label {label}: {', '.join(listed)}")


def main():
    arguments = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    arguments.add_argument("--members", action="store_true", help="print every member with its ETT")
    arguments.add_argument("--root", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    options = arguments.parse_args()

    ett_of = {"serving": serving_ett, "pouring": pouring_ett, "handover": handover_ett}
    for task in ("serving", "pouring", "handover"):
        family = Family(os.path.join(options.root, "domains", task, f"{task}.irsp"))
        rows = []
        for member, bodies, env in family.members():
            ett = ett_of[task](family, bodies, env)
            rows.append({"member": member, "ett": ett, "label": 1 if ett < 0 else 0,
                         "facts": facts_of(task, bodies, env), "env": env, "bodies": bodies})
        print(f"{task}:")
        report(task, rows, options.members)
        if task == "pouring":
            pouring_reference_subset(rows)
        if task == "handover":
            typo_labels = []
            for row in rows:
                label = row["member"].split("=", 1)[1]
                typo_labels.append(1 if handover_ett(family, row["bodies"], row["env"], True, label) < 0 else 0)
            ones = sum(typo_labels)
            flipped = [row["member"] for row, typo in zip(rows, typo_labels) if typo != row["label"]]
            print(f"  with the reference's position typos: label 1 {ones}, label 0 {len(rows) - ones}"
                  f" (differs for {', '.join(flipped) or 'none'})")
        measure(task, rows, RULES[task])
    return 0


def pouring_reference_subset(rows):
    """Counts labels on the reference's 153 runs: our 165 members less `t1333` and four size-5
    multisets the study does not name, plus `t11223` a second time."""
    def size(row):
        return len(row["member"].split(",")[0].split("=")[1]) - 1
    base = [row for row in rows if not row["member"].startswith("glasses_at=t1333,")]
    small = [row for row in base if size(row) < 5]
    five = [row for row in base if size(row) == 5]
    duplicate = [row for row in rows if row["member"].startswith("glasses_at=t11223,")]
    five_labels = {row["label"] for row in five}
    ones_small = sum(row["label"] for row in small) + sum(row["label"] for row in duplicate)
    runs = len(small) + 17 * 3 + len(duplicate)
    if len(five_labels) == 1:
        ones = ones_small + (17 * 3 if 1 in five_labels else 0)
        print(f"  on the reference's {runs} runs: label 1 {ones}, label 0 {runs - ones}"
              f" (every size-5 member has label {five_labels.pop()}, so the four missing size-5"
              f" multisets do not matter)")
    else:
        ones_five = sorted(row["label"] for row in five)
        low = ones_small + sum(ones_five[:51])
        high = ones_small + sum(ones_five[-51:])
        print(f"  on the reference's {runs} runs: label 1 between {low} and {high}"
              f" (depends on which four size-5 multisets the reference lacks)")


if __name__ == "__main__":
    sys.exit(main())
