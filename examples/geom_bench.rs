//! The irs side of benches/geometry.py: exports a member's scene to rai's `.g` format, and times
//! the Panda gripper's pose and Jacobian at given configurations and all signed distances of a
//! scene at its start, in one process (so no process start-up is timed).
//!
//! ```text
//! geom_bench export DOMAIN PROBLEM ROBOT|all OUT.g      # the member's frames and shapes for rai
//! geom_bench kinematics DOMAIN PROBLEM ROBOT FRAME CONFIGS OUT   # one configuration a line
//! geom_bench distances DOMAIN PROBLEM all REPEATS
//! ```
//!
//! `ROBOT` keeps only that robot (no bodies): the Panda alone is a 7-joint chain; `all` keeps
//! the whole member.
//!
//! `kinematics` writes one line per configuration to OUT: the frame's position (3), quaternion
//! (w x y z) and position Jacobian (3 × n, row-major), and prints the timing as JSON on stdout.
//! Configurations hold the moving variables of the member's robots in `irsc scene` order.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use nalgebra::Point3;

use irs::driver::task::{load_task, Request};
use irs::geom::collision::{BroadPhase, Collisions};
use irs::geom::frames::{Frames, Jacobian, Motion};
use irs::geom::kinematics::{frame, Pose};
use irs::model::{Instance, Shape};

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize| args.get(i).cloned().ok_or_else(|| format!("missing argument {i}; see the module doc"));
    let mut instance = load(&arg(1)?, &arg(2)?)?;
    let robot = arg(3)?;
    if robot != "all" {
        instance.bodies.clear();
        instance.robots.retain(|r| r.name == robot);
        if instance.robots.is_empty() {
            return Err(format!("no robot `{robot}`"));
        }
    }
    let frames = Frames::new(&instance).map_err(|e| e.to_string())?;
    match arg(0)?.as_str() {
        "export" => std::fs::write(arg(4)?, export(&frames)).map_err(|e| e.to_string()),
        "kinematics" => kinematics(&frames, &arg(4)?, &arg(5)?, &arg(6)?),
        "distances" => distances(&frames, arg(4)?.parse().map_err(|e| format!("{e}"))?),
        other => Err(format!("unknown mode `{other}`")),
    }
}

fn load(domain: &str, problem: &str) -> Result<Instance, String> {
    let request = Request {
        files: Some((PathBuf::from(domain), PathBuf::from(problem))),
        rules: Vec::new(),
        scenario: None,
        no_rules: true,
    };
    let task = load_task(&request).map_err(|_| "the files do not load; run `irsc check` on them".to_string())?;
    task.instance().cloned().ok_or_else(|| "the problem has no member".to_string())
}

/// A pose as rai's 7-vector `[x, y, z, qw, qx, qy, qz]`, exact to the last digit.
fn q7(pose: &Pose) -> String {
    let t = pose.translation.vector;
    let r = pose.rotation;
    format!("[{:e}, {:e}, {:e}, {:e}, {:e}, {:e}, {:e}]", t.x, t.y, t.z, r.w, r.i, r.j, r.k)
}

fn rai_shape(shape: &Shape) -> String {
    match *shape {
        // A plain box: FCL refuses an ssBox of corner radius 0 as a non-convex mesh.
        Shape::Box { size: [x, y, z] } => format!("shape: box, size: [{x:e}, {y:e}, {z:e}]"),
        Shape::Sphere { radius } => format!("shape: sphere, size: [{radius:e}]"),
        Shape::Cylinder { radius, height } => format!("shape: cylinder, size: [{height:e}, {radius:e}]"),
        Shape::Capsule { radius, length } => format!("shape: capsule, size: [{length:e}, {radius:e}]"),
    }
}

/// The frame tree in rai's `.g` format: each frame's origin as its own frame, the joint on a
/// child of it (rai applies a joint's motion to the frame that carries it), and each collision
/// shape as a child frame with `contact: 1`.
fn export(frames: &Frames) -> String {
    let mut out = String::from("# exported by examples/geom_bench.rs from the irs frame tree\n");
    for f in &frames.frames {
        let parent = f.parent.map(|p| frames.frames.get(p).map_or("world".to_string(), |p| p.name.clone()));
        // rai places a root frame by its absolute pose `X`, a child by `Q` relative to its parent.
        let key = if parent.is_some() { "Q" } else { "X" };
        let parent_text = parent.map_or(String::new(), |p| format!("({p})"));
        let start = |var: usize| frames.variables.get(var).map_or(0.0, |v| v.start);
        // rai starts every joint at its `q`, irs at the member's start configuration.
        let joint = match f.motion {
            Motion::Fixed => None,
            Motion::Rotate { var, axis } => Some((var, axis_name("hinge", &axis), format!("{:e}", start(var)))),
            Motion::Slide { var, axis } => Some((var, axis_name("trans", &axis), format!("{:e}", start(var)))),
            Motion::Planar { x, y, theta, .. } => {
                Some((x, "transXYPhi".to_string(), format!("[{:e}, {:e}, {:e}]", start(x), start(y), start(theta))))
            }
        };
        let origin = match f.motion {
            Motion::Planar { z, .. } => frame([0.0, 0.0, z], [0.0; 3]),
            _ => f.origin,
        };
        match joint {
            None => {
                let _ = writeln!(out, "{} {parent_text} {{ {key}: {} }}", f.name, q7(&origin));
            }
            Some((var, kind, q)) => {
                let limits = frames
                    .variables
                    .get(var)
                    .and_then(|v| v.limits)
                    .map_or(String::new(), |(lo, hi)| format!(", limits: [{lo:e}, {hi:e}]"));
                let _ = writeln!(out, "{}_origin {parent_text} {{ {key}: {} }}", f.name, q7(&origin));
                let _ = writeln!(out, "{} ({}_origin) {{ joint: {kind}{limits}, q: {q} }}", f.name, f.name);
            }
        }
        for (k, shape) in f.shapes.iter().enumerate() {
            let local = frame(shape.origin, shape.rpy_deg);
            let _ = writeln!(
                out,
                "{}_shape{k} ({}) {{ Q: {}, {}, contact: 1 }}",
                f.name,
                f.name,
                q7(&local),
                rai_shape(&shape.shape)
            );
        }
    }
    out
}

