//! `irsc scene DOMAIN PROBLEM`: a member's frames, configuration, signed distances and (with
//! `--jacobian`) a frame's Jacobian at a configuration, and (with `--svg`) a top-down picture.

use std::path::PathBuf;

use nalgebra::{Point3, Vector3};
use serde_json::{json, Map, Value};
use svg::node::element::{Circle, Group, Line, Polygon, Polyline, Rectangle, Text as SvgText};
use svg::Document;

use irs::geom::codes::VALUE_OUTSIDE_LIMITS;
use irs::geom::collision::{Collisions, Distance};
use irs::geom::frames::{FrameKind, Frames, Jacobian};
use irs::geom::kinematics::Pose;
use irs::model::{Instance, Shape};
use irs::output::{self, Existing};

mod labels;
mod motion;

pub use motion::motion_picture;

use crate::cli::{err, finish, internal, load_member, out, output_failure, usage, Ctx, ExitStatus, Format, MemberArgs};

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub member: MemberArgs,

    /// Configuration values: `pr2.base_x=0.5,pr2.r_elbow_flex=-1.2` (radians or metres; any float
    /// syntax); the start configuration elsewhere.
    #[arg(long, value_name = "ROBOT.JOINT=V,...")]
    pub q: Option<String>,

    /// Also print the 6 × n Jacobian (position, then angular velocity) of this frame's origin.
    #[arg(long, value_name = "FRAME")]
    pub jacobian: Option<String>,

    /// Write a top-down SVG picture of the member to FILE.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,

    /// Replace an existing `--svg` file.
    #[arg(long, requires = "svg")]
    pub force: bool,
}

pub fn run(ctx: &Ctx, args: Args) -> ExitStatus {
    finish(run_inner(ctx, args))
}

fn run_inner(ctx: &Ctx, args: Args) -> Result<ExitStatus, ExitStatus> {
    if let Some(path) = &args.svg {
        let existing = if args.force { Existing::Overwrite } else { Existing::Refuse };
        output::check_file(path, existing, false).map_err(|failure| output_failure(&failure))?;
    }
    let task = load_member(ctx, &args.member, "show")?;
    let instance = task.instance().ok_or(ExitStatus::Error)?;
    let frames = Frames::new(instance).map_err(|failure| internal(&format!("{failure} ({})", failure.code().code)))?;
    let mut q = frames.start();
    let mut warnings = Vec::new();
    if let Some(text) = &args.q {
        set_values(&frames, text, &mut q, &mut warnings)?;
    }
    let jacobian_frame = match &args.jacobian {
        None => None,
        Some(name) => Some(frames.frame_index(name).ok_or_else(|| {
            usage(&format!("unknown frame `{name}`"), "name a body, joint, gripper or `ROBOT.base` of the member")
        })?),
    };
    let mut poses = frames.pose_buffer();
    frames.forward(&q, &mut poses);
    let collisions = Collisions::new(&frames);
    let mut distances = Vec::new();
    collisions.all(&poses, &mut distances);
    let jacobian = jacobian_frame.map(|index| {
        let mut j = Jacobian::zeros(frames.variables.len());
        let point = poses.get(index).map_or_else(Point3::origin, |p| Point3::from(p.translation.vector));
        frames.jacobian(&poses, index, &point, &mut j);
        (index, j)
    });
    if let Some(path) = &args.svg {
        let picture = picture(instance, &frames, &collisions, &poses, &Overlay::default());
        output::write_atomically(path, picture.to_string().as_bytes()).map_err(|failure| output_failure(&failure))?;
    }
    let view = View { instance, frames: &frames, collisions: &collisions, poses: &poses, q: &q, distances: &distances };
    match ctx.format {
        Format::Json => {
            let mut document = view.json(jacobian.as_ref());
            if let Some(map) = document.as_object_mut() {
                map.insert("warnings".into(), json!(warnings));
            }
            let text =
                serde_json::to_string_pretty(&document).map_err(|e| internal(&format!("cannot serialise: {e}")))?;
            out(&(text + "\n"))?;
        }
        Format::Human => {
            for warning in &warnings {
                err(&format!("warning[{} {}]: {warning}\n", VALUE_OUTSIDE_LIMITS.code, VALUE_OUTSIDE_LIMITS.name));
            }
            out(&view.human(jacobian.as_ref()))?;
            if let Some(path) = &args.svg {
                out(&format!("wrote {}\n", path.display()))?;
            }
        }
    }
    Ok(ExitStatus::Clean)
}

