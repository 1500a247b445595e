//! Diagnostic codes of name and type resolution (E01xx domain, E02xx rules, E03xx problems).
//!
//! Name-resolution codes (unknown type, predicate or name, arity and argument type mismatch,
//! contradictory condition) are reported wherever the name occurs: in the domain, in a rule file
//! or in a problem file. They are E01xx because they resolve against the domain's vocabulary.

use crate::diag::{Code, Severity};

pub static UNKNOWN_TYPE: Code = Code {
    code: "E0101",
    name: "unknown-type",
    severity: Severity::Error,
    summary: "a type name that the domain does not declare",
    why: "every parameter, variable, constant and object has a type from the domain's type DAG; an undeclared type cannot be checked or grounded",
    example: "domain d\ntype item\npredicate on(s: surfce, o: item)",
    fix: "declare the type with `type surface`, or correct the spelling",
};

pub static UNKNOWN_PREDICATE: Code = Code {
    code: "E0102",
    name: "unknown-predicate",
    severity: Severity::Error,
    summary: "an atom names a predicate that the domain does not declare",
    why: "the planner and the rule evaluator only know the declared predicates; an atom over an unknown one can never hold",
    example: "domain d\ntype item\npredicate held(o: item)\naction drop(o: item)\n  pre holdng(o)",
    fix: "declare the predicate, or correct the spelling (`held`)",
};

pub static UNKNOWN_NAME: Code = Code {
    code: "E0103",
    name: "unknown-name",
    severity: Severity::Error,
    summary: "an argument is neither a variable in scope, a domain constant nor a declared object",
    why: "a name that refers to nothing makes the atom meaningless; usually it is a misspelt parameter",
    example: "domain d\ntype item\npredicate held(o: item)\naction drop(o: item)\n  pre held(p)",
    fix: "use a parameter, a quantified variable, a constant or an object the problems declare",
};

pub static UNKNOWN_ACTION: Code = Code {
    code: "E0104",
    name: "unknown-action",
    severity: Severity::Error,
    summary: "an auxiliary's `using` or `share` clause names an action the domain does not declare",
    why: "the preparing sub-problem and the responsibility split are built from these actions; an unknown action cannot be planned with",
    example: "domain d\ntype tray\npredicate loaded(t: tray)\nauxiliary tray(t: tray)\n  prepare loaded(t)\n  share cary",
    fix: "name a declared action, or correct the spelling",
};

pub static ARITY_MISMATCH: Code = Code {
    code: "E0105",
    name: "arity-mismatch",
    severity: Severity::Error,
    summary: "an atom or motion constraint has the wrong number of arguments",
    why: "arguments are matched to parameters by position; a missing or extra argument has no meaning",
    example: "domain d\ntype item\npredicate held(o: item)\naction drop(o: item)\n  pre held(o, o)",
    fix: "pass exactly as many arguments as the predicate declares parameters",
};

pub static ARGUMENT_TYPE_MISMATCH: Code = Code {
    code: "E0106",
    name: "argument-type-mismatch",
    severity: Severity::Error,
    summary: "an argument's type is not a subtype of the parameter's type",
    why: "a fact over an object of the wrong type can never be produced by a well-typed action; the mistake is usually swapped arguments",
    example: "domain d\ntype item\ntype surface\npredicate on(s: surface, o: item)\naction put(s: surface, o: item)\n  eff on(o, s)",
    fix: "swap the arguments, or declare the argument's type as a subtype of the parameter's type",
};

pub static DUPLICATE_DECLARATION: Code = Code {
    code: "E0107",
    name: "duplicate-declaration",
    severity: Severity::Error,
    summary: "a domain declares the same type, constant, predicate, action, auxiliary or parameter name twice",
    why: "names are looked up by their spelling; two declarations of one name make every use ambiguous",
    example: "domain d\ntype item\ntype item",
    fix: "remove or rename one of the declarations",
};

pub static TYPE_CYCLE: Code = Code {
    code: "E0108",
    name: "type-cycle",
    severity: Severity::Error,
    summary: "a type is, through its supertypes, a supertype of itself",
    why: "types form a directed acyclic graph under the implicit root `object`; a cycle makes subtyping meaningless",
    example: "domain d\ntype a: b\ntype b: a",
    fix: "remove one supertype edge of the cycle",
};

