//! The problem: a frame tree, the active variables, `T` time slices of duration `tau` after the
//! fixed start, mode switches and terms, each checked when it is added.

use crate::geom::collision::Collisions;
use crate::geom::frames::Frames;
use crate::geom::kinematics::Pose;
use crate::motion::codes;
use crate::motion::feature::Feature;

/// How a term enters the optimisation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Kind {
    /// Minimised as the sum of the squared (scaled) values.
    Squares,
    /// Every (scaled) value is held at 0.
    Equal,
    /// Every (scaled) value is held at or below 0.
    Inequal,
}

impl Kind {
    /// The word the reports use.
    pub fn word(self) -> &'static str {
        match self {
            Kind::Squares => "sos",
            Kind::Equal => "eq",
            Kind::Inequal => "ineq",
        }
    }
}

/// A feature over a range of slices with its kind, order, scale and target: the values are
/// `scale · (Δᵏ φ / tauᵏ − target)`, `Δᵏ` the k-th finite difference over slices `t − k … t`
/// (slices before the first are the start configuration).
#[derive(Clone, Debug, PartialEq)]
pub struct Term {
    /// Named in reports and infeasibility messages.
    pub name: String,
    pub feature: Feature,
    pub kind: Kind,
    /// The first and last slice (inclusive, 0-based).
    pub first: usize,
    pub last: usize,
    /// 0: the value, 1: its velocity, 2: its acceleration.
    pub order: usize,
    pub scale: f64,
    /// Empty means 0 in every component.
    pub target: Vec<f64>,
}

impl Term {
    /// A term over every slice (narrowed with [`Term::at`] or [`Term::over`]), order 0, scale 1,
    /// target 0; `last` is clamped to the problem's last slice when the term is added.
    pub fn new(name: &str, feature: Feature, kind: Kind) -> Term {
        Term { name: name.into(), feature, kind, first: 0, last: usize::MAX, order: 0, scale: 1.0, target: Vec::new() }
    }

    pub fn at(self, slice: usize) -> Term {
        Term { first: slice, last: slice, ..self }
    }

    pub fn over(self, first: usize, last: usize) -> Term {
        Term { first, last, ..self }
    }

    pub fn order(self, order: usize) -> Term {
        Term { order, ..self }
    }

    pub fn scale(self, scale: f64) -> Term {
        Term { scale, ..self }
    }

    pub fn target(self, target: &[f64]) -> Term {
        Term { target: target.to_vec(), ..self }
    }
}

/// From slice `slice` on, frame `child` rides rigidly on frame `parent` at pose `relative` in
/// the parent's frame (a grasp). Slices before it, and the start, see the child where it was.
#[derive(Clone, Debug, PartialEq)]
pub struct Switch {
    pub slice: usize,
    pub child: usize,
    pub parent: usize,
    pub relative: Pose,
}

/// A problem that cannot be built as asked.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ProblemError {
    #[error("no frame `{name}` in the scene")]
    UnknownFrame { name: String },
    #[error("no configuration variable `{name}`")]
    UnknownVariable { name: String },
    #[error("term `{term}` covers slices {first}..={last}, but the problem has slices 0..={max}")]
    SliceOutOfRange { term: String, first: usize, last: usize, max: usize },
    #[error("term `{term}` has a target of {found} values, but its feature has {expected}")]
    TargetLength { term: String, expected: usize, found: usize },
    #[error("frame `{frame}` has no collision shape to measure a distance from")]
    NoShape { frame: String },
    #[error("term `{term}` has order {order}; orders are 0, 1 and 2")]
    BadOrder { term: String, order: usize },
    #[error("term `{term}` has a scale or target that is not a finite number")]
    NotFinite { term: String },
    #[error("the switch at slice {slice} would attach `{child}` below itself")]
    CyclicSwitch { slice: usize, child: String },
    #[error("the problem description is not valid: {message}")]
    Spec { message: String },
}

impl ProblemError {
    /// The registered code (E11xx), which `irsc explain` documents.
    pub fn code(&self) -> &'static crate::diag::Code {
        match self {
            ProblemError::UnknownFrame { .. } => &codes::UNKNOWN_FRAME,
            ProblemError::UnknownVariable { .. } => &codes::UNKNOWN_VARIABLE,
            ProblemError::SliceOutOfRange { .. } => &codes::SLICE_OUT_OF_RANGE,
            ProblemError::TargetLength { .. } => &codes::TARGET_LENGTH,
            ProblemError::NoShape { .. } => &codes::NO_SHAPE,
            ProblemError::BadOrder { .. } => &codes::BAD_ORDER,
            ProblemError::NotFinite { .. } => &codes::NOT_FINITE,
            ProblemError::CyclicSwitch { .. } => &codes::CYCLIC_SWITCH,
            ProblemError::Spec { .. } => &codes::BAD_SPEC,
        }
    }
}

