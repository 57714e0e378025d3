//! One row: the scene edited at the varied keys, validated, and checked as `coarm check`
//! does (robots → ξ shares → check report → verdict); with `--limits`, also the heaviest
//! payload and fastest uniform duration `coarm limits` gives for the row's shares.

use crate::key::Target;
use crate::plan::Plan;
use crate::spec::Setting;
use coarm_carry::check::{Report, check_with};
use coarm_carry::collide::ColliderCache;
use coarm_carry::limits::Sampled;
use coarm_carry::xi::{Shares, shares};
use coarm_carry::{CarryError, Rig};
use coarm_scene::{Arm, Scene};
use std::fmt;
use std::path::{Path, PathBuf};
use toml_edit::{Document, DocumentMut};

/// What a row came to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Verdict {
    /// Every joint within its limits at every sample.
    Feasible,
    /// Some limit is broken (or no constant ξ keeps them all).
    Infeasible,
    /// The edited scene is not a valid scene, or its robots cannot be loaded.
    Invalid,
    /// An arm cannot reach or follow its grasp.
    Unreachable,
}

impl Verdict {
    /// Every verdict, in the order summaries list them.
    pub const ALL: [Verdict; 4] = [
        Verdict::Feasible,
        Verdict::Infeasible,
        Verdict::Invalid,
        Verdict::Unreachable,
    ];

    /// The word in the output.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Feasible => "feasible",
            Verdict::Infeasible => "infeasible",
            Verdict::Invalid => "invalid",
            Verdict::Unreachable => "unreachable",
        }
    }

    /// The verdict a word names.
    pub fn from_word(word: &str) -> Option<Verdict> {
        Verdict::ALL.into_iter().find(|v| v.as_str() == word)
    }
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The largest joint-torque utilisation |τ|/τmax of a row, and where it happened.
#[derive(Debug, Clone, PartialEq)]
pub struct PeakUse {
    /// Peak |τ| / τmax over every arm, joint and sample.
    pub utilisation: f64,
    /// The arm.
    pub arm: String,
    /// Its joint.
    pub joint: String,
    /// When (s).
    pub t: f64,
}

/// The result of one row.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The verdict.
    pub verdict: Verdict,
    /// The peak utilisation, when the check ran and some joint has an effort limit.
    pub peak: Option<PeakUse>,
    /// The load shares used, in arm order (empty when the check did not get that far).
    pub xi: Vec<f64>,
    /// Why the row is not feasible (one line; empty when it is).
    pub message: String,
    /// With `--limits`: what the row's arms can do with its shares.
    pub limits: RowLimits,
}

/// The heaviest object and the fastest uniform duration of a row's carry with its shares
/// ξ (`coarm limits`' `scene_xi` results); `None` when the row has no check report, or
/// when no such limit exists (a limit broken whatever the mass or speed, or nothing that
/// grows with them), or when `--limits` is not asked for.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RowLimits {
    /// The heaviest object of the same shape (kg).
    pub payload: Option<f64>,
    /// The shortest duration of the same path, uniformly retimed (s).
    pub duration: Option<f64>,
}

impl RowLimits {
    /// Both limits of the carry with shares `xi`, sampled every `dt`.
    fn of(scene: &Scene, rigs: &[Rig], xi: &[f64], dt: f64) -> RowLimits {
        let Ok(sampled) = Sampled::gather(scene, rigs, xi, dt) else {
            return RowLimits::default();
        };
        let payload = sampled
            .heaviest_fixed()
            .ok()
            .filter(|r| r.limited_by.is_some())
            .map(|r| r.factor * scene.object.mass());
        let duration = sampled
            .fastest_fixed()
            .ok()
            .filter(|r| r.limited_by.is_some())
            .map(|r| r.kappa_min * sampled.duration());
        RowLimits { payload, duration }
    }
}

impl Outcome {
    /// A row that did not get to a check report.
    pub fn failed(verdict: Verdict, xi: Vec<f64>, message: &str) -> Outcome {
        Outcome {
            verdict,
            peak: None,
            xi,
            message: one_line(message),
            limits: RowLimits::default(),
        }
    }
}

/// Messages go on one line of the output: multi-line ones are joined with "; ".
fn one_line(message: &str) -> String {
    message.lines().collect::<Vec<_>>().join("; ")
}

/// A robot the base scene loaded, reused by rows that keep its URDF, tool link and `q0`.
#[derive(Debug, Clone)]
struct CachedRig {
    urdf: PathBuf,
    tool_link: String,
    q0: Option<Vec<f64>>,
    rig: Rig,
}

/// Evaluates rows of one scene; shared by every thread (it only reads).
#[derive(Debug)]
pub struct Evaluator {
    path: PathBuf,
    document: DocumentMut,
    targets: Vec<Result<Target, String>>,
    cache: Vec<Option<CachedRig>>,
    dt: Option<f64>,
    /// Where `package://` collision meshes are found (the environment's search path),
    /// shared by every row so each package is looked for once.
    packages: coarm_robot::PackagePath,
    /// Collision geometry, read once for every row (and thread).
    colliders: ColliderCache,
    /// Also each row's heaviest payload and fastest duration.
    limits: bool,
}

impl Evaluator {
    /// Reads the scene's text (`path` names it in messages and is where relative URDF
    /// paths start) and looks up each key of `plan`; `dt` overrides the sample step.
    /// Robots of the scene as written are loaded once here, when it is valid.
    pub fn new(path: &Path, text: &str, plan: &Plan, dt: Option<f64>) -> Result<Evaluator, String> {
        let spanned = Document::parse(text.to_string()).map_err(|e| e.to_string())?;
        let document: DocumentMut = text
            .parse()
            .map_err(|e: toml_edit::TomlError| e.to_string())?;
        let file = path.display().to_string();
        let targets = plan
            .varies
            .iter()
            .map(|v| v.key.resolve(&spanned, &file))
            .collect();
        let cache = match Scene::from_toml(text, path) {
            Ok(scene) => scene.arms.iter().map(cached_rig).collect(),
            Err(_) => Vec::new(),
        };
        Ok(Evaluator {
            path: path.to_path_buf(),
            document,
            targets,
            cache,
            dt,
            packages: coarm_robot::PackagePath::with_environment(&[]),
            colliders: ColliderCache::default(),
            limits: false,
        })
    }

