//! What an arm's kinematics allow, found by forward kinematics over its joint ranges:
//! how far from its base axis the grasp frame can be at each height (the annulus the
//! base search covers), and which tool axis never turns (a SCARA's vertical quill).

use coarm_carry::Rig;
use nalgebra::{Isometry3, Vector3};

/// Joint configurations sampled (a Halton sequence over the joint ranges).
pub const SAMPLES: usize = 4096;

/// Height bands the workspace is summarised in (m).
const BAND: f64 = 0.05;

/// The grasp-frame origins an arm's joints reach, in its base frame, as (ρ, z):
/// distance from the base's z axis and height above the base.
#[derive(Debug, Clone)]
pub struct Workspace {
    points: Vec<(f64, f64)>,
    fixed_axis: Option<(usize, Vector3<f64>)>,
}

impl Workspace {
    /// Samples the arm's joint ranges ([`SAMPLES`] configurations; a joint without
    /// limits turns a whole turn, a prismatic one without limits stays at 0).
    pub fn of(rig: &Rig) -> Workspace {
        let model = rig.model.clone().with_base(Isometry3::identity());
        let mut data = model.new_data();
        let ranges: Vec<(f64, f64)> = model
            .joints()
            .iter()
            .map(
                |j| match (j.limits.has_position_limits(), j.kind.is_rotational()) {
                    (true, _) => (j.limits.lower, j.limits.upper),
                    (false, true) => (-std::f64::consts::PI, std::f64::consts::PI),
                    (false, false) => (0.0, 0.0),
                },
            )
            .collect();
        let mut points = Vec::with_capacity(SAMPLES);
        let mut axes: Vec<[Vector3<f64>; 3]> = Vec::with_capacity(SAMPLES);
        let mut q = vec![0.0; ranges.len()];
        for k in 1..=SAMPLES {
            for (d, (qd, (lo, hi))) in q.iter_mut().zip(&ranges).enumerate() {
                *qd = lo + (hi - lo) * halton(k, PRIMES[d % PRIMES.len()]);
            }
            if model.forward_kinematics(&mut data, &q).is_err() {
                continue;
            }
            let Ok(tool) = data.frame_pose(rig.tool) else {
                continue;
            };
            let grasp = tool * rig.tool_offset;
            let p = grasp.translation.vector;
            points.push((p.x.hypot(p.y), p.z));
            let r = grasp.rotation.to_rotation_matrix();
            axes.push([0, 1, 2].map(|i| r.matrix().column(i).into_owned()));
        }
        let fixed_axis = (0..3).find_map(|i| {
            let first = axes.first()?[i];
            axes.iter()
                .all(|a| (a[i] - first).norm() < 1e-6)
                .then_some((i, first))
        });
        Workspace { points, fixed_axis }
    }

    /// The farthest the grasp frame gets from the base's z axis (m).
    pub fn reach(&self) -> f64 {
        self.points.iter().map(|p| p.0).fold(0.0, f64::max)
    }

    /// The heights the grasp frame reaches, lowest and highest (m above the base).
    pub fn heights(&self) -> (f64, f64) {
        self.points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.1), hi.max(p.1))
            })
    }

    /// The distances from the base axis the grasp frame reaches at `height` above the
    /// base (within half a band of 5 cm), as [ρ_min, ρ_max]; `None` out of its heights.
    pub fn annulus(&self, height: f64) -> Option<(f64, f64)> {
        let near = self
            .points
            .iter()
            .filter(|p| (p.1 - height).abs() <= BAND / 2.0);
        let (lo, hi, n) = near.fold((f64::INFINITY, 0.0f64, 0usize), |(lo, hi, n), p| {
            (lo.min(p.0), hi.max(p.0), n + 1)
        });
        (n > 0).then_some((lo, hi))
    }

    /// The height above the base for a grasp that rises `rise.0 ..= rise.1` (m) from
    /// its start: where the narrowest annulus along the rise is widest (to 1 cm), and
    /// among those the farthest from the heights the arm cannot reach. `None` when no
    /// height holds the whole rise.
    pub fn mounting_height(&self, rise: (f64, f64)) -> Option<f64> {
        let (lo, hi) = self.heights();
        let steps = ((hi - lo) / (BAND / 2.0)).ceil().max(0.0) as usize;
        let mid = 0.5 * (rise.0 + rise.1);
        (0..=steps)
            .map(|k| lo + k as f64 * BAND / 2.0)
            .filter_map(|h| {
                let width = [rise.0, mid, rise.1]
                    .iter()
                    .map(|dz| self.annulus(h + dz).map(|(a, b)| b - a))
                    .collect::<Option<Vec<f64>>>()?
                    .into_iter()
                    .fold(f64::INFINITY, f64::min);
                let room = (h + rise.0 - lo).min(hi - (h + rise.1));
                Some((h, (width * 100.0).round(), room))
            })
            .max_by(|a, b| a.1.total_cmp(&b.1).then(a.2.total_cmp(&b.2)))
            .map(|best| best.0)
    }

    /// A grasp-frame axis (0 = x, 1 = y, 2 = z) that points the same way in the base
    /// frame at every configuration, and that direction: the arm cannot turn it (a
    /// SCARA's tool stays vertical). `None` when every axis turns.
    pub fn fixed_axis(&self) -> Option<(usize, Vector3<f64>)> {
        self.fixed_axis
    }
}

