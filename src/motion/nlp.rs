//! The assembled NLP of a problem: one residual row per term, slice and feature component, with
//! its value and its sparse Jacobian over the optimised values.
//!
//! A row of a term of order `k` at slice `t` depends on slices `t − k … t` only, so its
//! Jacobian is at most `k + 1` blocks of one column per active variable, stored densely per row
//! (`first` block and `blocks` count). The layout is fixed when the NLP is built; each
//! evaluation refills values and blocks, so the Gauss–Newton matrix is block-banded with
//! bandwidth `k` and its size grows linearly in `T`.

use crate::geom::frames::Frames;
use crate::geom::kinematics::Pose;
use crate::motion::feature::{At, Feature, Scratch};
use crate::motion::problem::{Kind, Problem};

/// Where a residual row comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Row {
    pub term: usize,
    pub slice: usize,
    pub component: usize,
    pub kind: Kind,
    /// The first slice whose variables the row depends on.
    pub first: usize,
    /// How many consecutive slices it depends on.
    pub blocks: usize,
    /// Its Jacobian's offset in [`Values::jac`].
    pub offset: usize,
}

/// One evaluation: a value per row and each row's Jacobian blocks.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Values {
    pub value: Vec<f64>,
    pub jac: Vec<f64>,
}

/// The NLP: the problem, the frame tree of each mode and the row layout.
pub struct Nlp<'p> {
    pub problem: &'p Problem,
    /// `trees[m]`: the tree after the first `m` switches.
    trees: Vec<Frames>,
    pub rows: Vec<Row>,
    /// The number of start slices the finite differences read.
    prefix: usize,
    jac_len: usize,
}

/// The finite-difference coefficients of order 0, 1 and 2 over slices `t − k … t`.
pub fn coefficients(order: usize) -> &'static [f64] {
    match order {
        0 => &[1.0],
        1 => &[-1.0, 1.0],
        _ => &[1.0, -2.0, 1.0],
    }
}

/// Turns each quaternion (and its Jacobian) to the sign of the one at the slice after it, from
/// the last slice back: `q` and `−q` are the same orientation, and a finite difference of
/// orientations must not see the sign (as KOMO's quaternion differences do not).
pub fn align_quaternions(values: &mut [f64], jacs: &mut [f64], jac_len: usize) {
    let count = values.len() / 4;
    for i in (0..count.saturating_sub(1)).rev() {
        let dot: f64 =
            (0..4).map(|c| values.get(i * 4 + c).unwrap_or(&0.0) * values.get((i + 1) * 4 + c).unwrap_or(&0.0)).sum();
        if dot < 0.0 {
            values.iter_mut().skip(i * 4).take(4).for_each(|v| *v = -*v);
            jacs.iter_mut().skip(i * jac_len).take(jac_len).for_each(|v| *v = -*v);
        }
    }
}

/// The frame tree after each switch: `trees[m]` has the first `m` switches applied. A switch
/// re-parents its child at the given relative pose, whatever the configuration.
pub fn mode_trees(problem: &Problem) -> Vec<Frames> {
    let mut trees = vec![problem.frames.clone()];
    let mut poses = problem.frames.pose_buffer();
    for switch in &problem.switches {
        let mut tree = trees.last().cloned().unwrap_or_else(|| problem.frames.clone());
        tree.forward(&problem.start, &mut poses);
        let parent = poses.get(switch.parent).copied().unwrap_or_else(Pose::identity);
        if let Some(slot) = poses.get_mut(switch.child) {
            *slot = parent * switch.relative;
        }
        // Problem::switch refused cycles, so the attachment cannot fail here.
        tree.attach(switch.child, Some(switch.parent), &poses);
        trees.push(tree);
    }
    trees
}

