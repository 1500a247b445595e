//! W0107 `lint-budget`: a lint that stopped early because its work budget ran out.
//!
//! ## What it does
//! The lints whose work grows with rules × members (`rule-never-matches` evaluates every rule on
//! every member; `action-never-fires` explores every member's relaxed reachable states) each
//! have a budget of evaluation steps per check: a condition evaluated, a binding of its variables
//! visited, a grounding of an action tried, a fact compared. When the budget runs out the lint
//! stops, claims nothing about what it did not reach, and reports here what it skipped.
//!
//! ## Why is this bad?
//! Nothing is wrong with the input; but what the lint skipped is unchecked. The budget is
//! counted in steps, not seconds, so that the same input is checked the same way on every
//! machine and at every thread count.
//!
//! ## Example
//! ```irs
//! problem many for serving
//! param n in 1..5000            # 5,000 members × 10,000 rules
//! ```
//!
//! ## Use instead
//! Check a smaller family (narrow the `param` ranges) or fewer rules at once.

use std::cell::Cell;

use crate::diag::{Code, Severity};

pub static LINT_BUDGET: Code = Code {
    code: "W0107",
    name: "lint-budget",
    severity: Severity::Warning,
    summary: "a lint stopped early: its budget of evaluation steps ran out, and what it skipped is unchecked",
    why: "the lints that grow with rules times members are bounded so that `check` ends in seconds on any input; nothing is claimed about what they did not reach",
    example: "problem many for serving\nparam n in 1..5000",
    fix: "check a smaller family (narrow the `param` ranges) or fewer rules at once",
};

/// The steps each budgeted lint may take in one check. A release build takes about
/// 20-40 ns a step on the 2-core CI machine, so the budget costs at most one or two seconds;
/// the bundled tasks and 10,000 generated rules over them take under a tenth of it.
pub const LINT_BUDGET_STEPS: u64 = 50_000_000;

/// What is left of one lint's budget.
#[derive(Debug)]
pub struct Budget {
    total: u64,
    left: Cell<u64>,
}

impl Budget {
    pub fn new(total: u64) -> Budget {
        Budget { total, left: Cell::new(total) }
    }

    pub fn total(&self) -> u64 {
        self.total
    }

    pub fn left(&self) -> u64 {
        self.left.get()
    }

    /// Spends `steps` (at most what is left).
    pub fn spend(&self, steps: u64) {
        self.left.set(self.left.get().saturating_sub(steps));
    }

    pub fn exhausted(&self) -> bool {
        self.left.get() == 0
    }
}

impl Default for Budget {
    fn default() -> Budget {
        Budget::new(LINT_BUDGET_STEPS)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::lints::test_support::check_with_budget;
    use crate::diag::Diag;

    const DOMAIN: &str = "domain d\ntype item\ntype tray\ntype table\nconstant dining: table\npredicate on(s: table, o: item)\npredicate loaded(t: tray)\npredicate broken(t: tray)\naction load(t: tray)\n  eff loaded(t)\naction fix(t: tray)\n  pre broken(t)\n  eff loaded(t)\naction put(s: table, o: item)\n  eff on(s, o)\nauxiliary tray(t: tray)\n  prepare loaded(t)\n  share load\n";
    const PROBLEM: &str = "problem p for d\nparam n in 1..3\nobject o{i}: item for i in 1..n\nobject t: tray\ngoal on(dining, o{i}) for i in 1..n\n";

    /// Ten rules that match no member (each asks for more items than any member has).
    fn rules() -> String {
        let mut text = String::from("rules r for d\n");
        for i in 0..10 {
            text.push_str(&format!("rule r{i}: use tray\n  when count(o: item) > {}\n", 3 + i));
        }
        text
    }

    fn diags(steps: u64) -> Vec<Diag> {
        let rules = rules();
        check_with_budget(&[("d.irsd", DOMAIN), ("p.irsp", PROBLEM), ("r.irs", rules.as_str())], steps)
    }

    fn with_code<'d>(diags: &'d [Diag], code: &str) -> Vec<&'d Diag> {
        diags.iter().filter(|d| d.code.code == code).collect()
    }

    #[test]
    fn with_the_default_budget_nothing_is_skipped() {
        let diags = diags(LINT_BUDGET_STEPS);
        assert!(with_code(&diags, "W0107").is_empty());
        assert_eq!(with_code(&diags, "W0105").len(), 10);
        // `fix` needs a broken tray, which no member has and no action adds.
        assert_eq!(with_code(&diags, "W0103").len(), 1);
    }

    #[test]
    fn an_exhausted_budget_stops_the_lints_and_says_what_they_skipped() {
        // Enough for the first rules' evaluations on the members, not for all ten.
        let diags = diags(20);
        let stopped = with_code(&diags, "W0107");
        assert_eq!(stopped.len(), 2, "{stopped:?}");
        let rules = stopped.iter().find(|d| d.message.starts_with("`rule-never-matches`")).unwrap();
        let never = with_code(&diags, "W0105");
        // What was evaluated is reported; what was skipped is not claimed.
        assert!(!never.is_empty() && never.len() < 10, "{never:?}");
        assert_eq!(
            rules.message,
            format!("`rule-never-matches` checked {} of 10 rules on the members, then stopped", never.len())
        );
        assert!(rules.primary.text.contains("budget of 20 evaluation steps"), "{}", rules.primary.text);
        assert_eq!(rules.help.as_deref(), Some(LINT_BUDGET.fix));
        // The reachability lint has a budget of its own and ran out in the third member: it
        // claims no action never fires.
        let actions = stopped.iter().find(|d| d.message.starts_with("`action-never-fires`")).unwrap();
        assert_eq!(actions.message, "`action-never-fires` explored 2 of 3 members, then stopped");
        assert!(actions.primary.text.contains("1 action not seen firing is not reported"), "{}", actions.primary.text);
        assert!(with_code(&diags, "W0103").is_empty());
    }

    #[test]
    fn the_same_budget_stops_at_the_same_place() {
        let render = |diags: Vec<Diag>| crate::diag::render::plain(&diags);
        assert_eq!(render(diags(20)), render(diags(20)));
        assert_ne!(render(diags(20)), render(diags(40)));
    }

    #[test]
    fn spending_saturates_and_exhausts() {
        let budget = Budget::new(10);
        budget.spend(4);
        assert_eq!(budget.left(), 6);
        assert!(!budget.exhausted());
        budget.spend(100);
        assert_eq!(budget.left(), 0);
        assert!(budget.exhausted());
        assert_eq!(budget.total(), 10);
    }
}