pub static QUALIFIER_NOT_ALLOWED: Code = Code {
    code: "E0109",
    name: "qualifier-not-allowed",
    severity: Severity::Error,
    summary: "an `init` or `goal` qualifier in an action precondition or effect",
    why: "actions are about the current state; `init` and `goal` only make sense in sub-goals and rule conditions",
    example: "domain d\ntype item\npredicate held(o: item)\naction drop(o: item)\n  pre init held(o)",
    fix: "drop the qualifier: `pre held(o)`",
};

pub static WILDCARD_IN_ADD: Code = Code {
    code: "E0110",
    name: "wildcard-in-add-effect",
    severity: Severity::Error,
    summary: "an add effect has a `_` argument",
    why: "a wildcard matches any object, so a delete can remove every matching fact, but an add must name the one fact it makes true",
    example: "domain d\ntype item\ntype surface\npredicate on(s: surface, o: item)\naction put(s: surface, o: item)\n  eff on(_, o)",
    fix: "name the argument with a parameter, or quantify: `forall s: surface: on(s, o)`",
};

pub static CONTRADICTORY_CONDITION: Code = Code {
    code: "E0111",
    name: "contradictory-condition",
    severity: Severity::Error,
    summary: "a conjunction requires both an atom and its negation, or both `x = y` and `x != y`",
    why: "such a condition can never hold, so the action never fires, the sub-goal is unreachable or the rule never matches",
    example: "domain d\ntype item\npredicate held(o: item)\naction drop(o: item)\n  pre held(o) and not held(o)",
    fix: "remove one of the two contradictory conjuncts",
};

pub static INVALID_MOTION_CONSTRAINT: Code = Code {
    code: "E0112",
    name: "invalid-motion-constraint",
    severity: Severity::Error,
    summary: "a motion constraint outside the closed set, or with an argument that is not a parameter of the action",
    why: "the motion planner implements exactly `grasp`, `release`, `rest-on`, `reach`, `pour` and `hand-over`, each over the action's own parameters",
    example: "domain d\ntype gripper\ntype item\naction pick(g: gripper, o: item)\n  motion grab(g, o)",
    fix: "use one of `grasp`, `release`, `rest-on`, `reach`, `pour`, `hand-over` with the action's parameters",
};

pub static UNKNOWN_EFFORT_ROLE: Code = Code {
    code: "E0113",
    name: "unknown-effort-role",
    severity: Severity::Error,
    summary: "an action's `effort` clause names a role the reference effort does not know",
    why: "the reference effort charges each step by its action's role (docs/reference/effort.md); an unknown role would silently charge nothing",
    example: "domain d\ntype gripper\ntype item\naction pick(g: gripper, o: item)\n  effort pik",
    fix: "use one of `carry`, `place`, `give`, `pick`, `reach`, `fill`, `pour`, `hand`, or remove the clause",
};

pub static UNKNOWN_AUXILIARY: Code = Code {
    code: "E0201",
    name: "unknown-auxiliary",
    severity: Severity::Error,
    summary: "a rule decides about an auxiliary object the domain does not declare",
    why: "rules decide whether to use a declared auxiliary; a rule about anything else can never apply",
    example: "rules r for serving\nrule a: use trey\n  when init on(kitchen_counter, _)",
    fix: "name an `auxiliary` of the domain, or correct the spelling",
};

pub static CONFIDENCE_OUT_OF_RANGE: Code = Code {
    code: "E0202",
    name: "confidence-out-of-range",
    severity: Severity::Error,
    summary: "a rule's confidence is outside [0, 1]",
    why: "confidence is a probability; the decision picks the matching rule with the highest one, so values outside [0, 1] distort it",
    example: "rules r for serving\nrule a: use tray\n  when init on(kitchen_counter, _)\n  confidence 1.5",
    fix: "write a confidence between 0 and 1",
};

pub static UNQUALIFIED_ATOM_IN_RULE: Code = Code {
    code: "E0203",
    name: "unqualified-atom-in-rule",
    severity: Severity::Error,
    summary: "a rule condition has a bare atom without `init` or `goal`",
    why: "a rule is evaluated before planning, on the initial state and the goal; a bare atom does not say which one it asks about",
    example: "rules r for serving\nrule a: use tray\n  when on(kitchen_counter, _)",
    fix: "write `init on(kitchen_counter, _)` or `goal on(kitchen_counter, _)`",
};