/// Applies `--q`: `ROBOT.JOINT=V,...`; an unknown or fixed joint or a value that is not a number
/// is a usage error, a value outside the limits a warning.
fn set_values(frames: &Frames, text: &str, q: &mut [f64], warnings: &mut Vec<String>) -> Result<(), ExitStatus> {
    for entry in text.split(',').map(str::trim).filter(|e| !e.is_empty()) {
        let Some((name, value)) = entry.split_once('=') else {
            return Err(usage(
                &format!("`{entry}` in `--q` is not `ROBOT.JOINT=VALUE`"),
                "e.g. `--q pr2.r_elbow_flex=-1.2`",
            ));
        };
        let (name, value) = (name.trim(), value.trim());
        let Some(index) = frames.variable_index(name) else {
            let fixed = frames.frames.iter().any(|f| name.split_once('.').is_some_and(|(_, joint)| f.name == joint));
            let why = if fixed { "is a fixed joint, which has no value" } else { "is not a configuration variable" };
            let names: Vec<&str> = frames.variables.iter().map(|v| v.name.as_str()).collect();
            let help = match irs::diag::did_you_mean(name, names.iter().copied()) {
                Some(near) => format!("did you mean `{near}`?"),
                None => format!("the variables are {}", names.join(", ")),
            };
            return Err(usage(&format!("`{name}` in `--q` {why}"), &help));
        };
        let value: f64 = value.parse().ok().filter(|v: &f64| v.is_finite()).ok_or_else(|| {
            usage(
                &format!("`{value}` in `--q` is not a finite number"),
                "write radians or metres, e.g. `-1.2` or `1e-3`",
            )
        })?;
        if let Some((lo, hi)) = frames.variables.get(index).and_then(|v| v.limits) {
            if value < lo || value > hi {
                warnings.push(format!("`{name}` = {value} is outside its limits [{lo}, {hi}]"));
            }
        }
        if let Some(slot) = q.get_mut(index) {
            *slot = value;
        }
    }
    Ok(())
}

struct View<'v> {
    instance: &'v Instance,
    frames: &'v Frames,
    collisions: &'v Collisions,
    poses: &'v [Pose],
    q: &'v [f64],
    distances: &'v [Distance],
}

fn triple(v: &Vector3<f64>) -> Value {
    json!([v.x, v.y, v.z])
}

