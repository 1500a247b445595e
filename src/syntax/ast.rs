//! The typed AST of the three languages (domain `.irsd`, problem `.irsp`, rules `.irs`).
//!
//! Every node carries a [`Span`]; because spans always compare equal, derived `PartialEq` compares
//! structure only, which is what the formatter's soundness check and the round-trip tests need.
//! The AST is untyped in the compiler sense: names are plain identifiers, resolved by `lower`.

use crate::source::Span;

// ---------------------------------------------------------------------------------------------
// Shared pieces
// ---------------------------------------------------------------------------------------------

/// An identifier as written, e.g. `holding`, `pr2R`, `rest-on`.
#[derive(Clone, Debug, PartialEq)]
pub struct Ident {
    pub name: String,
    pub span: Span,
}

/// A numeric literal. `int` records whether it was written without `.` or exponent, so that the
/// formatter prints `5` back as `5` and `1.0` back as `1.0`.
#[derive(Clone, Debug, PartialEq)]
pub struct Number {
    pub value: f64,
    pub int: bool,
    pub span: Span,
}

/// A string literal; `value` is unescaped (`\"` and `\\` are the only escapes).
#[derive(Clone, Debug, PartialEq)]
pub struct StrLit {
    pub value: String,
    pub span: Span,
}

/// `name: type`, a typed variable or parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct TypedVar {
    pub name: Ident,
    pub ty: Ident,
    pub span: Span,
}

/// An argument of an atom in a domain or rule file: a variable or constant name, or `_`.
#[derive(Clone, Debug, PartialEq)]
pub enum Term {
    Name(Ident),
    /// `_`: any object. Allowed in delete effects and in `init`/`goal` queries.
    Wildcard(Span),
}

/// Which state a rule or sub-goal atom is asked about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Qualifier {
    /// `init p(..)`: the fact holds in the initial state.
    Init,
    /// `goal p(..)`: the fact is part of the problem's goal.
    Goal,
}

/// `[init|goal] pred(arg, ...)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Atom {
    pub qualifier: Option<Qualifier>,
    pub pred: Ident,
    pub args: Vec<Term>,
    pub span: Span,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantifier {
    Forall,
    Exists,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CmpOp {
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
}

impl CmpOp {
    /// The operator as written: `<`, `<=`, `>`, `>=`, `=`, `!=`.
    pub fn as_str(self) -> &'static str {
        match self {
            CmpOp::Lt => "<",
            CmpOp::Le => "<=",
            CmpOp::Gt => ">",
            CmpOp::Ge => ">=",
            CmpOp::Eq => "=",
            CmpOp::Ne => "!=",
        }
    }
}

/// A numeric feature in a rule condition.
#[derive(Clone, Debug, PartialEq)]
pub enum NumExpr {
    Number(Number),
    /// `count(v: T, ... where COND)`: how many bindings of the variables satisfy COND.
    Count {
        vars: Vec<TypedVar>,
        filter: Option<Box<Cond>>,
        span: Span,
    },
    /// `distance(a, b)`: Euclidean distance in metres between two bodies' initial positions.
    Distance {
        from: Term,
        to: Term,
        span: Span,
    },
    /// `misplaced`: the number of items whose goal differs from their start.
    Misplaced(Span),
}

/// A condition: preconditions, sub-goals, rule conditions and effect filters share this grammar.
#[derive(Clone, Debug, PartialEq)]
pub enum Cond {
    True(Span),
    Atom(Atom),
    /// `a = b` or (with `negated`) `a != b`.
    Equal {
        left: Term,
        right: Term,
        negated: bool,
        span: Span,
    },
    /// `count(..) >= 2`, `distance(a, b) < 1.5`.
    Compare {
        left: NumExpr,
        op: CmpOp,
        right: NumExpr,
        span: Span,
    },
    Not(Box<Cond>, Span),
    And(Vec<Cond>, Span),
    Or(Vec<Cond>, Span),
    /// `forall v: T, w: U [where FILTER]: BODY` / `exists v: T [where FILTER]: BODY`.
    /// The body binds tightly: it is a single atom, negation, comparison, parenthesised
    /// condition or quantifier.
    Quant {
        quant: Quantifier,
        vars: Vec<TypedVar>,
        filter: Option<Box<Cond>>,
        body: Box<Cond>,
        span: Span,
    },
}