pub static INVALID_SUPPORT: Code = Code {
    code: "E0204",
    name: "invalid-support",
    severity: Severity::Error,
    summary: "a rule's support is not a non-negative integer",
    why: "support counts the training rows a rule covers; a fraction or a negative count has no meaning",
    example: "rules r for serving\nrule a: use tray\n  when init on(kitchen_counter, _)\n  support 2.5",
    fix: "write a whole number such as `support 41`",
};

pub static DUPLICATE_RULE: Code = Code {
    code: "E0205",
    name: "duplicate-rule",
    severity: Severity::Error,
    summary: "two rules of one unit have the same name",
    why: "rule names identify the rule that decided in explanations and in learned rule sets; a repeated name is ambiguous",
    example: "rules r for serving\nrule a: use tray\n  when true\nrule a: avoid tray\n  when true",
    fix: "rename one of the rules",
};

pub static WEIGHT_WITHOUT_VOTE: Code = Code {
    code: "E0207",
    name: "weight-without-vote",
    severity: Severity::Error,
    summary: "a rule states a `weight` in a file that does not decide by vote",
    why: "weights are votes: only `decide by vote bias B` adds them up; under the default `decide by confidence` a weight would be silently ignored",
    example: "rules r for serving\nrule a: use tray\n  when init on(kitchen_counter, _)\n  weight 0.5",
    fix: "add `decide by vote bias 0` below the header, or remove the weight",
};

pub static MISSING_WEIGHT: Code = Code {
    code: "E0208",
    name: "missing-weight",
    severity: Severity::Error,
    summary: "a rule of a file that decides by vote states no `weight`",
    why: "under `decide by vote` a rule decides only through its weight; a rule without one would match and change nothing",
    example: "rules r for serving\n  decide by vote bias 0\nrule a: use tray\n  when init on(kitchen_counter, _)",
    fix: "give the rule a weight (positive for `use`, negative for `avoid`), or remove it",
};

pub static WEIGHT_AGAINST_VERDICT: Code = Code {
    code: "E0209",
    name: "weight-against-verdict",
    severity: Severity::Error,
    summary: "a rule's weight does not point the way its verdict says",
    why: "a `use` rule's weight must be above 0 and an `avoid` rule's below 0: a rule that says `use` but votes against it misleads every reader of the file and of its explanations",
    example: "rules r for serving\n  decide by vote bias 0\nrule a: use tray\n  when init on(kitchen_counter, _)\n  weight -0.5",
    fix: "flip the verdict or the weight's sign; remove a rule of weight 0, which decides nothing",
};

pub static MIXED_DECISION_MODES: Code = Code {
    code: "E0210",
    name: "mixed-decision-modes",
    severity: Severity::Error,
    summary: "rule files of one unit decide in different modes",
    why: "the rules of all files about an auxiliary decide together; a highest-confidence choice and a weighted vote cannot be combined into one decision",
    example: "rules a for serving\n  decide by vote bias 0\nrule x: use tray\n  when true\n  weight 1\n#- b.irs\nrules b for serving\nrule y: avoid tray\n  when true",
    fix: "pass rule files of one mode together, or state the same `decide by` in each",
};

pub static UNKNOWN_PARAMETER: Code = Code {
    code: "E0301",
    name: "unknown-parameter",
    severity: Severity::Error,
    summary: "a name is used where a number or tuple is required, but it is neither a loop variable nor a parameter",
    why: "arithmetic, tuple fields, indexing and range bounds need a value; a plain name only stands for an object",
    example: "problem p for serving\nobject obj{i}: item for i in 0..m - 1",
    fix: "declare the parameter with `param m in 1..5`, or correct the spelling",
};

pub static EXPRESSION_TYPE_ERROR: Code = Code {
    code: "E0302",
    name: "expression-type-error",
    severity: Severity::Error,
    summary: "an expression of a problem file has the wrong kind of value: a name where a number or tuple is needed, a fraction where an integer is, or a number where a name is",
    why: "every member of a scenario family must evaluate to concrete objects, facts and poses; arithmetic needs numbers, range bounds and indices integers, positions `(x, y, z)`, and objects, facts and bodies names",
    example: "problem p for serving\nparam t in [(kitchen_counter, 1, 2)]\nobject cup{i}: item for i in 0..t.1 / 2",
    fix: "use integer range bounds, numbers where arithmetic is done and names where objects are named",
};

