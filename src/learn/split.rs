//! The training/validation split: stratified by label, drawn with the seed, the same for the
//! same rows and seed on every machine and thread count.
//!
//! Each label's rows (in table order) are shuffled with the seeded generator, the first
//! `round(n · train)` of them train and the next `round(n · validation)` validate; whatever
//! is left (when the fractions sum to less than 1) is the test rows `irsc eval` holds out.

use crate::random::Rng;

/// The fractions of each label's rows used for training and for validation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fractions {
    pub train: f64,
    pub validation: f64,
}

impl Default for Fractions {
    /// 0.8 training, 0.2 validation.
    fn default() -> Fractions {
        Fractions { train: 0.8, validation: 0.2 }
    }
}

impl Fractions {
    /// `TRAIN,VAL` as `--split` writes it: two numbers in [0, 1], training above 0, their sum
    /// at most 1. The error says what is wrong, for a usage message.
    pub fn parse(text: &str) -> Result<Fractions, String> {
        let (train, validation) =
            text.split_once(',').ok_or_else(|| format!("`{text}` is not two fractions `TRAIN,VAL`"))?;
        let number = |part: &str| -> Result<f64, String> {
            let value: f64 = part.trim().parse().map_err(|_| format!("`{}` is not a number", part.trim()))?;
            if (0.0..=1.0).contains(&value) {
                Ok(value)
            } else {
                Err(format!("`{}` is not a fraction between 0 and 1", part.trim()))
            }
        };
        let fractions = Fractions { train: number(train)?, validation: number(validation)? };
        if fractions.train <= 0.0 {
            return Err("the training fraction must be above 0".to_string());
        }
        // 0.7 + 0.3 is 1.0000000000000002 in binary: a sum that is 1 as written is allowed.
        if fractions.train + fractions.validation > 1.0 + 1e-9 {
            return Err(format!("`{text}` sums to more than 1"));
        }
        Ok(fractions)
    }
}

/// Row indices into the table, each list in ascending order.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Split {
    pub train: Vec<usize>,
    pub validation: Vec<usize>,
}

/// Splits `rows` (indices into `labels`) by label: see the module documentation.
pub fn stratified(labels: &[bool], rows: &[usize], fractions: Fractions, seed: u64) -> Split {
    let mut rng = Rng::new(seed);
    let mut split = Split::default();
    for class in [false, true] {
        let mut members: Vec<usize> =
            rows.iter().copied().filter(|&row| labels.get(row).copied() == Some(class)).collect();
        rng.shuffle(&mut members);
        let n = members.len();
        let train = ((n as f64 * fractions.train).round() as usize).min(n);
        let validation = ((n as f64 * fractions.validation).round() as usize).min(n - train);
        split.train.extend(members.iter().take(train));
        split.validation.extend(members.iter().skip(train).take(validation));
    }
    split.train.sort_unstable();
    split.validation.sort_unstable();
    split
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fractions_parse_and_reject_what_is_no_split() {
        assert_eq!(Fractions::parse("0.8,0.2"), Ok(Fractions { train: 0.8, validation: 0.2 }));
        assert_eq!(Fractions::parse("0.7, 0.3"), Ok(Fractions { train: 0.7, validation: 0.3 }));
        assert_eq!(Fractions::parse("1,0"), Ok(Fractions { train: 1.0, validation: 0.0 }));
        for bad in ["0.8", "a,0.2", "0,0.5", "0.9,0.2", "1.5,0", "0.5,-0.1"] {
            assert!(Fractions::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn the_split_is_stratified_disjoint_and_seeded() {
        let labels: Vec<bool> = (0..50).map(|i| i % 5 == 0).collect();
        let rows: Vec<usize> = (0..50).collect();
        let split = stratified(&labels, &rows, Fractions::default(), 7);
        let count = |rows: &[usize], class: bool| rows.iter().filter(|&&r| labels[r] == class).count();
        assert_eq!((count(&split.train, true), count(&split.train, false)), (8, 32));
        assert_eq!((count(&split.validation, true), count(&split.validation, false)), (2, 8));
        assert!(split.train.iter().all(|r| !split.validation.contains(r)));
        assert_eq!(split, stratified(&labels, &rows, Fractions::default(), 7));
        assert_ne!(split, stratified(&labels, &rows, Fractions::default(), 8));
        let with_test = stratified(&labels, &rows, Fractions { train: 0.6, validation: 0.2 }, 7);
        assert_eq!(with_test.train.len() + with_test.validation.len(), 40);
    }
}