    /// Also gives each row with a check report its heaviest payload and fastest uniform
    /// duration ([`RowLimits`]).
    pub fn with_limits(mut self, on: bool) -> Self {
        self.limits = on;
        self
    }

    /// Whether rows get their limits.
    pub fn limits(&self) -> bool {
        self.limits
    }

    /// Why a key is not in the scene, for each key that is not (every row of such a
    /// sweep is invalid with this message).
    pub fn missing_keys(&self) -> impl Iterator<Item = &str> {
        self.targets
            .iter()
            .filter_map(|t| t.as_ref().err().map(String::as_str))
    }

    /// The scene text of a row.
    pub fn edited(&self, settings: &[Setting]) -> Result<String, &str> {
        let mut doc = self.document.clone();
        for (target, setting) in self.targets.iter().zip(settings) {
            target
                .as_ref()
                .map_err(String::as_str)?
                .set(&mut doc, setting);
        }
        Ok(doc.to_string())
    }

    /// Evaluates one row.
    pub fn evaluate(&self, settings: &[Setting]) -> Outcome {
        let text = match self.edited(settings) {
            Ok(text) => text,
            Err(missing) => return Outcome::failed(Verdict::Invalid, Vec::new(), missing),
        };
        let scene = match Scene::from_toml(&text, &self.path) {
            Ok(scene) => scene,
            Err(e) => return Outcome::failed(Verdict::Invalid, Vec::new(), &e.to_string()),
        };
        let dt = self.dt.unwrap_or(scene.dt);
        let rigs: Result<Vec<Rig>, CarryError> = scene
            .arms
            .iter()
            .enumerate()
            .map(|(i, arm)| self.rig(i, arm))
            .collect();
        let carry_failed = |xi: Vec<f64>, e: CarryError| {
            let verdict = match e {
                CarryError::Unreachable { .. } | CarryError::CannotFollow { .. } => {
                    Verdict::Unreachable
                }
                _ => Verdict::Invalid,
            };
            Outcome::failed(verdict, xi, &e.to_string())
        };
        let rigs = match rigs {
            Ok(rigs) => rigs,
            Err(e) => return carry_failed(Vec::new(), e),
        };
        let Shares { xi, infeasible } = match shares(&scene, &rigs) {
            Ok(shares) => shares,
            Err(e) => return carry_failed(Vec::new(), e),
        };
        let (packages, colliders) = (&self.packages, &self.colliders);
        let report = match check_with(&scene, &rigs, &xi, dt, packages, colliders, |_, _| {}) {
            Ok(report) => report,
            Err(e) => return carry_failed(xi, e),
        };
        let mut violations = report.violations();
        if infeasible.is_some() {
            // The per-arm intervals of the proof are `coarm xi`'s to print; the row says
            // which limits the policy's best shares still break.
            violations.insert(0, "no constant ξ keeps every joint within its limit".into());
        }
        let verdict = if report.arms.iter().any(|a| a.ik_failures.count > 0) {
            Verdict::Unreachable
        } else if violations.is_empty() {
            Verdict::Feasible
        } else {
            Verdict::Infeasible
        };
        let limits = if self.limits && verdict != Verdict::Unreachable {
            RowLimits::of(&scene, &rigs, &xi, dt)
        } else {
            RowLimits::default()
        };
        Outcome {
            verdict,
            peak: peak_use(&report),
            xi,
            message: one_line(&violations.join("\n")),
            limits,
        }
    }

    /// The robot of arm `i` of a row: the base scene's, placed at the row's base and
    /// grasp offset, when the row keeps its URDF, tool link and `q0`; else loaded.
    fn rig(&self, i: usize, arm: &Arm) -> Result<Rig, CarryError> {
        let cached = self.cache.get(i).and_then(Option::as_ref);
        match (cached, &arm.robot) {
            (Some(c), Some(robot))
                if c.urdf == robot.urdf && c.tool_link == robot.tool_link && c.q0 == robot.q0 =>
            {
                let mut rig = c.rig.clone();
                rig.model = rig.model.with_base(robot.base);
                rig.tool_offset = robot.tool_offset;
                rig.name.clone_from(&arm.name);
                rig.location.clone_from(&arm.location);
                Ok(rig)
            }
            _ => Rig::load(arm),
        }
    }
}

fn cached_rig(arm: &Arm) -> Option<CachedRig> {
    let robot = arm.robot.as_ref()?;
    Some(CachedRig {
        urdf: robot.urdf.clone(),
        tool_link: robot.tool_link.clone(),
        q0: robot.q0.clone(),
        rig: Rig::load(arm).ok()?,
    })
}

/// The joint with the largest utilisation (the first of equal ones, in arm and joint order).
fn peak_use(report: &Report) -> Option<PeakUse> {
    let mut peak: Option<PeakUse> = None;
    for arm in &report.arms {
        for j in &arm.joints {
            let Some(u) = j.utilisation() else { continue };
            if peak.as_ref().is_none_or(|p| u > p.utilisation) {
                peak = Some(PeakUse {
                    utilisation: u,
                    arm: arm.name.clone(),
                    joint: j.name.clone(),
                    t: j.torque.t,
                });
            }
        }
    }
    peak
}