pub static UNKNOWN_OBJECT: Code = Code {
    code: "E0303",
    name: "unknown-object",
    severity: Severity::Error,
    summary: "a fact of a problem names an object that is neither declared by the problem nor a domain constant",
    why: "the initial state and the goal are facts over the member's objects; a fact over anything else cannot be planned with",
    example: "problem p for serving\nobject mug: item\ninit on(kitchen_countr, mug)",
    fix: "declare the object with `object NAME: TYPE`, or correct the spelling",
};

pub static DUPLICATE_OBJECT: Code = Code {
    code: "E0304",
    name: "duplicate-object",
    severity: Severity::Error,
    summary: "a problem declares the same object twice, or an object with the name of a domain constant",
    why: "objects are identified by name; a second declaration with the same name is ambiguous",
    example: "problem p for serving\nobject mug: item\nobject mug: item",
    fix: "rename one of the objects, or use a template `mug{i}` with a comprehension",
};

pub static DUPLICATE_PARAMETER: Code = Code {
    code: "E0305",
    name: "duplicate-parameter",
    severity: Severity::Error,
    summary: "a problem declares the same parameter twice",
    why: "scenario members are named by their parameters; two parameters with one name are ambiguous",
    example: "problem p for serving\nparam n in 1..3\nparam n in 1..5",
    fix: "remove or rename one of the parameters",
};

pub static SHAPE_DIMENSION_MISMATCH: Code = Code {
    code: "E0306",
    name: "shape-dimension-mismatch",
    severity: Severity::Error,
    summary: "a shape has the wrong number of dimensions for its kind",
    why: "the motion planner builds its collision model from the shapes: a `box` has three sizes, a `cylinder` a radius and a height, a `sphere` a radius; a dimension too many or too few is usually a shape of another kind",
    example: "problem p for serving\nbody mug: cylinder(0.04) at (0, 0, 0.8)",
    fix: "problem p for serving\nbody mug: cylinder(0.04, 0.1) at (0, 0, 0.8)",
};

pub static UNKNOWN_ALIAS_TARGET: Code = Code {
    code: "E0307",
    name: "unknown-alias-target",
    severity: Severity::Error,
    summary: "an `alias` names something that is neither an object nor a body of the member",
    why: "an alias renames an object or body in datasets and feature names; an alias of nothing renames nothing and is usually a misspelt name",
    example: "problem p for serving\nobject mug: item\nalias mugg as obj0",
    fix: "alias a declared object, domain constant or body, or correct the spelling",
};

pub static DUPLICATE_ALIAS: Code = Code {
    code: "E0308",
    name: "duplicate-alias",
    severity: Severity::Error,
    summary: "an object or body is given two aliases in one member",
    why: "datasets name every object by its alias; with two aliases its name in a feature would be ambiguous",
    example: "problem p for serving\nobject mug: item\nalias mug as obj0\nalias mug as obj1",
    fix: "remove one of the aliases, or check the comprehension ranges that produce them",
};

pub static SHARED_ALIAS: Code = Code {
    code: "E0309",
    name: "shared-alias",
    severity: Severity::Error,
    summary: "two objects or bodies are given the same alias in one member",
    why: "a feature such as `obj0 on table_south` must name exactly one object of the scene; an alias shared by two names cannot be mapped back",
    example: "problem p for serving\nobject mug: item\nobject cup: item\nalias mug as obj0\nalias cup as obj0",
    fix: "give every object or body its own alias",
};

pub static ALIAS_SHADOWS_NAME: Code = Code {
    code: "E0310",
    name: "alias-shadows-name",
    severity: Severity::Error,
    summary: "an alias is the own name of another object or body of the member",
    why: "feature names may use both names and aliases; an alias spelt like another object's name makes them ambiguous",
    example: "problem p for serving\nobject mug: item\nobject cup: item\nalias mug as cup",
    fix: "choose an alias that no object or body of the member is called",
};

pub static TUPLE_INDEX_OUT_OF_RANGE: Code = Code {
    code: "E0311",
    name: "tuple-index-out-of-range",
    severity: Severity::Error,
    summary: "a tuple field `.k` or index `[i]` is past the end of the tuple",
    why: "fields and indices are numbered from 0; a position the tuple does not have has no value, so the member cannot be built",
    example: "problem p for serving\nparam t in [(kitchen_counter, 1, 2)]\nobject x: item\ninit on(t.3, x)",
    fix: "use a position from 0 to the tuple's length minus 1, e.g. `t.0`",
};