impl Cond {
    pub fn span(&self) -> Span {
        match self {
            Cond::True(span) | Cond::Not(_, span) | Cond::And(_, span) | Cond::Or(_, span) => *span,
            Cond::Atom(atom) => atom.span,
            Cond::Equal { span, .. } | Cond::Compare { span, .. } | Cond::Quant { span, .. } => *span,
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Domain files
// ---------------------------------------------------------------------------------------------

/// `domain NAME` followed by its items.
#[derive(Clone, Debug, PartialEq)]
pub struct DomainFile {
    pub name: Ident,
    pub items: Vec<DomainItem>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum DomainItem {
    Type(TypeDecl),
    Constant(ConstantDecl),
    Predicate(PredicateDecl),
    /// Boxed, as is `Auxiliary`: an action is several hundred bytes, and inline it made every
    /// item that size (a domain of 700,000 predicates held 300 MB of item slots).
    Action(Box<ActionDecl>),
    Auxiliary(Box<AuxiliaryDecl>),
}

/// `type tray: item, surface` (supertypes optional).
#[derive(Clone, Debug, PartialEq)]
pub struct TypeDecl {
    pub name: Ident,
    pub supertypes: Vec<Ident>,
    pub span: Span,
}

/// `constant kitchen_counter: table`: an object every problem of the domain has.
#[derive(Clone, Debug, PartialEq)]
pub struct ConstantDecl {
    pub name: Ident,
    pub ty: Ident,
    pub span: Span,
}

/// `predicate on(s: surface, o: item)`.
#[derive(Clone, Debug, PartialEq)]
pub struct PredicateDecl {
    pub name: Ident,
    pub params: Vec<TypedVar>,
    pub span: Span,
}

/// One effect of an action.
#[derive(Clone, Debug, PartialEq)]
pub enum Effect {
    /// `p(a, b)`.
    Add(Atom),
    /// `not p(a, _)`: deletes every matching fact; `_` matches any object.
    Delete(Atom),
    /// `forall v: T [where COND]: EFFECT` or `forall v: T [where COND]: (EFFECT, ...)`.
    Forall { vars: Vec<TypedVar>, filter: Option<Box<Cond>>, body: Vec<Effect>, span: Span },
}

/// `grasp(g, o)`: a geometric constraint an action imposes (the set is closed; see `lower`).
#[derive(Clone, Debug, PartialEq)]
pub struct MotionAtom {
    pub kind: Ident,
    pub args: Vec<Term>,
    pub span: Span,
}

/// ```text
/// action pick(g: gripper, o: item, s: surface)
///   pre on(s, o) and not busy(g)
///   eff holding(g, o), busy(g), not on(s, o)
///   cost 1
///   motion grasp(g, o)
///   effort pick
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct ActionDecl {
    pub name: Ident,
    pub params: Vec<TypedVar>,
    pub pre: Option<Cond>,
    pub effects: Vec<Effect>,
    pub cost: Option<Number>,
    pub motion: Vec<MotionAtom>,
    /// `effort pick`: the action's role in the reference effort, resolved by lowering
    /// (docs/reference/effort.md); `None` when the action has no `effort` clause.
    pub effort: Option<Ident>,
    pub span: Span,
}

/// ```text
/// auxiliary tray(t: tray)
///   prepare forall o: item where goal on(_, o): on(t, o)
///   using pick, place
///   share carry
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct AuxiliaryDecl {
    pub name: Ident,
    pub var: TypedVar,
    /// The preparing sub-goal; bare atoms are facts to achieve, `goal p(..)` asks the problem goal.
    pub prepare: Cond,
    /// Optional action subset A_ψ for the preparing sub-problem (empty: all actions).
    pub using: Vec<Ident>,
    /// The action(s) through which the auxiliary object shares responsibility.
    pub share: Vec<Ident>,
    pub span: Span,
}

// ---------------------------------------------------------------------------------------------
// Problem files
// ---------------------------------------------------------------------------------------------

/// `problem NAME for DOMAIN` followed by its items.
#[derive(Clone, Debug, PartialEq)]
pub struct ProblemFile {
    pub name: Ident,
    pub domain: Ident,
    pub items: Vec<ProblemItem>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ProblemItem {
    Param(ParamDecl),
    Object(ObjectDecl),
    Init(FactsDecl),
    Goal(FactsDecl),
    /// Boxed: a body's optional parts (orientation, reference centre) make it the largest item.
    Body(Box<BodyDecl>),
    Robot(RobotDecl),
    Alias(AliasDecl),
    Abstract(AbstractDecl),
}

/// A value expression in a problem file (parameters, counts, poses, sizes).
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    Number(Number),
    /// A name: a parameter, a loop variable or an object/symbol; may be a template `obj{i}`.
    Name(NameTemplate),
    /// `(a, b, c)`.
    Tuple(Vec<Expr>, Span),
    /// `e.0`: a tuple field.
    Field(Box<Expr>, Number, Span),
    /// `e[i]`: a list or tuple element.
    Index(Box<Expr>, Box<Expr>, Span),
    /// `len(e)` and other built-in functions.
    Call(Ident, Vec<Expr>, Span),
    Neg(Box<Expr>, Span),
    Binary(Box<Expr>, BinOp, Box<Expr>, Span),
}

impl Expr {
    pub fn span(&self) -> Span {
        match self {
            Expr::Number(number) => number.span,
            Expr::Name(name) => name.span,
            Expr::Tuple(_, span)
            | Expr::Field(_, _, span)
            | Expr::Index(_, _, span)
            | Expr::Call(_, _, span)
            | Expr::Neg(_, span)
            | Expr::Binary(_, _, _, span) => *span,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
}

/// A possibly templated name: `obj{i}` is `[Lit("obj"), Expr(i)]`; a plain name is one `Lit`.
#[derive(Clone, Debug, PartialEq)]
pub struct NameTemplate {
    pub parts: Vec<NamePart>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum NamePart {
    Lit(String),
    Expr(Expr),
}

/// `for i in LO..HI` (inclusive on both ends); several may follow one another.
#[derive(Clone, Debug, PartialEq)]
pub struct Comprehension {
    pub var: Ident,
    pub lo: Expr,
    pub hi: Expr,
    pub span: Span,
}

/// `param n in 1..5` or `param tray in [counter = (kitchen_counter, 2.9, -0.6), ...]`.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamDecl {
    pub name: Ident,
    pub values: ParamValues,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ParamValues {
    /// `LO..HI`, integers, inclusive.
    Range { lo: Expr, hi: Expr, span: Span },
    /// `[v, label = v, ...]`.
    List(Vec<ParamValue>, Span),
}

/// One value of a list parameter; `label` names it in scenario names (`tray=counter`).
#[derive(Clone, Debug, PartialEq)]
pub struct ParamValue {
    pub label: Option<Ident>,
    pub value: Expr,
    pub span: Span,
}

/// `object obj{i}: item for i in 0..n - 1`.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectDecl {
    pub name: NameTemplate,
    pub ty: Ident,
    pub comps: Vec<Comprehension>,
    pub span: Span,
}

/// `alias glass{i} as obj{i} for i in 0..n - 1`: in datasets and feature names the object or
/// body `name` is called `alias`.
#[derive(Clone, Debug, PartialEq)]
pub struct AliasDecl {
    pub name: NameTemplate,
    pub alias: NameTemplate,
    pub comps: Vec<Comprehension>,
    pub span: Span,
}

/// `abstract room, human`: objects of these types (subtypes included) have no body.
#[derive(Clone, Debug, PartialEq)]
pub struct AbstractDecl {
    pub types: Vec<Ident>,
    pub span: Span,
}

/// Which object a body or gripper frame is (docs/reference/problem-language.md, "Objects and
/// bodies"): the tie is declared, never inferred from equal names.
#[derive(Clone, Debug, PartialEq)]
pub enum Tie<N> {
    /// `body NAME:`: a body that is no object (a wall, a stand).
    None,
    /// `body of NAME:`: the body of object `NAME`, named after it.
    Own,
    /// `body NAME of OBJECT:`: the body of object `OBJECT` under its own name.
    Object(N),
}

/// A fact in `init` or `goal`: `[not] pred(expr, ...)`.
#[derive(Clone, Debug, PartialEq)]
pub struct FactAtom {
    pub negated: bool,
    pub pred: Ident,
    pub args: Vec<Expr>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Fact {
    Atom(FactAtom),
    /// `forall o: item [where COND]: FACT`, expanded over the problem's objects.
    Forall {
        vars: Vec<TypedVar>,
        filter: Option<Box<Cond>>,
        body: Box<FactAtom>,
        span: Span,
    },
}

/// `init a(x), b(y) for i in 0..n - 1` / `goal ...`: the comprehension applies to every fact.
#[derive(Clone, Debug, PartialEq)]
pub struct FactsDecl {
    pub facts: Vec<Fact>,
    pub comps: Vec<Comprehension>,
    pub span: Span,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShapeKind {
    /// `box(sx, sy, sz)`.
    Box,
    /// `cylinder(radius, height)`.
    Cylinder,
    /// `sphere(radius)`.
    Sphere,
    /// `capsule(radius, length)`: a segment of `length` along z with its ends rounded by `radius`.
    Capsule,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Shape {
    pub kind: ShapeKind,
    pub dims: Vec<Expr>,
    pub span: Span,
}

/// A collision shape on a robot frame: `box(0.1, 0.08, 0.05) at (0.05, 0, 0) rpy (0, 90, 0)`,
/// the offset and orientation in the frame (default none).
#[derive(Clone, Debug, PartialEq)]
pub struct PlacedShape {
    pub shape: Shape,
    pub at: Option<Expr>,
    pub rpy: Option<Expr>,
    pub span: Span,
}

/// `body obj{i}: box(0.08, 0.08, 0.15) at (2.65, 0.4 + 0.19 * i, 0.725) yaw 0 reference at (2.65, 0.4 + 0.19 * i, 0.75) on kitchen_counter for i in 0..n - 1`.
///
/// `at` is the centre in world coordinates (metres), `yaw` is degrees about z (or `rpy` a full
/// orientation), `reference at` the centre the reference code used (default `at`), `on` names
/// the body it rests on.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyDecl {
    /// The body's name; for `body of OBJECT`, the object's.
    pub name: NameTemplate,
    pub of: Tie<NameTemplate>,
    pub shape: Shape,
    pub at: Expr,
    pub yaw: Option<Expr>,
    pub rpy: Option<Expr>,
    pub reference: Option<Expr>,
    pub on: Option<Expr>,
    pub comps: Vec<Comprehension>,
    pub span: Span,
}

/// ```text
/// robot pr2
///   base planar at (0, 0, 0.05) yaw 90
///   joint torso_lift: prismatic parent base at (-0.05, 0, 0.739675) axis (0, 0, 1) limits (0, 0.31) link box(0.3, 0.4, 0.8)
///   gripper pr2R on r_wrist_roll at (0, 0, -0.18) rpy (-90, 0, -90)
///   start torso_lift = 0.1, r_shoulder_pan = -1
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct RobotDecl {
    pub name: Ident,
    pub clauses: Vec<RobotClause>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum RobotClause {
    /// `base planar|fixed at (x, y, z) [yaw DEG] [link SHAPE]`.
    Base { kind: Ident, at: Expr, yaw: Option<Expr>, link: Option<PlacedShape>, span: Span },
    /// Boxed: a joint has many optional parts and would make every clause as large as it.
    Joint(Box<JointDecl>),
    /// `gripper NAME [of OBJECT] on LINK [at (x, y, z)] [rpy (r, p, y)] [shape SHAPE]` or
    /// `gripper of OBJECT on LINK ...` (`name` is then the object's).
    Gripper {
        name: Ident,
        of: Tie<Ident>,
        link: Ident,
        at: Option<Expr>,
        rpy: Option<Expr>,
        shape: Option<PlacedShape>,
        span: Span,
    },
    /// `start joint = value, ...` (radians for revolute joints, metres for prismatic ones).
    Start(Vec<(Ident, Expr)>, Span),
}

/// `joint NAME: KIND parent LINK [at (x, y, z)] [rpy (r, p, y)] [axis (x, y, z)] [limits (lo, hi)] [link SHAPE]`.
///
/// KIND is `revolute`, `continuous`, `prismatic` or `fixed`; `rpy` is in degrees.
#[derive(Clone, Debug, PartialEq)]
pub struct JointDecl {
    pub name: Ident,
    pub kind: Ident,
    pub parent: Ident,
    pub at: Option<Expr>,
    pub rpy: Option<Expr>,
    pub axis: Option<Expr>,
    pub limits: Option<(Expr, Expr)>,
    pub link: Option<PlacedShape>,
    pub span: Span,
}

// ---------------------------------------------------------------------------------------------
// Rule files
// ---------------------------------------------------------------------------------------------

/// `rules NAME for DOMAIN` followed by its rules.
#[derive(Clone, Debug, PartialEq)]
pub struct RuleFile {
    pub name: Ident,
    pub domain: Ident,
    /// `decide by ...` after the header; `None`: highest confidence, as before modes existed.
    pub mode: Option<DecideMode>,
    pub rules: Vec<RuleDecl>,
    pub span: Span,
}

/// How a file's rules decide together (docs/reference/rules-language.md, "Decision modes").
#[derive(Clone, Debug, PartialEq)]
pub enum DecideMode {
    /// `decide by confidence`: the matching rule with the highest confidence decides.
    Confidence(Span),
    /// `decide by vote bias B`: use iff `B` plus the weights of the matching rules is above 0.
    Vote { bias: Number, span: Span },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    Use,
    Avoid,
}

/// ```text
/// rule dining_far: use tray
///   when goal on(dining_table, _) and count(o: item where init on(kitchen_counter, o)) >= 2
///   confidence 0.98
///   support 41
///   source ors dataset "serving.jsonl" seed 3
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct RuleDecl {
    pub name: Ident,
    pub verdict: Verdict,
    pub auxiliary: Ident,
    pub when: Cond,
    /// `weight W`: the rule's vote under `decide by vote`.
    pub weight: Option<Number>,
    pub confidence: Option<Number>,
    pub support: Option<Number>,
    pub source: Option<Provenance>,
    pub span: Span,
}

/// `source LEARNER [dataset "..."] [hash "..."] [seed N] [split TRAIN, VALIDATION]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Provenance {
    pub learner: Ident,
    pub dataset: Option<StrLit>,
    /// The content hash of the rows the rule was learnt from.
    pub hash: Option<StrLit>,
    pub seed: Option<Number>,
    /// The fractions of training and validation rows.
    pub split: Option<Split>,
    pub span: Span,
}

/// `split 0.8, 0.2`: the fractions of the rows used for training and for validation.
#[derive(Clone, Debug, PartialEq)]
pub struct Split {
    pub train: Number,
    pub validation: Number,
    pub span: Span,
}

/// Any of the three file kinds, parsed.
#[derive(Clone, Debug, PartialEq)]
pub enum AnyFile {
    Domain(DomainFile),
    Problem(ProblemFile),
    Rules(RuleFile),
}