fn axis_name(prefix: &str, axis: &nalgebra::Unit<nalgebra::Vector3<f64>>) -> String {
    let a = axis.into_inner();
    let name = if a.x.abs() > 0.999_999 {
        "X"
    } else if a.y.abs() > 0.999_999 {
        "Y"
    } else {
        "Z"
    };
    // A negative axis would need a turned origin frame; the bundled robots have none.
    format!("{prefix}{name}")
}

fn kinematics(frames: &Frames, frame_name: &str, configs: &str, out_path: &str) -> Result<(), String> {
    let index = frames.frame_index(frame_name).ok_or_else(|| format!("no frame `{frame_name}`"))?;
    let text = std::fs::read_to_string(configs).map_err(|e| e.to_string())?;
    let configs: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split_whitespace().map(|v| v.parse::<f64>().map_err(|e| e.to_string())).collect())
        .collect::<Result<_, _>>()?;
    let n = frames.variables.len();
    let mut poses = frames.pose_buffer();
    let mut jacobian = Jacobian::zeros(n);
    // The timed loop: pose and Jacobian only, results kept in a preallocated buffer.
    let mut results: Vec<(Pose, Vec<f64>)> = configs.iter().map(|_| (Pose::identity(), vec![0.0; 3 * n])).collect();
    let rounds = 20;
    let mut best = f64::INFINITY;
    for _ in 0..rounds {
        let start = Instant::now();
        for (q, (pose, jpos)) in configs.iter().zip(results.iter_mut()) {
            frames.forward(q, &mut poses);
            let p = poses.get(index).copied().unwrap_or_else(Pose::identity);
            frames.jacobian(&poses, index, &Point3::from(p.translation.vector), &mut jacobian);
            *pose = p;
            jpos.copy_from_slice(jacobian.data.get(..3 * n).unwrap_or(&[]));
        }
        best = best.min(start.elapsed().as_secs_f64());
    }
    let mut out = String::new();
    for (pose, jpos) in &results {
        let t = pose.translation.vector;
        let r = pose.rotation;
        let values: Vec<String> =
            [t.x, t.y, t.z, r.w, r.i, r.j, r.k].iter().chain(jpos.iter()).map(|v| format!("{v:e}")).collect();
        out.push_str(&values.join(" "));
        out.push('\n');
    }
    std::fs::write(out_path, out).map_err(|e| e.to_string())?;
    println!(
        "{{\"configurations\": {}, \"variables\": {n}, \"best_of\": {rounds}, \"seconds\": {best:e}, \"per_call_us\": {:e}}}",
        configs.len(),
        best / configs.len().max(1) as f64 * 1e6
    );
    Ok(())
}

fn distances(frames: &Frames, repeats: usize) -> Result<(), String> {
    let collisions = Collisions::new(frames);
    let mut poses = frames.pose_buffer();
    frames.forward(&frames.start(), &mut poses);
    let mut all = Vec::with_capacity(collisions.pairs.len());
    let mut near = Vec::new();
    let mut broad = BroadPhase::default();
    let time = |f: &mut dyn FnMut()| {
        let mut best = f64::INFINITY;
        for _ in 0..5 {
            let start = Instant::now();
            for _ in 0..repeats {
                f();
            }
            best = best.min(start.elapsed().as_secs_f64() / repeats.max(1) as f64);
        }
        best
    };
    let all_s = time(&mut || collisions.all(&poses, &mut all));
    let near_s = time(&mut || collisions.near(&poses, 0.1, &mut broad, &mut near));
    let listed: Vec<String> = all
        .iter()
        .map(|d| {
            let name = |c: usize| {
                collisions.colliders.get(c).and_then(|c| frames.frames.get(c.frame)).map_or("?", |f| f.name.as_str())
            };
            format!("[\"{}\", \"{}\", {:e}]", name(d.a), name(d.b), d.distance)
        })
        .collect();
    println!(
        "{{\"pairs\": {}, \"all_us\": {:e}, \"near_0.1_us\": {:e}, \"near_pairs\": {}, \"distances\": [{}]}}",
        all.len(),
        all_s * 1e6,
        near_s * 1e6,
        near.len(),
        listed.join(", ")
    );
    Ok(())
}