pub static UNKNOWN_FUNCTION: Code = Code {
    code: "E0312",
    name: "unknown-function",
    severity: Severity::Error,
    summary: "an expression calls a function that is not built in",
    why: "problem files have one built-in function, `len`; any other call has no meaning",
    example: "problem p for serving\nparam t in [(1, 2)]\nobject x{i}: item for i in 0..size(t)",
    fix: "use `len(t)`",
};

pub static FUNCTION_ARITY_MISMATCH: Code = Code {
    code: "E0313",
    name: "function-arity-mismatch",
    severity: Severity::Error,
    summary: "a built-in function is called with the wrong number of arguments",
    why: "`len` takes exactly one tuple and counts its elements; with no or several arguments it is unclear what to count",
    example: "problem p for serving\nparam t in [(1, 2)]\nobject x{i}: item for i in 0..len(t, t)",
    fix: "pass one tuple: `len(t)`",
};

pub static DIVISION_BY_ZERO: Code = Code {
    code: "E0314",
    name: "division-by-zero",
    severity: Severity::Error,
    summary: "an expression of a problem file divides by zero",
    why: "a quotient by zero has no value, so the position, bound or dimension it computes does not exist",
    example: "problem p for serving\nparam k in 0..2\nbody mug: sphere(0.1 / k) at (0, 0, 0.8)",
    fix: "make sure the divisor cannot be 0 for any member, e.g. `param k in 1..2`",
};

pub static RANGE_TOO_LARGE: Code = Code {
    code: "E0315",
    name: "range-too-large",
    severity: Severity::Error,
    summary: "a parameter range or comprehension expands to more values than irs enumerates",
    why: "families and comprehensions are enumerated value by value; a range of more than 100,000 values is almost always a typo in a bound and would take too long to build",
    example: "problem p for serving\nparam n in 1..1000000",
    fix: "use a smaller range, e.g. `param n in 1..10`",
};

pub static UNKNOWN_SUPPORT_BODY: Code = Code {
    code: "E0316",
    name: "unknown-support-body",
    severity: Severity::Error,
    summary: "a body rests `on` a body the scene does not have",
    why: "`on` names the body a body stands on, which the motion planner keeps it in contact with; a body that does not exist is usually a misspelt name",
    example: "problem p for serving\nbody mug: cylinder(0.04, 0.1) at (0, 0, 0.8) on countr",
    fix: "name a body of the scene, or correct the spelling",
};

pub static UNKNOWN_BASE_KIND: Code = Code {
    code: "E0317",
    name: "unknown-base-kind",
    severity: Severity::Error,
    summary: "a robot's base is neither `planar` nor `fixed`",
    why: "the base kind says whether the motion planner may move the robot over the floor; another word has no meaning",
    example: "problem p for serving\nrobot r\n  base mobile at (0, 0, 0)",
    fix: "write `base planar at ...` or `base fixed at ...`",
};

pub static UNKNOWN_JOINT_KIND: Code = Code {
    code: "E0318",
    name: "unknown-joint-kind",
    severity: Severity::Error,
    summary: "a joint's kind is not `revolute`, `continuous`, `prismatic` or `fixed`",
    why: "the joint kind says how the joint moves its child link, which forward kinematics needs; these are URDF's kinds, where the bundled chains come from",
    example: "problem p for serving\nrobot r\n  base planar at (0, 0, 0)\n  joint j: sliding parent base",
    fix: "use `prismatic` for a sliding joint",
};

pub static UNKNOWN_PARENT_LINK: Code = Code {
    code: "E0319",
    name: "unknown-parent-link",
    severity: Severity::Error,
    summary: "a joint's parent is neither `base` nor a joint declared before it",
    why: "forward kinematics computes every link in one pass in declaration order, so a joint's parent link must come first; a later or unknown parent is usually an order mistake or a misspelling",
    example: "problem p for serving\nrobot r\n  base planar at (0, 0, 0)\n  joint elbow: revolute parent shoulder\n  joint shoulder: revolute parent base",
    fix: "declare the parent joint first, or correct the spelling",
};

pub static UNKNOWN_GRIPPER_LINK: Code = Code {
    code: "E0320",
    name: "unknown-gripper-link",
    severity: Severity::Error,
    summary: "a gripper sits on a link that is neither `base` nor a joint of the robot",
    why: "a gripper's pose is its link's pose composed with its own origin; a link the robot does not have has no pose",
    example: "problem p for serving\nrobot r\n  base planar at (0, 0, 0)\n  gripper hand on wrist",
    fix: "name `base` or a joint of the robot, or correct the spelling",
};

