//! Helpers shared by the integration tests.

use coarm_scene::Scene;

/// Every shipped scene (scenes/*.toml, by name) whose arms all have robots.
pub fn shipped() -> Vec<Scene> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes");
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    paths.sort();
    paths
        .iter()
        .map(|p| Scene::load(p).unwrap_or_else(|e| panic!("{e}")))
        .filter(|s| s.arms.iter().all(|a| a.robot.is_some()))
        .collect()
}