impl View<'_> {
    fn collider_name(&self, index: usize) -> &str {
        self.collisions
            .colliders
            .get(index)
            .and_then(|c| self.frames.frames.get(c.frame))
            .map_or("?", |f| f.name.as_str())
    }

    fn json(&self, jacobian: Option<&(usize, Jacobian)>) -> Value {
        let mut frames = Map::new();
        for (frame, pose) in self.frames.frames.iter().zip(self.poses) {
            let r = pose.rotation;
            frames.insert(
                frame.name.clone(),
                json!({ "position": triple(&pose.translation.vector), "quaternion": [r.w, r.i, r.j, r.k] }),
            );
        }
        let mut q = Map::new();
        for (variable, value) in self.frames.variables.iter().zip(self.q) {
            q.insert(variable.name.clone(), json!(value));
        }
        let distances: Vec<Value> = self
            .distances
            .iter()
            .map(|d| {
                json!({
                    "a": self.collider_name(d.a), "b": self.collider_name(d.b), "distance": d.distance,
                    "point_a": triple(&d.point_a.coords), "point_b": triple(&d.point_b.coords), "normal": triple(&d.normal),
                })
            })
            .collect();
        let mut document = json!({
            "problem": self.instance.problem, "member": self.instance.member,
            "frames": frames, "q": q, "distances": distances,
        });
        if let (Some((index, j)), Some(map)) = (jacobian, document.as_object_mut()) {
            let name = self.frames.frames.get(*index).map_or("", |f| f.name.as_str());
            let columns: Vec<&str> = self.frames.variables.iter().map(|v| v.name.as_str()).collect();
            let rows: Vec<&[f64]> = (0..6).map(|row| j.row(row)).collect();
            map.insert("jacobian".into(), json!({ "frame": name, "columns": columns, "rows": rows }));
        }
        document
    }

    fn human(&self, jacobian: Option<&(usize, Jacobian)>) -> String {
        let mut text = format!(
            "scene of `{}`: {} frames, {} variables, {} checked pairs\n",
            self.instance.member,
            self.frames.frames.len(),
            self.frames.variables.len(),
            self.distances.len()
        );
        text.push_str("frames (world position, m):\n");
        for (frame, pose) in self.frames.frames.iter().zip(self.poses) {
            let t = pose.translation.vector;
            text.push_str(&format!("  {:<24} ({:.4}, {:.4}, {:.4})\n", frame.name, t.x, t.y, t.z));
        }
        if !self.q.is_empty() {
            text.push_str("q:\n");
            for (variable, value) in self.frames.variables.iter().zip(self.q) {
                text.push_str(&format!("  {:<24} {value:.4}\n", variable.name));
            }
        }
        let mut closest: Vec<&Distance> = self.distances.iter().collect();
        closest.sort_by(|a, b| a.distance.total_cmp(&b.distance));
        let colliding = closest.iter().filter(|d| d.distance < 0.0).count();
        text.push_str(&format!("distances: {colliding} in collision; the closest pairs:\n"));
        for d in closest.iter().take(5) {
            text.push_str(&format!(
                "  {} – {}: {:.4} m\n",
                self.collider_name(d.a),
                self.collider_name(d.b),
                d.distance
            ));
        }
        if let Some((index, j)) = jacobian {
            let name = self.frames.frames.get(*index).map_or("", |f| f.name.as_str());
            text.push_str(&format!("jacobian of `{name}` (rows x y z wx wy wz):\n"));
            for (column, variable) in self.frames.variables.iter().enumerate() {
                let values: Vec<String> = (0..6).map(|row| format!("{:8.4}", j.get(row, column))).collect();
                text.push_str(&format!("  {:<24} {}\n", variable.name, values.join(" ")));
            }
        }
        text
    }
}

/// Pixels per metre of the picture.
const SCALE: f64 = 100.0;

/// The top-down picture: furniture grey, objects red, goal regions (bodies the goal names that
/// the initial state does not) green, robots blue with their arms as polylines through their
/// frames, every body and robot named.
/// Marks drawn over the scene, in world x and y: dashed polylines and labelled points.
#[derive(Default)]
struct Overlay {
    lines: Vec<OverlayLine>,
    marks: Vec<(String, (f64, f64))>,
}

/// A dashed polyline with its SVG class and colour.
struct OverlayLine {
    class: &'static str,
    colour: &'static str,
    points: Vec<(f64, f64)>,
}