pub static UNKNOWN_START_JOINT: Code = Code {
    code: "E0321",
    name: "unknown-start-joint",
    severity: Severity::Error,
    summary: "a robot's `start` line names a joint the robot does not have",
    why: "the start configuration sets the listed joints and leaves the others at 0; a misspelt joint would leave the intended one at 0 silently",
    example: "problem p for serving\nrobot r\n  base planar at (0, 0, 0)\n  joint j: revolute parent base\n  start k = 0.5",
    fix: "name a joint of the robot, or correct the spelling",
};

pub static OBJECT_WITHOUT_BODY: Code = Code {
    code: "E0322",
    name: "object-without-body",
    severity: Severity::Error,
    summary: "a member with a scene has an object that no body or gripper is declared `of` and whose type is not `abstract`",
    why: "in a member with a scene every object is a thing with a pose unless its type is declared `abstract` (rooms, humans, locations): the reference effort measures objects at their bodies, `distance` reads them and the collision model needs their shapes, so an object without one would fail only once a plan names it; the tie is declared (`body of NAME`), never guessed from equal names",
    example: "problem p for serving\nobject tray: tray\nbody counter: box(1, 3, 0.1) at (3, 0, 0.6)",
    fix: "declare its body, `body of tray: box(0.4, 0.4, 0.04) at (2.9, -0.6, 0.67) on counter`, or, for a type whose objects have no pose, `abstract TYPE`",
};

pub static DUPLICATE_SCENE_NAME: Code = Code {
    code: "E0323",
    name: "duplicate-scene-name",
    severity: Severity::Error,
    summary: "two bodies, joints or grippers of a problem have the same name",
    why: "frames are named by their bare names (`irsc scene` keys its frames by them, a grasp names its gripper), so a body, a joint and a gripper share one namespace across all robots",
    example: "problem p for serving\nbody hand: box(0.1, 0.1, 0.1) at (0, 0, 1)\nrobot r\n  base fixed at (0, 0, 0)\n  gripper hand on base",
    fix: "give each its own name, e.g. `gripper r_hand on base`",
};

pub static UNKNOWN_TIED_OBJECT: Code = Code {
    code: "E0324",
    name: "unknown-tied-object",
    severity: Severity::Error,
    summary: "a body or gripper is declared `of` a name that is no object of the member",
    why: "`body NAME of OBJECT` and `gripper NAME of OBJECT` say which object the frame is: the effort, `distance` and the dataset's features find the object's pose through this tie, so a tie to an undeclared name is usually a misspelling and would leave the intended object without a body",
    example: "problem p for serving\nobject tray: tray\nbody of try: box(0.4, 0.4, 0.04) at (2.9, -0.6, 0.67)",
    fix: "name an object or domain constant, or correct the spelling; a body that is no object is written without `of`",
};

pub static OBJECT_WITH_TWO_BODIES: Code = Code {
    code: "E0325",
    name: "object-with-two-bodies",
    severity: Severity::Error,
    summary: "two bodies or grippers are declared `of` the same object",
    why: "an object has one pose, which the effort and `distance` read from its one body or gripper; with two, which one is meant would depend on declaration order",
    example: "problem p for serving\nobject tray: tray\nbody of tray: box(0.4, 0.4, 0.04) at (2.9, -0.6, 0.67)\nbody tray_rim of tray: box(0.4, 0.4, 0.01) at (2.9, -0.6, 0.7)",
    fix: "tie one frame to the object and write the other without `of` (a body that is no object)",
};

pub static BODY_OF_ABSTRACT_OBJECT: Code = Code {
    code: "E0326",
    name: "body-of-abstract-object",
    severity: Severity::Error,
    summary: "a body or gripper is declared `of` an object whose type is `abstract`",
    why: "`abstract TYPE` says that objects of the type (a room, a human) stand for no thing with a pose; giving one a body contradicts that, and which of the two is meant cannot be guessed",
    example: "problem p for serving\nabstract region\nobject goal: region\nbody of goal: box(0.3, 0.3, 0.04) at (3, 0, 0.67)",
    fix: "drop the `of` (the body is then scenery), or remove the type from `abstract`",
};