const PRIMES: [usize; 12] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37];

/// The k-th element of the van der Corput sequence in base `b` (one coordinate of a
/// Halton point), in [0, 1).
fn halton(mut k: usize, b: usize) -> f64 {
    let (mut f, mut r) = (1.0, 0.0);
    while k > 0 {
        f /= b as f64;
        r += f * (k % b) as f64;
        k /= b;
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;
    use coarm_scene::Scene;
    use std::path::Path;

    fn rigs(scene: &str) -> Vec<Rig> {
        let path = format!("{}/../../scenes/{scene}", env!("CARGO_MANIFEST_DIR"));
        coarm_carry::rigs(&Scene::load(Path::new(&path)).unwrap()).unwrap()
    }

    #[test]
    fn halton_points_are_the_radical_inverse() {
        // 1, 2, 3 in base 2: 0.1, 0.01, 0.11 (binary), reversed digits.
        assert_eq!([1, 2, 3, 4].map(|k| halton(k, 2)), [0.5, 0.25, 0.75, 0.125]);
        assert!((halton(5, 3) - (2.0 / 3.0 + 1.0 / 9.0)).abs() < 1e-15);
    }

    #[test]
    fn the_scara_reach_is_its_two_link_lengths_and_its_quill_stays_vertical() {
        // The Adept One's links from its URDF: 0.425 m and 0.375 m (sum 0.8 m, the
        // scene's "reach 0.8 m"); its tool z never tilts.
        let adept = &rigs("wang1997_board.toml")[0];
        let ws = Workspace::of(adept);
        assert!(
            ws.reach() <= 0.8 + 1e-9 && ws.reach() > 0.79,
            "{}",
            ws.reach()
        );
        let (axis, dir) = ws.fixed_axis().expect("a SCARA's quill stays vertical");
        assert_eq!(axis, 2);
        assert!(dir.x.abs() < 1e-9 && dir.y.abs() < 1e-9 && (dir.z.abs() - 1.0).abs() < 1e-9);
        // A six-joint PUMA turns every tool axis.
        assert!(
            Workspace::of(&rigs("wang1997_board.toml")[1])
                .fixed_axis()
                .is_none()
        );
    }

    #[test]
    fn a_scara_is_mounted_with_its_lift_inside_its_quill_stroke() {
        // The Adept One's grasp heights are its quill stroke; a 0.1 m lift must fit
        // inside it with the most room at both ends.
        let ws = Workspace::of(&rigs("wang1997_board.toml")[0]);
        let (lo, hi) = ws.heights();
        let h = ws.mounting_height((0.0, 0.1)).unwrap();
        assert!(
            h >= lo && h + 0.1 <= hi,
            "{lo} <= {h} .. {} <= {hi}",
            h + 0.1
        );
        assert!(
            (h - lo - (hi - (h + 0.1))).abs() <= BAND / 2.0,
            "centred: {lo} {h} {hi}"
        );
        assert_eq!(ws.mounting_height((0.0, hi - lo + 0.1)), None);
    }

    #[test]
    fn every_hand_placed_grasp_lies_in_its_arm_s_annulus() {
        for scene in ["wang1997_board.toml", "puma_pair_heavy_box.toml"] {
            let path = format!("{}/../../scenes/{scene}", env!("CARGO_MANIFEST_DIR"));
            let s = Scene::load(Path::new(&path)).unwrap();
            for (arm, rig) in s.arms.iter().zip(coarm_carry::rigs(&s).unwrap()) {
                let base = arm.robot.as_ref().unwrap().base;
                let g = base.inverse() * nalgebra::Point3::from(arm.grasp.offset());
                let (lo, hi) = Workspace::of(&rig)
                    .annulus(g.z)
                    .expect("a height it reaches");
                let rho = g.x.hypot(g.y);
                assert!(
                    lo <= rho && rho <= hi,
                    "{}: {lo} <= {rho} <= {hi}",
                    arm.name
                );
            }
        }
    }
}
