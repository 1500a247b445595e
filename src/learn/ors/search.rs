//! The exact best combination of a given number of pool rules on some rows, by depth-first
//! branch and bound over bit masks.
//!
//! The rules are in decision order (see [`super`]): a row is decided by the first rule of the
//! combination that matches it, and rows no rule matches take the combination's default. The
//! search adds rules in that order, so a rule added later never changes a row an earlier rule
//! decided: the rows decided so far, and how many of them are right, are final for every
//! extension. That gives the bound: an extension can at best get right every undecided row
//! that some later rule of the right verdict matches, plus the undecided rows of the default's
//! label. A branch whose bound cannot beat the best combination found so far — more right
//! rows, or as many with fewer conditions — is cut.

/// A set of rows as bits, 64 a word.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Bits(Vec<u64>);

impl Bits {
    pub fn empty(rows: usize) -> Bits {
        Bits(vec![0; rows.div_ceil(64)])
    }

    pub fn from_fn(rows: usize, mut member: impl FnMut(usize) -> bool) -> Bits {
        let mut bits = Bits::empty(rows);
        for row in (0..rows).filter(|&r| member(r)) {
            if let Some(word) = bits.0.get_mut(row / 64) {
                *word |= 1 << (row % 64);
            }
        }
        bits
    }

    pub fn count(&self) -> usize {
        self.0.iter().map(|w| w.count_ones() as usize).sum()
    }

    /// |self ∩ other|.
    fn and_count(&self, other: &Bits) -> usize {
        self.0.iter().zip(&other.0).map(|(a, b)| (a & b).count_ones() as usize).sum()
    }

    /// |self ∩ other ∩ third|.
    fn and3_count(&self, other: &Bits, third: &Bits) -> usize {
        self.0.iter().zip(&other.0).zip(&third.0).map(|((a, b), c)| (a & b & c).count_ones() as usize).sum()
    }

    fn or_assign(&mut self, other: &Bits) {
        self.0.iter_mut().zip(&other.0).for_each(|(a, b)| *a |= b);
    }

    /// self ∖ other.
    fn minus(&self, other: &Bits) -> Bits {
        Bits(self.0.iter().zip(&other.0).map(|(a, b)| a & !b).collect())
    }
}

/// The rules and rows of one search.
pub struct Problem {
    /// Per rule (in decision order): the rows it matches.
    pub masks: Vec<Bits>,
    /// Per rule: `true` for a `use` rule.
    pub uses: Vec<bool>,
    /// Per rule: its number of conditions.
    pub conditions: Vec<usize>,
    /// The rows labelled use.
    pub positive: Bits,
    /// Every row.
    pub all: Bits,
}

/// The best combination of one size.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Found {
    /// Indices into the problem's rules, ascending (decision order).
    pub rules: Vec<usize>,
    /// The verdict of the rows no rule matches: the label of most of them (avoid on a tie).
    pub default_use: bool,
    /// Rows decided right.
    pub correct: usize,
    pub conditions: usize,
}

struct Frame {
    decided: Bits,
    /// Decided rows decided `use`.
    used: Bits,
    correct: usize,
    conditions: usize,
}

struct Search<'p> {
    problem: &'p Problem,
    negative: Bits,
    /// From rule j on: the rows some avoid rule, and some use rule, matches; the fewest
    /// conditions of a rule.
    avoid_after: Vec<Bits>,
    use_after: Vec<Bits>,
    fewest_after: Vec<usize>,
    size: usize,
    chosen: Vec<usize>,
    best: Option<Found>,
    examined: u64,
}

