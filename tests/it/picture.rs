//! `irsc scene --svg` draws a picture a person can read: on every bundled task no two names
//! overlap, and every name is drawn once.

/// Each `<text x=.. y=..>NAME</text>` of an SVG, as (name, x, y).
fn names(svg: &str) -> Vec<(String, f64, f64)> {
    let mut out = Vec::new();
    for part in svg.split("<text ").skip(1) {
        let attr = |key: &str| -> f64 {
            let start = part.find(&format!("{key}=\"")).unwrap() + key.len() + 2;
            part[start..].split('"').next().unwrap().parse().unwrap()
        };
        let text = part.split_once('>').unwrap().1.split("</text>").next().unwrap().trim();
        out.push((text.to_owned(), attr("x"), attr("y")));
    }
    out
}

#[test]
fn bundled_pictures_name_every_body_once_without_overlapping_names() {
    let dir = std::env::temp_dir().join(format!("irs-picture-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let root = crate::cli::root();
    for task in ["serving", "pouring", "handover"] {
        let path = dir.join(format!("{task}.svg"));
        let domain = format!("domains/{task}/domain.irsd");
        let problem = format!("domains/{task}/{task}.irsp");
        let args = ["scene", &domain, &problem, "--svg", path.to_str().unwrap(), "--force"];
        let run = crate::cli::run_in(&root, &args, &[]);
        assert_eq!(run.code, 0, "{}", run.stderr);
        let svg = std::fs::read_to_string(&path).unwrap();
        let names = names(&svg);
        assert!(names.len() >= 8, "{task}: {names:?}");
        // A box per name at 11 px: about 0.6 em per character, ascent 0.75 em, descent 0.2 em
        // (DejaVu Sans' metrics), so the check does not depend on the placer's own estimate.
        let boxes: Vec<[f64; 4]> = names
            .iter()
            .map(|(text, x, y)| {
                let half = 0.3 * 11.0 * text.chars().count() as f64;
                [x - half, y - 0.75 * 11.0, x + half, y + 0.2 * 11.0]
            })
            .collect();
        for (i, a) in boxes.iter().enumerate() {
            for (j, b) in boxes.iter().enumerate().skip(i + 1) {
                let apart = a[2] <= b[0] || b[2] <= a[0] || a[3] <= b[1] || b[3] <= a[1];
                assert!(apart, "{task}: `{}` at {a:?} overlaps `{}` at {b:?}", names[i].0, names[j].0);
                assert_ne!(names[i].0, names[j].0, "{task}: a name drawn twice");
            }
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
