//! A ring of PUMA 560s around a square plate, generated for any number of arms: arm k
//! stands at angle 2πk/n on a circle of 1.1 m about the plate's centre, faces it, and
//! holds the plate 0.5 m from the centre, 0.15 m above its top face and 0.6 m above and
//! inward of its base (as the PUMA 560 of `scenes/puma_pair_heavy_box.toml`), tool down. Every
//! arm carries 1 kg of the plate (equal shares), so the work per arm is the same for
//! every n; the plate rises 0.1 m in 1 s (quintic, rest to rest).

use coarm_scene::Scene;
use std::fmt::Write;
use std::path::Path;

/// The scene's text with `arms` PUMA 560s, the URDF taken from the folder `robots`, the
/// grasps `grasp_radius` from the plate's centre (0.5 m above; each base 0.6 m further
/// out): at 0.12 m, eight arms' wrists and forearms overlap their neighbours'.
pub fn ring_toml_at(arms: usize, grasp_radius: f64, robots: &Path) -> String {
    let urdf = robots.join("puma560.urdf");
    let mut text = format!(
        "name = \"ring_of_{arms}_puma560\"\ngravity = [0.0, 0.0, -9.81]\nxi = \"equal\"\n\n\
         [object]\nmass = {mass:.1}\nbox = [1.1, 1.1, 0.05]\n\n",
        mass = arms as f64
    );
    let base_radius = grasp_radius + 0.6;
    for k in 0..arms {
        let theta = std::f64::consts::TAU * k as f64 / arms as f64;
        let (c, s) = (theta.cos(), theta.sin());
        // The PUMA 560 faces its base +x: turned by θ + 180° it faces the centre.
        let yaw = theta.to_degrees() + 180.0;
        // R_ic's rows are e_i's axes in object axes: x outward, z down, y = z × x (as
        // the PUMA 560 of scenes/puma_pair_heavy_box.toml, which is arm θ = 180° here).
        let rows = [[c, s, 0.0], [s, -c, 0.0], [0.0, 0.0, -1.0]];
        let _ = write!(
            text,
            "[[arm]]\nname = \"puma{k}\"\nurdf = {urdf:?}\n\
             base = {{ xyz = [{bx:.6}, {by:.6}, -0.425], rpy_deg = [0.0, 0.0, {yaw:.6}] }}\n\
             tool = {{ link = \"tool\" }}\n\
             grasp.L = [{gx:.6}, {gy:.6}, 0.175]\n\
             grasp.R = [{r0}, {r1}, {r2}]\n\n",
            bx = base_radius * c,
            by = base_radius * s,
            gx = grasp_radius * c,
            gy = grasp_radius * s,
            r0 = row(&rows[0]),
            r1 = row(&rows[1]),
            r2 = row(&rows[2]),
        );
    }
    text += "[trajectory]\ndt = 0.001\ntiming = \"quintic\"\nwaypoints = [\n  \
             { t = 0.0, xyz = [0.0, 0.0, 0.0] },\n  { t = 1.0, xyz = [0.0, 0.0, 0.1] },\n]\n";
    text
}

fn row(r: &[f64; 3]) -> String {
    format!("[{:.9}, {:.9}, {:.9}]", r[0], r[1], r[2])
}

/// The ring of `arms` PUMA 560s, loaded.
pub fn ring(arms: usize) -> Scene {
    ring_at(arms, 0.5)
}

/// The ring of [`ring_toml_at`], loaded.
pub fn ring_at(arms: usize, grasp_radius: f64) -> Scene {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = ring_toml_at(arms, grasp_radius, &root.join("robots"));
    Scene::from_toml(&text, &root.join("scenes/ring.toml")).expect("a valid ring scene")
}