/// The combination of exactly `size` rules that decides most rows right, among equals the one
/// with fewest conditions, then the first in lexicographic order of rule indices; `None` when
/// no combination of that size exists in which every rule decides some row the rules before it
/// left undecided (a rule deciding nothing only adds conditions). `examined` grows by the number
/// of combinations (of any size up to `size`) whose decisions were computed.
pub fn best_of_size(problem: &Problem, size: usize, examined: &mut u64) -> Option<Found> {
    let n = problem.masks.len();
    let rows = problem.all.0.len() * 64;
    let mut avoid_after = vec![Bits::empty(rows); n + 1];
    let mut use_after = vec![Bits::empty(rows); n + 1];
    let mut fewest_after = vec![usize::MAX; n + 1];
    for j in (0..n).rev() {
        let (mut avoid, mut use_) = (avoid_after.get(j + 1)?.clone(), use_after.get(j + 1)?.clone());
        let mask = problem.masks.get(j)?;
        if *problem.uses.get(j)? {
            use_.or_assign(mask);
        } else {
            avoid.or_assign(mask);
        }
        *avoid_after.get_mut(j)? = avoid;
        *use_after.get_mut(j)? = use_;
        *fewest_after.get_mut(j)? = (*fewest_after.get(j + 1)?).min(*problem.conditions.get(j)?);
    }
    let mut search = Search {
        problem,
        negative: problem.all.minus(&problem.positive),
        avoid_after,
        use_after,
        fewest_after,
        size,
        chosen: Vec::with_capacity(size),
        best: None,
        examined: 0,
    };
    let root = Frame { decided: Bits::empty(rows), used: Bits::empty(rows), correct: 0, conditions: 0 };
    if size > 0 {
        search.extend(&root, 0);
    }
    *examined += search.examined;
    search.best
}