/// Every code this stage can report.
/// A parameter range with no value, so the family has no member.
pub static EMPTY_PARAMETER_RANGE: Code = Code {
    code: "W0301",
    name: "empty-parameter-range",
    severity: Severity::Warning,
    summary: "a parameter's range is empty, so the problem has no member",
    why: "A family's members are every combination of its parameters' values. A range whose \
          upper bound is below its lower bound (`1..0`) has no value, so the family has no member \
          at all and every command that plans it has nothing to do.",
    example: "problem serving for serving\n\nparam n in 5..1\nobject tray: tray",
    fix: "problem serving for serving\n\nparam n in 1..5\nobject tray: tray",
};

/// A rule file that declares no rule.
pub static EMPTY_RULE_FILE: Code = Code {
    code: "W0206",
    name: "empty-rule-file",
    severity: Severity::Warning,
    summary: "a rule file declares no rule",
    why: "A rule file's rules decide which auxiliary objects a plan uses. A file with only its \
          header decides nothing: `irsc plan --rules FILE` then behaves as without rules, which \
          is rarely what naming the file meant (rules commented out, or written into another file). \
          A file with syntax errors does not get it: its rules may be the ones that did not parse.",
    example: "rules starter for serving",
    fix: "rules starter for serving\n\nrule tray_for_many: use tray\n  when count(item) >= 3\n  confidence 0.9",
};

pub static ALL: &[&Code] = &[
    &EMPTY_RULE_FILE,
    &EMPTY_PARAMETER_RANGE,
    &UNKNOWN_TYPE,
    &UNKNOWN_PREDICATE,
    &UNKNOWN_NAME,
    &UNKNOWN_ACTION,
    &ARITY_MISMATCH,
    &ARGUMENT_TYPE_MISMATCH,
    &DUPLICATE_DECLARATION,
    &TYPE_CYCLE,
    &QUALIFIER_NOT_ALLOWED,
    &WILDCARD_IN_ADD,
    &CONTRADICTORY_CONDITION,
    &INVALID_MOTION_CONSTRAINT,
    &UNKNOWN_EFFORT_ROLE,
    &UNKNOWN_AUXILIARY,
    &CONFIDENCE_OUT_OF_RANGE,
    &UNQUALIFIED_ATOM_IN_RULE,
    &INVALID_SUPPORT,
    &DUPLICATE_RULE,
    &WEIGHT_WITHOUT_VOTE,
    &MISSING_WEIGHT,
    &WEIGHT_AGAINST_VERDICT,
    &MIXED_DECISION_MODES,
    &UNKNOWN_PARAMETER,
    &EXPRESSION_TYPE_ERROR,
    &UNKNOWN_OBJECT,
    &DUPLICATE_OBJECT,
    &DUPLICATE_PARAMETER,
    &SHAPE_DIMENSION_MISMATCH,
    &UNKNOWN_ALIAS_TARGET,
    &DUPLICATE_ALIAS,
    &SHARED_ALIAS,
    &ALIAS_SHADOWS_NAME,
    &TUPLE_INDEX_OUT_OF_RANGE,
    &UNKNOWN_FUNCTION,
    &FUNCTION_ARITY_MISMATCH,
    &DIVISION_BY_ZERO,
    &RANGE_TOO_LARGE,
    &UNKNOWN_SUPPORT_BODY,
    &UNKNOWN_BASE_KIND,
    &UNKNOWN_JOINT_KIND,
    &UNKNOWN_PARENT_LINK,
    &UNKNOWN_GRIPPER_LINK,
    &UNKNOWN_START_JOINT,
    &OBJECT_WITHOUT_BODY,
    &DUPLICATE_SCENE_NAME,
    &UNKNOWN_TIED_OBJECT,
    &OBJECT_WITH_TWO_BODIES,
    &BODY_OF_ABSTRACT_OBJECT,
];

/// The message of [`ARITY_MISMATCH`]: ``takes 2 arguments, found 3``.
pub fn arity_message(pred: &str, params: &[(String, String)], found: usize) -> String {
    let plural = if params.len() == 1 { "" } else { "s" };
    format!("`{pred}` takes {} argument{plural}, found {found}", params.len())
}

/// The label of [`ARITY_MISMATCH`]: the predicate's signature, ``expected `on(s: surface, o: item)` ``.
pub fn arity_label(pred: &str, params: &[(String, String)]) -> String {
    let params: Vec<String> = params.iter().map(|(name, ty)| format!("{name}: {ty}")).collect();
    format!("expected `{pred}({})`", params.join(", "))
}