impl<'p> Nlp<'p> {
    pub fn new(problem: &'p Problem) -> Nlp<'p> {
        let columns = problem.active.len();
        let mut rows = Vec::new();
        let mut offset = 0;
        for (index, term) in problem.terms.iter().enumerate() {
            let dim = term.feature.dim(&problem.frames, &problem.active);
            for slice in term.first..=term.last {
                let first = slice.saturating_sub(term.order);
                let blocks = slice - first + 1;
                for component in 0..dim {
                    rows.push(Row { term: index, slice, component, kind: term.kind, first, blocks, offset });
                    offset += blocks * columns;
                }
            }
        }
        Nlp { problem, trees: mode_trees(problem), rows, prefix: problem.order(), jac_len: offset }
    }

    /// The mode (index into the trees) of slice `s` (negative: the start).
    fn mode(&self, s: isize) -> usize {
        self.problem.switches.iter().filter(|sw| s >= 0 && sw.slice as isize <= s).count()
    }

    /// The tree of slice `s`.
    pub fn tree(&self, s: isize) -> &Frames {
        let m = self.mode(s);
        self.trees.get(m).unwrap_or(&self.problem.frames)
    }

    /// Evaluates every row at the optimised values `x` into `out`; with `jacobian` false only
    /// the values are computed (the line search's trial points).
    pub fn eval(&self, x: &[f64], jacobian: bool, out: &mut Values) {
        let problem = self.problem;
        let columns = problem.active.len();
        out.value.clear();
        out.value.resize(self.rows.len(), 0.0);
        out.jac.clear();
        if jacobian {
            out.jac.resize(self.jac_len, 0.0);
        }
        // Configurations and poses of every slice from −prefix to T − 1.
        let prefix = self.prefix as isize;
        let configs = problem.configurations(x);
        let slices: Vec<(isize, &[f64])> = (-prefix..problem.slices as isize)
            .map(|s| {
                let q = usize::try_from(s).ok().and_then(|t| configs.get(t)).map_or(&problem.start[..], |q| &q[..]);
                (s, q)
            })
            .collect();
        let poses: Vec<Vec<Pose>> = slices
            .iter()
            .map(|&(s, q)| {
                let tree = self.tree(s);
                let mut poses = tree.pose_buffer();
                tree.forward(q, &mut poses);
                poses
            })
            .collect();
        let mut scratch = Scratch::new(problem.frames.variables.len());
        let mut row = 0;
        for term in &problem.terms {
            let dim = term.feature.dim(&problem.frames, &problem.active);
            if let Feature::Midway(inner) = &term.feature {
                row = self.eval_midway(term, inner, dim, &configs, jacobian, &mut scratch, row, out);
                continue;
            }
            let k = term.order;
            let coef = coefficients(k);
            let factor = term.scale / problem.tau.powi(k as i32);
            // The feature at every slice the term reads, once each.
            let from = term.first as isize - k as isize;
            let count = (term.last as isize - from + 1).max(0) as usize;
            let mut values = vec![0.0; count * dim];
            let mut jacs = vec![0.0; count * dim * columns];
            for i in 0..count {
                let s = from + i as isize;
                let Some(((_, q), poses)) =
                    (s + prefix).try_into().ok().and_then(|j: usize| slices.get(j).zip(poses.get(j)))
                else {
                    continue;
                };
                let at =
                    At { frames: self.tree(s), collisions: &problem.collisions, poses, q, active: &problem.active };
                let (Some(value), Some(jac)) =
                    (values.get_mut(i * dim..(i + 1) * dim), jacs.get_mut(i * dim * columns..(i + 1) * dim * columns))
                else {
                    continue;
                };
                term.feature.eval(&at, &mut scratch, value, jac);
            }
            if k > 0 && matches!(term.feature, Feature::Orientation { .. }) {
                align_quaternions(&mut values, &mut jacs, dim * columns);
            }
            for slice in term.first..=term.last {
                for component in 0..dim {
                    let target = term.target.get(component).copied().unwrap_or(0.0);
                    let mut v = 0.0;
                    for (i, c) in coef.iter().enumerate() {
                        // Slice slice − k + i is entry (slice − k + i) − from = slice − first + i.
                        let entry = slice - term.first + i;
                        v += c * values.get(entry * dim + component).copied().unwrap_or(0.0);
                    }
                    if let Some(slot) = out.value.get_mut(row) {
                        *slot = term.scale * (v / problem.tau.powi(k as i32) - target);
                    }
                    if jacobian {
                        let Some(layout) = self.rows.get(row) else { continue };
                        for (i, c) in coef.iter().enumerate() {
                            let s = slice as isize - k as isize + i as isize;
                            if s < layout.first as isize {
                                continue;
                            }
                            let block = (s - layout.first as isize) as usize;
                            let entry = slice - term.first + i;
                            let source = (entry * dim + component) * columns;
                            let target = layout.offset + block * columns;
                            for column in 0..columns {
                                let (Some(from_value), Some(slot)) =
                                    (jacs.get(source + column).copied(), out.jac.get_mut(target + column))
                                else {
                                    continue;
                                };
                                *slot += factor * c * from_value;
                            }
                        }
                    }
                    row += 1;
                }
            }
        }
    }

    /// The rows of a [`Feature::Midway`] term from `row` on: the inner feature at the halfway
    /// configuration of each slice and the one before it (the start before slice 0), half its
    /// Jacobian on each of the two slices' blocks (none on the fixed start). Returns the next
    /// row.
    #[allow(clippy::too_many_arguments, reason = "it writes into `eval`'s state: rows, scratch and output")]
    fn eval_midway(
        &self,
        term: &crate::motion::problem::Term,
        inner: &Feature,
        dim: usize,
        configs: &[Vec<f64>],
        jacobian: bool,
        scratch: &mut Scratch,
        mut row: usize,
        out: &mut Values,
    ) -> usize {
        let problem = self.problem;
        let columns = problem.active.len();
        let mut value = vec![0.0; dim];
        let mut jac = vec![0.0; dim * columns];
        for slice in term.first..=term.last {
            let now = configs.get(slice).map_or(&problem.start[..], |q| &q[..]);
            let before = slice.checked_sub(1).and_then(|t| configs.get(t)).map_or(&problem.start[..], |q| &q[..]);
            let q: Vec<f64> = before.iter().zip(now).map(|(a, b)| 0.5 * (a + b)).collect();
            let tree = self.tree(slice as isize - 1);
            let mut poses = tree.pose_buffer();
            tree.forward(&q, &mut poses);
            let at =
                At { frames: tree, collisions: &problem.collisions, poses: &poses, q: &q, active: &problem.active };
            inner.eval(&at, scratch, &mut value, &mut jac);
            for component in 0..dim {
                let target = term.target.get(component).copied().unwrap_or(0.0);
                if let Some(slot) = out.value.get_mut(row) {
                    *slot = term.scale * (value.get(component).copied().unwrap_or(0.0) - target);
                }
                if jacobian {
                    if let Some(layout) = self.rows.get(row) {
                        // Block 0 is slice − 1 when the row has two blocks, else the slice itself.
                        for block in 0..layout.blocks {
                            let target = layout.offset + block * columns;
                            for column in 0..columns {
                                let (Some(from), Some(slot)) =
                                    (jac.get(component * columns + column).copied(), out.jac.get_mut(target + column))
                                else {
                                    continue;
                                };
                                *slot = 0.5 * term.scale * from;
                            }
                        }
                    }
                }
                row += 1;
            }
        }
        row
    }

    /// The Jacobian blocks of row `row` (empty outside).
    pub fn row_jacobian<'v>(&self, values: &'v Values, row: usize) -> &'v [f64] {
        self.rows
            .get(row)
            .and_then(|r| values.jac.get(r.offset..r.offset + r.blocks * self.problem.active.len()))
            .unwrap_or(&[])
    }
}
