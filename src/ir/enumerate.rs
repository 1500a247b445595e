//! The one enumerator of variable bindings: a mixed-radix odometer with an explicit overflow.
//!
//! Quantifiers, counts and `_` arguments range over every combination of objects of their
//! types. Every stage that enumerates them goes through [`each_combination`], so a limit ends
//! the enumeration the same way everywhere: with [`Enumerated::Overflow`], which the caller must
//! handle, never with a silently partial result.

/// How an enumeration ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Enumerated {
    /// Every combination was visited.
    Complete,
    /// The visitor asked to stop.
    Stopped,
    /// The limit was reached before every combination was visited.
    Overflow,
}

/// More bindings than a limit allows: the evaluation has no defined result.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Overflow {
    pub limit: usize,
}

/// Calls `visit` with every combination of one value per domain, the last domain varying
/// fastest, until `visit` returns false or `limit` combinations have been visited. No
/// domains give one empty combination; an empty domain gives none.
pub fn each_combination<T: Copy>(domains: &[&[T]], limit: usize, visit: &mut dyn FnMut(&[T]) -> bool) -> Enumerated {
    if domains.iter().any(|d| d.is_empty()) {
        return Enumerated::Complete;
    }
    let mut odometer = vec![0usize; domains.len()];
    let mut combination: Vec<T> = domains.iter().filter_map(|d| d.first().copied()).collect();
    let mut visited = 0usize;
    loop {
        if visited >= limit {
            return Enumerated::Overflow;
        }
        visited += 1;
        if !visit(&combination) {
            return Enumerated::Stopped;
        }
        // Advance the odometer, last position fastest; done when it wraps around.
        let mut advanced = false;
        for ((digit, domain), value) in odometer.iter_mut().zip(domains).zip(combination.iter_mut()).rev() {
            *digit += 1;
            if let Some(next) = domain.get(*digit) {
                *value = *next;
                advanced = true;
                break;
            }
            *digit = 0;
            if let Some(first) = domain.first() {
                *value = *first;
            }
        }
        if !advanced {
            return Enumerated::Complete;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{each_combination, Enumerated};

    fn collect(domains: &[&[u8]], limit: usize) -> (Vec<Vec<u8>>, Enumerated) {
        let mut out = Vec::new();
        let end = each_combination(domains, limit, &mut |c| {
            out.push(c.to_vec());
            true
        });
        (out, end)
    }

    #[test]
    fn combinations_come_in_order_last_fastest() {
        let (all, end) = collect(&[&[1, 2], &[7, 8, 9]], 100);
        assert_eq!(all, vec![vec![1, 7], vec![1, 8], vec![1, 9], vec![2, 7], vec![2, 8], vec![2, 9]]);
        assert_eq!(end, Enumerated::Complete);
    }

    #[test]
    fn no_domains_is_one_empty_combination_and_an_empty_domain_is_none() {
        assert_eq!(collect(&[], 10), (vec![vec![]], Enumerated::Complete));
        assert_eq!(collect(&[&[1], &[]], 10), (vec![], Enumerated::Complete));
    }

    #[test]
    fn the_limit_is_an_overflow_not_a_partial_success() {
        let (seen, end) = collect(&[&[1, 2], &[3, 4]], 3);
        assert_eq!(seen.len(), 3);
        assert_eq!(end, Enumerated::Overflow);
        // Exactly the limit is still complete.
        assert_eq!(collect(&[&[1, 2], &[3, 4]], 4).1, Enumerated::Complete);
        let mut calls = 0;
        let end = each_combination(&[&[1u8, 2, 3]], 10, &mut |_| {
            calls += 1;
            calls < 2
        });
        assert_eq!((calls, end), (2, Enumerated::Stopped));
    }
}