/// A trajectory optimisation problem over one frame tree.
#[derive(Debug)]
pub struct Problem {
    /// The tree before any switch.
    pub frames: Frames,
    pub collisions: Collisions,
    /// The optimised variables (indices into `frames.variables`), in column order; the others
    /// stay at their start values.
    pub active: Vec<usize>,
    /// The configuration before the first slice (every variable).
    pub start: Vec<f64>,
    /// The number of slices `T`.
    pub slices: usize,
    /// The duration of one slice (velocities divide by it, accelerations by its square).
    pub tau: f64,
    /// In slice order.
    pub switches: Vec<Switch>,
    pub terms: Vec<Term>,
}

impl Problem {
    /// A problem over every variable of `frames`, starting at its start configuration, with no
    /// terms; `slices` is at least 1.
    pub fn new(frames: Frames, slices: usize, tau: f64) -> Problem {
        let collisions = Collisions::new(&frames);
        let active = (0..frames.variables.len()).collect();
        let start = frames.start();
        Problem {
            frames,
            collisions,
            active,
            start,
            slices: slices.max(1),
            tau,
            switches: Vec::new(),
            terms: Vec::new(),
        }
    }

    /// Only the named variables move (in the given order).
    pub fn activate(&mut self, names: &[&str]) -> Result<(), ProblemError> {
        self.active = names
            .iter()
            .map(|name| {
                self.frames.variable_index(name).ok_or_else(|| ProblemError::UnknownVariable { name: (*name).into() })
            })
            .collect::<Result<_, _>>()?;
        Ok(())
    }

    /// A frame's index by name.
    pub fn frame(&self, name: &str) -> Result<usize, ProblemError> {
        self.frames.frame_index(name).ok_or_else(|| ProblemError::UnknownFrame { name: name.into() })
    }

    /// The first collider on a frame, for [`Feature::Distance`].
    pub fn collider(&self, frame: &str) -> Result<usize, ProblemError> {
        let index = self.frame(frame)?;
        self.collisions
            .colliders
            .iter()
            .position(|c| c.frame == index)
            .ok_or_else(|| ProblemError::NoShape { frame: frame.into() })
    }

    /// The number of optimised values, `T · active`.
    pub fn dimension(&self) -> usize {
        self.slices * self.active.len()
    }

    /// The highest term order: the number of start slices the finite differences read.
    pub fn order(&self) -> usize {
        self.terms.iter().map(|t| t.order).max().unwrap_or(0)
    }

    /// Adds a term after checking its slices, order, target and numbers.
    pub fn add(&mut self, term: Term) -> Result<(), ProblemError> {
        let max = self.slices - 1;
        let mut term = term;
        term.last = term.last.min(max);
        if term.first > term.last {
            return Err(ProblemError::SliceOutOfRange { term: term.name, first: term.first, last: term.last, max });
        }
        if matches!(term.feature, Feature::Midway(_)) {
            // Its rows read two slices, and it is not differenced (Feature::Midway).
            term.order = 1;
        }
        if term.order > 2 {
            return Err(ProblemError::BadOrder { term: term.name, order: term.order });
        }
        let expected = term.feature.dim(&self.frames, &self.active);
        if !term.target.is_empty() && term.target.len() != expected {
            return Err(ProblemError::TargetLength { term: term.name, expected, found: term.target.len() });
        }
        if !term.scale.is_finite() || term.target.iter().any(|t| !t.is_finite()) {
            return Err(ProblemError::NotFinite { term: term.name });
        }
        self.terms.push(term);
        Ok(())
    }

    /// From `slice` on, `child` rides on `parent` at `relative` (its pose in the parent's frame).
    pub fn switch(&mut self, slice: usize, child: &str, parent: &str, relative: Pose) -> Result<(), ProblemError> {
        let (c, p) = (self.frame(child)?, self.frame(parent)?);
        if self.frames.descends(p, c) {
            return Err(ProblemError::CyclicSwitch { slice, child: child.into() });
        }
        if slice >= self.slices {
            return Err(ProblemError::SliceOutOfRange {
                term: format!("switch {child}"),
                first: slice,
                last: slice,
                max: self.slices - 1,
            });
        }
        self.switches.push(Switch { slice, child: c, parent: p, relative });
        self.switches.sort_by_key(|s| s.slice);
        Ok(())
    }

    /// The whole configuration at each slice for optimised values `x` (slice-major).
    pub fn configurations(&self, x: &[f64]) -> Vec<Vec<f64>> {
        (0..self.slices)
            .map(|t| {
                let mut q = self.start.clone();
                for (column, &var) in self.active.iter().enumerate() {
                    if let (Some(slot), Some(v)) = (q.get_mut(var), x.get(t * self.active.len() + column)) {
                        *slot = *v;
                    }
                }
                q
            })
            .collect()
    }

    /// The optimised values of a constant trajectory at the start (KOMO's default initial guess).
    pub fn initial(&self) -> Vec<f64> {
        let q: Vec<f64> = self.active.iter().map(|&v| self.start.get(v).copied().unwrap_or(0.0)).collect();
        q.iter().copied().cycle().take(self.dimension()).collect()
    }
}
