//! Where `irsc scene --svg` writes each name: beside its shape, never over another name or a
//! small object, so a picture of a crowded table stays readable.

/// Font size of the names, in pixels.
pub const FONT: f64 = 11.0;

/// A name to place: its text and the picture-space box of the shape it names
/// (`[min_x, min_y, max_x, max_y]`, pixels, y downwards).
#[derive(Debug, Clone)]
pub struct Wanted {
    pub text: String,
    pub shape: [f64; 4],
}

/// The width of a text in the picture's sans-serif font. An estimate from the font's average
/// advance (DejaVu Sans averages about 0.6 em on identifiers), rounded up so that a name drawn
/// by a narrower font still fits its box.
pub fn width(text: &str) -> f64 {
    0.64 * FONT * text.chars().count() as f64
}

/// The box a name takes when its baseline's centre is at `(x, y)` (text-anchor middle).
pub fn extent(text: &str, (x, y): (f64, f64)) -> [f64; 4] {
    let half = width(text) / 2.0;
    [x - half, y - 0.8 * FONT, x + half, y + 0.25 * FONT]
}

/// The area two boxes share.
fn overlap(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    let w = a[2].min(b[2]) - a[0].max(b[0]);
    let h = a[3].min(b[3]) - a[1].max(b[1]);
    if w > 0.0 && h > 0.0 {
        w * h
    } else {
        0.0
    }
}

/// Baseline positions to try for a name, best first: centred on its shape (inside a large
/// shape), just above, just below, to the right, to the left, then ever further above and below.
fn candidates(wanted: &Wanted) -> Vec<(f64, f64)> {
    let [min_x, min_y, max_x, max_y] = wanted.shape;
    let (cx, cy) = ((min_x + max_x) / 2.0, (min_y + max_y) / 2.0);
    let half = width(&wanted.text) / 2.0;
    let line = FONT + 2.0;
    let mut out = vec![
        (cx, cy + 0.3 * FONT),
        (cx, min_y - 3.0),
        (cx, max_y + FONT),
        (max_x + 3.0 + half, cy + 0.3 * FONT),
        (min_x - 3.0 - half, cy + 0.3 * FONT),
        (cx, min_y + FONT + 2.0),
        (cx, max_y - 4.0),
    ];
    for step in 1..=8 {
        let step = f64::from(step) * line;
        out.push((cx, min_y - 3.0 - step));
        out.push((cx, max_y + FONT + step));
    }
    out
}

/// Baseline positions for every name, in `wanted`'s order. Names are placed in the order given
/// (put the most constrained — small objects, grippers — first); each takes its first candidate
/// that overlaps no name placed before it, no `fixed` box (other marks of the picture) and no
/// `keep_clear` box, and, when every candidate collides, the one colliding least.
/// `keep_clear` are the small shapes no name may hide, its own included: a name beside an
/// object, not over it.
pub fn place(wanted: &[Wanted], fixed: &[[f64; 4]], keep_clear: &[[f64; 4]]) -> Vec<(f64, f64)> {
    let mut taken: Vec<[f64; 4]> = fixed.to_vec();
    let mut out = Vec::with_capacity(wanted.len());
    for item in wanted {
        let cost = |at: (f64, f64)| {
            let own = extent(&item.text, at);
            let names: f64 = taken.iter().map(|t| overlap(&own, t)).sum();
            let hidden: f64 = keep_clear.iter().map(|k| overlap(&own, k)).sum();
            names + hidden
        };
        let mut best: Option<((f64, f64), f64)> = None;
        for at in candidates(item) {
            let c = cost(at);
            if best.is_none_or(|(_, b)| c < b) {
                best = Some((at, c));
            }
            if c == 0.0 {
                break;
            }
        }
        let at = best.map_or(((item.shape[0] + item.shape[2]) / 2.0, item.shape[1]), |(at, _)| at);
        taken.push(extent(&item.text, at));
        out.push(at);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wanted(text: &str, shape: [f64; 4]) -> Wanted {
        Wanted { text: text.to_owned(), shape }
    }

    #[test]
    fn names_of_shapes_with_one_centre_do_not_overlap() {
        // A goal region centred on the counter it lies on: the same centre, two names.
        let items = [
            wanted("kitchen_counter_goal", [630.0, 260.0, 670.0, 300.0]),
            wanted("kitchen_counter", [600.0, 130.0, 700.0, 430.0]),
        ];
        let at = place(&items, &[], &[]);
        let a = extent(&items[0].text, at[0]);
        let b = extent(&items[1].text, at[1]);
        assert_eq!(overlap(&a, &b), 0.0, "{a:?} {b:?}");
    }

    #[test]
    fn a_name_keeps_off_fixed_marks_and_small_objects() {
        let object = [100.0, 100.0, 108.0, 108.0];
        let items = [wanted("table", [60.0, 80.0, 150.0, 130.0])];
        let fixed = [extent("x", (105.0, 109.0))];
        let at = place(&items, &fixed, &[object]);
        let own = extent("table", at[0]);
        assert_eq!(overlap(&own, &object), 0.0);
        assert_eq!(overlap(&own, &fixed[0]), 0.0);
    }

    #[test]
    fn a_free_centre_is_taken_first() {
        let items = [wanted("table", [0.0, 0.0, 200.0, 100.0])];
        assert_eq!(place(&items, &[], &[]), vec![(100.0, 50.0 + 0.3 * FONT)]);
    }
}