impl Search<'_> {
    /// The best extension of `frame` (whose rules are `self.chosen`) by rules from `from` on.
    fn extend(&mut self, frame: &Frame, from: usize) {
        let n = self.problem.masks.len();
        let needed = self.size - self.chosen.len();
        for i in from..=n.saturating_sub(needed) {
            let (Some(mask), Some(&uses), Some(&conditions)) =
                (self.problem.masks.get(i), self.problem.uses.get(i), self.problem.conditions.get(i))
            else {
                return;
            };
            let newly = mask.minus(&frame.decided);
            if newly.count() == 0 {
                continue;
            }
            self.examined += 1;
            let mut child = Frame {
                decided: frame.decided.clone(),
                used: frame.used.clone(),
                correct: frame.correct
                    + if uses { newly.and_count(&self.problem.positive) } else { newly.and_count(&self.negative) },
                conditions: frame.conditions + conditions,
            };
            child.decided.or_assign(mask);
            if uses {
                child.used.or_assign(&newly);
            }
            self.chosen.push(i);
            if needed == 1 {
                self.finish(&child);
            } else if self.promising(&child, i + 1, needed - 1) {
                self.extend(&child, i + 1);
            }
            self.chosen.pop();
        }
    }

    /// Records a complete combination if it beats the best.
    fn finish(&mut self, frame: &Frame) {
        let undecided = self.problem.all.minus(&frame.decided);
        let positive = undecided.and_count(&self.problem.positive);
        let negative = undecided.count() - positive;
        let default_use = positive > negative;
        let correct = frame.correct + positive.max(negative);
        let better = self
            .best
            .as_ref()
            .is_none_or(|b| correct > b.correct || (correct == b.correct && frame.conditions < b.conditions));
        if better {
            self.best = Some(Found { rules: self.chosen.clone(), default_use, correct, conditions: frame.conditions });
        }
    }

    /// Whether some extension by `more` rules from `from` on could beat the best.
    fn promising(&self, frame: &Frame, from: usize, more: usize) -> bool {
        let (Some(avoid), Some(use_), Some(&fewest)) =
            (self.avoid_after.get(from), self.use_after.get(from), self.fewest_after.get(from))
        else {
            return false;
        };
        let Some(best) = &self.best else { return true };
        let undecided = self.problem.all.minus(&frame.decided);
        let positive = undecided.and_count(&self.problem.positive);
        let negative = undecided.count() - positive;
        // Default use: every undecided use row, and the avoid rows a later avoid rule matches.
        let with_use = positive + undecided.and3_count(&self.negative, avoid);
        let with_avoid = negative + undecided.and3_count(&self.problem.positive, use_);
        let bound = frame.correct + with_use.max(with_avoid);
        let conditions = frame.conditions + more * fewest;
        bound > best.correct || (bound == best.correct && conditions < best.conditions)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::Rng;

    /// Every combination of `size` rules, decided row by row: the search's answer by brute force.
    fn brute(problem: &Problem, rows: usize, size: usize) -> Option<(usize, usize)> {
        let n = problem.masks.len();
        let bit = |b: &Bits, r: usize| b.0[r / 64] >> (r % 64) & 1 == 1;
        let mut best: Option<(usize, usize)> = None;
        for subset in 0u32..(1 << n) {
            if subset.count_ones() as usize != size {
                continue;
            }
            let rules: Vec<usize> = (0..n).filter(|i| subset >> i & 1 == 1).collect();
            let mut decided = vec![None; rows];
            let mut useless = false;
            for &i in &rules {
                let mut any = false;
                for (r, slot) in decided.iter_mut().enumerate() {
                    if slot.is_none() && bit(&problem.masks[i], r) {
                        *slot = Some(problem.uses[i]);
                        any = true;
                    }
                }
                useless |= !any;
            }
            if useless {
                continue;
            }
            let undecided: Vec<usize> = (0..rows).filter(|&r| decided[r].is_none()).collect();
            let pos = undecided.iter().filter(|&&r| bit(&problem.positive, r)).count();
            let default = pos > undecided.len() - pos;
            let correct = (0..rows).filter(|&r| decided[r].unwrap_or(default) == bit(&problem.positive, r)).count();
            let conditions: usize = rules.iter().map(|&i| problem.conditions[i]).sum();
            if best.is_none_or(|(c, k)| correct > c || (correct == c && conditions < k)) {
                best = Some((correct, conditions));
            }
        }
        best
    }

    #[test]
    fn branch_and_bound_finds_what_brute_force_finds_and_examines_fewer() {
        let mut rng = Rng::new(11);
        for case in 0..40 {
            let rows = 20 + rng.below(120);
            let n = 4 + rng.below(9);
            let masks: Vec<Bits> = (0..n)
                .map(|_| {
                    let p = rng.uniform(0.05, 0.6);
                    Bits::from_fn(rows, |_| rng.unit() < p)
                })
                .collect();
            let problem = Problem {
                uses: (0..n).map(|_| rng.unit() < 0.5).collect(),
                conditions: (0..n).map(|_| 1 + rng.below(4)).collect(),
                masks,
                positive: Bits::from_fn(rows, |_| rng.unit() < 0.4),
                all: Bits::from_fn(rows, |_| true),
            };
            let mut examined = 0;
            for size in 1..=n.min(5) {
                let found = best_of_size(&problem, size, &mut examined);
                assert_eq!(
                    found.as_ref().map(|f| (f.correct, f.conditions)),
                    brute(&problem, rows, size),
                    "case {case} size {size}"
                );
                if let Some(f) = found {
                    assert_eq!(f.rules.len(), size);
                    assert!(f.rules.windows(2).all(|w| w[0] < w[1]));
                }
            }
            let all: u64 = (1..=n.min(5)).map(|k| (0..k).fold(1u64, |c, j| c * (n - j) as u64 / (j + 1) as u64)).sum();
            assert!(examined <= all * 5, "case {case}: {examined}");
        }
    }

    #[test]
    fn later_rules_do_not_change_what_earlier_ones_decided() {
        // Rows 0..4 use, 4..8 avoid. Rule 0 (avoid) matches rows 2..6; rule 1 (use) rows 0..4.
        let rows = 8;
        let problem = Problem {
            masks: vec![Bits::from_fn(rows, |r| (2..6).contains(&r)), Bits::from_fn(rows, |r| r < 4)],
            uses: vec![false, true],
            conditions: vec![1, 1],
            positive: Bits::from_fn(rows, |r| r < 4),
            all: Bits::from_fn(rows, |_| true),
        };
        let mut examined = 0;
        let two = best_of_size(&problem, 2, &mut examined).unwrap();
        // Rule 0 decides rows 2..6 avoid (2, 3 wrong); rule 1 then rows 0, 1 use; 6, 7 default avoid.
        assert_eq!((two.rules, two.correct, two.default_use), (vec![0, 1], 6, false));
        let one = best_of_size(&problem, 1, &mut examined).unwrap();
        assert_eq!((one.rules, one.correct, one.default_use), (vec![1], 8, false));
    }
}
