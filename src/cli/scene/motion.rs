//! `irsc plan --motion --svg FILE`: the member's top-down picture at its start configuration
//! with the accepted path drawn over it — each robot's base path, each object's moves from where
//! it stood to where the path puts it down, and every keyframe at its gripper, numbered by step.

use irs::geom::frames::{FrameKind, Frames};
use irs::geom::kinematics::Pose;
use irs::lgp::skeleton::Constraint;
use irs::lgp::Lgp;
use irs::model::Instance;

use super::{picture, Overlay, OverlayLine};

/// The picture as SVG text, or why the scene has no frame tree.
pub fn motion_picture(instance: &Instance, lgp: &Lgp) -> Result<String, String> {
    let frames = Frames::new(instance).map_err(|failure| failure.to_string())?;
    let collisions = irs::geom::collision::Collisions::new(&frames);
    let start = frames.start();
    let mut poses = frames.pose_buffer();
    frames.forward(&start, &mut poses);
    let mut overlay = Overlay::default();
    let Some(path) = &lgp.path else {
        return Ok(picture(instance, &frames, &collisions, &poses, &overlay).to_string());
    };
    let xy = |poses: &[Pose], frame: usize| poses.get(frame).map(|p| (p.translation.x, p.translation.y));
    // Every configuration's poses in the tree without attachments: robots' frames do not depend
    // on the mode, and only theirs are read.
    let mut along = Vec::with_capacity(path.configurations.len() + 1);
    along.push(poses.clone());
    for q in &path.configurations {
        let mut at = frames.pose_buffer();
        frames.forward(q, &mut at);
        along.push(at);
    }
    for (index, frame) in frames.frames.iter().enumerate() {
        if matches!(frame.kind, FrameKind::Base { .. }) {
            let points: Vec<(f64, f64)> = along.iter().filter_map(|p| xy(p, index)).collect();
            overlay.lines.push(OverlayLine { class: "base-path", colour: "#1565c0", points });
        }
    }
    // Each object's moves: from where it stands to its gripper at each release keyframe.
    let steps = path.steps.max(1);
    let mut objects: Vec<(String, (f64, f64))> = Vec::new();
    for (number, switch) in lgp.skeleton.switches.iter().enumerate() {
        let Some(keyframe) = along.get((number + 1) * steps) else { continue };
        let gripper = switch.constraints.iter().find_map(|c| match c {
            Constraint::Grasp { gripper, .. }
            | Constraint::Release { gripper, .. }
            | Constraint::Reach { gripper, .. }
            | Constraint::HandOver { giver: gripper, .. } => Some(gripper.as_str()),
            Constraint::Pour { container, .. } => Some(container.as_str()),
            Constraint::RestOn { .. } => None,
        });
        let Some(at) = gripper.and_then(|g| frames.frame_index(g)).and_then(|g| xy(keyframe, g)) else { continue };
        overlay.marks.push(((switch.step + 1).to_string(), at));
        for constraint in &switch.constraints {
            let Constraint::RestOn { object, .. } = constraint else { continue };
            let from = match objects.iter().position(|(name, _)| name == object) {
                Some(i) => objects.remove(i).1,
                None => match frames.frame_index(object).and_then(|f| xy(&poses, f)) {
                    Some(from) => from,
                    None => continue,
                },
            };
            overlay.lines.push(OverlayLine { class: "object-move", colour: "#c62828", points: vec![from, at] });
            objects.push((object.clone(), at));
        }
    }
    Ok(picture(instance, &frames, &collisions, &poses, &overlay).to_string())
}