fn picture(
    instance: &Instance,
    frames: &Frames,
    collisions: &Collisions,
    poses: &[Pose],
    overlay: &Overlay,
) -> Document {
    let mut outlines: Vec<(usize, Vec<(f64, f64)>)> = Vec::new();
    for (index, collider) in collisions.colliders.iter().enumerate() {
        outlines
            .push((collider.frame, footprint(&collider_shape(frames, collider.frame), &collisions.pose(poses, index))));
    }
    let points = outlines
        .iter()
        .flat_map(|(_, o)| o.iter().copied())
        .chain(poses.iter().map(|p| (p.translation.x, p.translation.y)))
        .chain(overlay.lines.iter().flat_map(|line| line.points.iter().copied()))
        .chain(overlay.marks.iter().map(|(_, at)| *at));
    let (mut min_x, mut min_y, mut max_x, mut max_y) =
        (f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
    for (x, y) in points {
        (min_x, min_y, max_x, max_y) = (min_x.min(x), min_y.min(y), max_x.max(x), max_y.max(y));
    }
    if !min_x.is_finite() {
        (min_x, min_y, max_x, max_y) = (0.0, 0.0, 1.0, 1.0);
    }
    let margin = 0.3;
    // SVG's y grows downwards; the world's y upwards.
    // Tenths of a pixel are plenty and keep the file readable.
    let tenth = |v: f64| (v * 10.0).round() / 10.0;
    let map = |(x, y): (f64, f64)| (tenth((x - min_x + margin) * SCALE), tenth((max_y - y + margin) * SCALE));
    let width = (max_x - min_x + 2.0 * margin) * SCALE;
    let height = (max_y - min_y + 2.0 * margin) * SCALE;
    // Facts name objects; a body is found through the object it is declared `of`.
    let goal_regions: Vec<&str> = instance
        .object_bodies()
        .filter(|(object, _)| instance.goal.iter().any(|g| g.atom.args.iter().any(|a| a == object)))
        .filter(|(object, _)| !instance.init.iter().any(|atom| atom.args.iter().any(|a| a == object)))
        .map(|(_, body)| body.name.as_str())
        .collect();
    let colour = |frame: usize| match frames.frames.get(frame).map(|f| (f.kind, f.name.as_str())) {
        Some((_, name)) if goal_regions.contains(&name) => ("#8fd694", "#2e7d32"),
        Some((FrameKind::Body { support: Some(_) }, _)) => ("#ef9a9a", "#c62828"),
        Some((FrameKind::Body { support: None }, _)) | None => ("#d6d6d6", "#616161"),
        Some(_) => ("#90caf9", "#1565c0"),
    };
    // A white ground, so the picture reads the same in a viewer with a dark background.
    let mut document = Document::new()
        .set("viewBox", (0.0, 0.0, width, height))
        .set("width", width)
        .set("height", height)
        .add(Rectangle::new().set("width", "100%").set("height", "100%").set("fill", "white"));
    let mut shapes = Group::new().set("stroke-width", 1.5);
    // Furniture first, so objects and robots are drawn over it.
    outlines.sort_by_key(|(frame, _)| {
        !matches!(frames.frames.get(*frame).map(|f| f.kind), Some(FrameKind::Body { support: None }))
    });
    for (frame, outline) in &outlines {
        let (fill, stroke) = colour(*frame);
        let points: Vec<String> = outline.iter().map(|p| map(*p)).map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
        shapes = shapes.add(
            Polygon::new()
                .set("points", points.join(" "))
                .set("fill", fill)
                .set("stroke", stroke)
                .set("fill-opacity", 0.8),
        );
    }
    document = document.add(shapes);
    // Each robot's arm: its frames' origins from the base along the tree.
    for (robot, _) in frames.robots.iter().enumerate() {
        for (index, frame) in frames.frames.iter().enumerate() {
            let mine =
                matches!(frame.kind, FrameKind::Link { robot: r } | FrameKind::Gripper { robot: r } if r == robot);
            let (Some(parent), true) = (frame.parent, mine) else { continue };
            let (Some(a), Some(b)) = (poses.get(parent), poses.get(index)) else { continue };
            let (x1, y1) = map((a.translation.x, a.translation.y));
            let (x2, y2) = map((b.translation.x, b.translation.y));
            document = document.add(
                Line::new()
                    .set("x1", x1)
                    .set("y1", y1)
                    .set("x2", x2)
                    .set("y2", y2)
                    .set("stroke", "#0d47a1")
                    .set("stroke-width", 3),
            );
            if matches!(frame.kind, FrameKind::Gripper { .. }) {
                document = document.add(Circle::new().set("cx", x2).set("cy", y2).set("r", 4).set("fill", "#0d47a1"));
            }
        }
    }
    for OverlayLine { class, colour, points } in &overlay.lines {
        let points: Vec<String> = points.iter().map(|p| map(*p)).map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
        document = document.add(
            Polyline::new()
                .set("class", *class)
                .set("points", points.join(" "))
                .set("fill", "none")
                .set("stroke", *colour)
                .set("stroke-width", 2)
                .set("stroke-dasharray", "6 3"),
        );
    }
    let mut marks =
        Group::new().set("class", "keyframes").set("font-family", "sans-serif").set("font-size", labels::FONT);
    for (text, at) in &overlay.marks {
        let (x, y) = map(*at);
        marks = marks
            .add(Circle::new().set("class", "keyframe").set("cx", x).set("cy", y).set("r", 5).set("fill", "#ff6f00"))
            .add(SvgText::new(text.clone()).set("x", tenth(x + 7.0)).set("y", tenth(y - 7.0)).set("fill", "#e65100"));
    }
    if !overlay.marks.is_empty() {
        document = document.add(marks);
    }
    // The world's axes at its origin, half a metre long, named so they read as axes.
    let (ox, oy) = map((0.0, 0.0));
    let (xx, xy) = map((0.5, 0.0));
    let (yx, yy) = map((0.0, 0.5));
    let axes = Polyline::new()
        .set("points", format!("{yx:.1},{yy:.1} {ox:.1},{oy:.1} {xx:.1},{xy:.1}"))
        .set("fill", "none")
        .set("stroke", "black");
    let axis_names = [("x", (xx + 8.0, xy + 0.3 * labels::FONT)), ("y", (yx, yy - 3.0))];
    // Names: the small, constrained ones (objects, grippers) first, furniture last.
    let mut boxes: Vec<Option<[f64; 4]>> = vec![None; frames.frames.len()];
    for (frame, outline) in &outlines {
        for &(x, y) in outline {
            let (x, y) = map((x, y));
            let b = boxes.get_mut(*frame).and_then(Option::as_mut);
            match b {
                Some(b) => *b = [b[0].min(x), b[1].min(y), b[2].max(x), b[3].max(y)],
                None => {
                    if let Some(slot) = boxes.get_mut(*frame) {
                        *slot = Some([x, y, x, y]);
                    }
                }
            }
        }
    }
    let rank = |kind: FrameKind, name: &str| match kind {
        FrameKind::Body { support: Some(_) } | FrameKind::Gripper { .. } => 0,
        FrameKind::Base { .. } => 1,
        FrameKind::Body { .. } if goal_regions.contains(&name) => 2,
        _ => 3,
    };
    let mut named: Vec<(u8, usize, labels::Wanted)> = Vec::new();
    let mut keep_clear = Vec::new();
    for (index, frame) in frames.frames.iter().enumerate() {
        if !matches!(frame.kind, FrameKind::Body { .. } | FrameKind::Base { .. } | FrameKind::Gripper { .. }) {
            continue;
        }
        let Some(pose) = poses.get(index) else { continue };
        let (x, y) = map((pose.translation.x, pose.translation.y));
        let mark = [x - 4.0, y - 4.0, x + 4.0, y + 4.0];
        let shape = match boxes.get(index).copied().flatten() {
            Some(b) if matches!(frame.kind, FrameKind::Gripper { .. }) => {
                [b[0].min(mark[0]), b[1].min(mark[1]), b[2].max(mark[2]), b[3].max(mark[3])]
            }
            Some(b) => b,
            None => mark,
        };
        let text = match frame.kind {
            FrameKind::Base { robot } => frames.robots.get(robot).cloned().unwrap_or_default(),
            _ => frame.name.clone(),
        };
        let rank = rank(frame.kind, &frame.name);
        if rank == 0 {
            keep_clear.push(shape);
        }
        named.push((rank, index, labels::Wanted { text, shape }));
    }
    named.sort_by_key(|(rank, index, _)| (*rank, *index));
    let wanted: Vec<labels::Wanted> = named.into_iter().map(|(_, _, w)| w).collect();
    let fixed: Vec<[f64; 4]> = axis_names.iter().map(|(text, at)| labels::extent(text, *at)).collect();
    let mut names =
        Group::new().set("font-family", "sans-serif").set("font-size", labels::FONT).set("text-anchor", "middle");
    for (item, (x, y)) in wanted.iter().zip(labels::place(&wanted, &fixed, &keep_clear)) {
        names = names.add(SvgText::new(item.text.clone()).set("x", tenth(x)).set("y", tenth(y)));
    }
    for (text, (x, y)) in axis_names {
        names = names.add(SvgText::new(text).set("x", tenth(x)).set("y", tenth(y)));
    }
    document.add(axes).add(names)
}

/// The shape of the first collision shape on a frame.
fn collider_shape(frames: &Frames, frame: usize) -> Shape {
    frames.frames.get(frame).and_then(|f| f.shapes.first()).map_or(Shape::Sphere { radius: 0.0 }, |c| c.shape.clone())
}

/// The outline of a shape seen from above: the convex hull of its corners (boxes), of its end
/// circles (capsules, cylinders) or its circle (spheres), projected on the floor.
fn footprint(shape: &Shape, pose: &Pose) -> Vec<(f64, f64)> {
    let mut points: Vec<Point3<f64>> = Vec::new();
    // A sphere's outline from above is a circle in the floor's plane whatever its orientation.
    let circle = |centre: Point3<f64>, r: f64, points: &mut Vec<Point3<f64>>| {
        for k in 0..16 {
            let (s, c) = (f64::from(k) * std::f64::consts::TAU / 16.0).sin_cos();
            points.push(centre + Vector3::new(r * c, r * s, 0.0));
        }
    };
    match *shape {
        Shape::Box { size: [x, y, z] } => {
            for corner in 0..8u8 {
                let sign = |bit: u8| if corner & bit == 0 { -0.5 } else { 0.5 };
                points.push(pose * Point3::new(sign(1) * x, sign(2) * y, sign(4) * z));
            }
        }
        Shape::Sphere { radius } => circle(pose * Point3::origin(), radius, &mut points),
        // parry's cylinder stands on y in the collider's pose (turned onto the link's z).
        Shape::Cylinder { radius, height } => {
            for end in [-0.5, 0.5] {
                let centre = pose * Point3::new(0.0, end * height, 0.0);
                for k in 0..16 {
                    let angle = f64::from(k) * std::f64::consts::TAU / 16.0;
                    points.push(centre + pose.rotation * Vector3::new(radius * angle.cos(), 0.0, radius * angle.sin()));
                }
            }
        }
        Shape::Capsule { radius, length } => {
            for end in [-0.5, 0.5] {
                circle(pose * Point3::new(0.0, 0.0, end * length), radius, &mut points);
            }
        }
    }
    hull(points.iter().map(|p| (p.x, p.y)).collect())
}

/// The convex hull of points in the plane (monotone chain), counter-clockwise.
fn hull(mut points: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    points.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    points.dedup();
    if points.len() < 3 {
        return points;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0);
    let chain = |points: &mut dyn Iterator<Item = (f64, f64)>| {
        let mut out: Vec<(f64, f64)> = Vec::new();
        for p in points {
            while let [.., a, b] = out.as_slice() {
                if cross(*a, *b, p) > 0.0 {
                    break;
                }
                out.pop();
            }
            out.push(p);
        }
        out
    };
    let mut lower = chain(&mut points.iter().copied());
    let mut upper = chain(&mut points.iter().rev().copied());
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}
