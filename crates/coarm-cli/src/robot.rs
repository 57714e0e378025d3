//! `coarm robot`: one arm model on its own — its joints and limits, and the pose,
//! Jacobian and joint torques at one state.

use crate::InputError;
use crate::report::{Table, num, v3};
use coarm_robot::nalgebra::{Matrix6xX, Vector3, Vector6};
use coarm_robot::{ChainSpec, JointKind, LockedJoint, Model};
use serde_json::json;
use std::path::{Path, PathBuf};

/// `coarm robot` subcommands.
#[derive(clap::Subcommand)]
pub enum RobotCommand {
    /// Joints (types, axes, limits), total mass and frames of a URDF.
    Info {
        /// The URDF file.
        urdf: PathBuf,
        /// The arm as a chain of the robot (`--tool`, `--root`, `--lock`).
        #[command(flatten)]
        chain: ChainArgs,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Pose and Jacobian of a frame and the joint torques τ = ID(q, q̇, q̈) + Jᵀ·wrench at one state
    /// (base at the world origin).
    Torque(TorqueArgs),
}

/// The arm as the chain root → tool of a bigger robot; every other joint locked.
#[derive(clap::Args)]
pub struct ChainArgs {
    /// Tool link: the arm's joints are those on the path root → tool (default: the whole robot).
    #[arg(long)]
    tool: Option<String>,
    /// First link of the arm (default: the URDF's root link); needs --tool.
    #[arg(long, requires = "tool")]
    root: Option<String>,
    /// A joint to lock, at VALUE (rad or m, default 0, clamped into its limits): on the
    /// path it is locked too. Repeatable; needs --tool.
    #[arg(
        long,
        value_name = "JOINT[=VALUE]",
        requires = "tool",
        allow_negative_numbers = true
    )]
    lock: Vec<String>,
}

impl ChainArgs {
    /// The chain asked for, if any.
    fn spec(&self) -> Result<Option<ChainSpec>, InputError> {
        let Some(tool) = &self.tool else {
            return Ok(None);
        };
        let mut spec = ChainSpec {
            root: self.root.clone(),
            tool: tool.clone(),
            ..ChainSpec::default()
        };
        for item in &self.lock {
            let (joint, value) = match item.split_once('=') {
                None => (item.as_str(), 0.0),
                Some((j, v)) => match v.trim().parse::<f64>() {
                    Ok(x) if x.is_finite() => (j.trim(), x),
                    _ => {
                        return Err(InputError(format!(
                            "--lock {item}: expected JOINT or JOINT=VALUE with a finite number"
                        )));
                    }
                },
            };
            spec.locked.insert(joint.to_string(), value);
            spec.lock.push(joint.to_string());
        }
        Ok(Some(spec))
    }
}

/// Arguments of `coarm robot torque`.
#[derive(clap::Args)]
pub struct TorqueArgs {
    /// The URDF file.
    urdf: PathBuf,
    /// The arm as a chain of the robot (`--tool`, `--root`, `--lock`).
    #[command(flatten)]
    chain: ChainArgs,
    /// The link whose frame carries the wrench.
    #[arg(long)]
    frame: String,
    /// Joint positions (rad, m), comma-separated, in joint order.
    #[arg(long, value_name = "Q1,Q2,...", allow_negative_numbers = true)]
    q: String,
    /// Joint rates (default 0).
    #[arg(long, value_name = "QD1,...", allow_negative_numbers = true)]
    qd: Option<String>,
    /// Joint accelerations (default 0).
    #[arg(long, value_name = "QDD1,...", allow_negative_numbers = true)]
    qdd: Option<String>,
    /// Wrench the robot applies at the frame: force, then moment about the frame origin, world axes.
    #[arg(long, value_name = "FX,FY,FZ,NX,NY,NZ", allow_negative_numbers = true)]
    wrench: Option<String>,
    /// Gravity, world axes (default 0,0,-9.81).
    #[arg(long, value_name = "GX,GY,GZ", allow_negative_numbers = true)]
    gravity: Option<String>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// Runs a `coarm robot` subcommand.
pub fn run(cmd: &RobotCommand) -> Result<(), InputError> {
    match cmd {
        RobotCommand::Info { urdf, chain, json } => info(urdf, chain, *json),
        RobotCommand::Torque(args) => torque(args),
    }
}

/// The whole robot, or the chain asked for (base at the world origin placing its root link).
fn load(path: &Path, chain: &ChainArgs) -> Result<Model, InputError> {
    let model = match chain.spec()? {
        None => Model::from_urdf_file(path),
        Some(spec) => Model::chain_from_urdf_file(path, &spec),
    };
    model.map_err(|e| InputError(e.to_string()))
}

/// Comma-separated finite numbers, exactly `n` of them.
fn numbers(option: &str, text: &str, n: usize) -> Result<Vec<f64>, InputError> {
    let values: Result<Vec<f64>, _> = text.split(',').map(|s| s.trim().parse::<f64>()).collect();
    match values {
        Ok(v) if v.len() == n && v.iter().all(|x| x.is_finite()) => Ok(v),
        Ok(v) if v.len() != n => Err(InputError(format!(
            "--{option}: expected {n} numbers, found {}",
            v.len()
        ))),
        _ => Err(InputError(format!(
            "--{option}: expected {n} finite comma-separated numbers, found \"{text}\""
        ))),
    }
}

fn kind(k: JointKind) -> &'static str {
    k.as_str()
}

fn info(path: &Path, chain: &ChainArgs, as_json: bool) -> Result<(), InputError> {
    let model = load(path, chain)?;
    let warnings: Vec<String> = model.warnings().iter().map(ToString::to_string).collect();
    if as_json {
        let joints: Vec<_> = model
            .joints()
            .iter()
            .zip(model.drives())
            .map(|(j, d)| {
                json!({
                    "name": j.name, "type": kind(j.kind), "axis": v3(&j.axis),
                    "parent": j.parent_link, "child": j.child_link,
                    "lower": j.limits.lower.is_finite().then_some(j.limits.lower),
                    "upper": j.limits.upper.is_finite().then_some(j.limits.upper),
                    "velocity": j.limits.velocity, "effort": j.limits.effort,
                    "armature": d.armature, "damping": d.damping, "friction": d.friction,
                })
            })
            .collect();
        let mimics: Vec<_> = model
            .mimic_joints()
            .iter()
            .map(|m| {
                json!({
                    "name": m.joint.name, "type": kind(m.joint.kind), "mimicked": m.mimicked,
                    "multiplier": m.multiplier, "offset": m.offset,
                })
            })
            .collect();
        let out = json!({
            "name": model.name(), "dof": model.dof(), "total_mass": model.total_mass(),
            "joints": joints, "mimic_joints": mimics, "locked_joints": locked_json(&model), "frames": model.frame_names().collect::<Vec<_>>(), "warnings": warnings,
        });
        println!(
            "{}",
            serde_json::to_string_pretty(&out).expect("plain data")
        );
        return Ok(());
    }
    let mut t = Table::new(&[
        "joint", "type", "axis", "lower", "upper", "velocity", "effort",
    ]);
    for j in model.joints() {
        let l = &j.limits;
        let bound = |x: f64| if x.is_finite() { num(x, 4) } else { "-".into() };
        t.row(vec![
            j.name.clone(),
            kind(j.kind).into(),
            format!(
                "{} {} {}",
                num(j.axis.x, 3),
                num(j.axis.y, 3),
                num(j.axis.z, 3)
            ),
            bound(l.lower),
            bound(l.upper),
            l.velocity.map_or("none".into(), |v| num(v, 3)),
            l.effort.map_or("none".into(), |v| num(v, 3)),
        ]);
    }
    print!(
        "{} ({}): {} joints, total mass {} kg\n{}frames: {}\n",
        model.name(),
        path.display(),
        model.dof(),
        num(model.total_mass(), 4),
        t.render(),
        model.frame_names().collect::<Vec<_>>().join(", ")
    );
    if model.has_drives() {
        let mut d = Table::new(&["drive", "armature", "damping", "friction"]);
        for (j, drive) in model.joints().iter().zip(model.drives()) {
            d.row(vec![
                j.name.clone(),
                num(drive.armature, 6),
                num(drive.damping, 6),
                num(drive.friction, 6),
            ]);
        }
        print!("{}", d.render());
    }
    for m in model.mimic_joints() {
        println!(
            "mimic joint {} ({}): q = {} * q({}) + {}",
            m.joint.name,
            kind(m.joint.kind),
            num(m.multiplier, 6),
            m.mimicked,
            num(m.offset, 6)
        );
    }
    for l in model.locked_joints() {
        println!("{}", locked_line(l));
    }
    for w in warnings {
        println!("warning: {w}");
    }
    Ok(())
}

/// One line about a locked joint.
pub(crate) fn locked_line(l: &LockedJoint) -> String {
    let clamped = if l.clamped {
        format!(" (clamped from {})", num(l.requested, 6))
    } else {
        String::new()
    };
    let place = if l.on_path {
        "on the path root -> tool: its load is not checked"
    } else {
        "off the path"
    };
    format!(
        "locked joint {} at {}{clamped}, {place}",
        l.name,
        num(l.value, 6)
    )
}

fn locked_json(model: &Model) -> Vec<serde_json::Value> {
    model
        .locked_joints()
        .iter()
        .map(|l| {
            json!({
                "name": l.name, "value": l.value, "requested": l.requested,
                "clamped": l.clamped, "on_path": l.on_path,
            })
        })
        .collect()
}

fn torque(a: &TorqueArgs) -> Result<(), InputError> {
    let model = load(&a.urdf, &a.chain)?;
    let n = model.dof();
    let frame = model.frame(&a.frame).ok_or_else(|| {
        let names: Vec<&str> = model.frame_names().collect();
        InputError(format!(
            "--frame: expected one of {}, found \"{}\"",
            names.join(", "),
            a.frame
        ))
    })?;
    let q = numbers("q", &a.q, n)?;
    let zeros = vec![0.0; n];
    let qd =
        a.qd.as_deref()
            .map_or(Ok(zeros.clone()), |s| numbers("qd", s, n))?;
    let qdd = a
        .qdd
        .as_deref()
        .map_or(Ok(zeros), |s| numbers("qdd", s, n))?;
    let wrench = a
        .wrench
        .as_deref()
        .map(|s| numbers("wrench", s, 6))
        .transpose()?
        .map(|w| Vector6::from_column_slice(&w));
    let gravity = match a.gravity.as_deref() {
        Some(s) => Vector3::from_column_slice(&numbers("gravity", s, 3)?),
        None => Vector3::from(coarm_scene::DEFAULT_GRAVITY),
    };
    let mut data = model.new_data();
    let failed = |e: coarm_robot::RobotError| InputError(e.to_string());
    model.forward_kinematics(&mut data, &q).map_err(failed)?;
    let pose = data.frame_pose(frame).map_err(failed)?;
    let mut jac = Matrix6xX::zeros(n);
    model
        .frame_jacobian(&mut data, &q, frame, &mut jac)
        .map_err(failed)?;
    let tau = model
        .rnea(
            &mut data,
            &q,
            &qd,
            &qdd,
            &gravity,
            wrench.as_ref().map(|w| (frame, w)),
        )
        .map_err(failed)?
        .clone();
    let tau_gravity = model
        .gravity_torques(&mut data, &q, &gravity)
        .map_err(failed)?
        .clone();
    // What the drives add (armature, damping, Coulomb friction), and the motors' total.
    let mut tau_drive = coarm_robot::nalgebra::DVector::zeros(n);
    model
        .drive_torques(&qd, &qdd, &mut tau_drive)
        .map_err(failed)?;
    let tau_motor = &tau + &tau_drive;
    let r = pose.rotation.to_rotation_matrix();
    let rotation: Vec<[f64; 3]> = (0..3).map(|i| [r[(i, 0)], r[(i, 1)], r[(i, 2)]]).collect();
    let jac_rows: Vec<Vec<f64>> = (0..6)
        .map(|i| jac.row(i).iter().copied().collect())
        .collect();
    if a.json {
        let out = json!({
            "frame": a.frame, "position": v3(&pose.translation.vector), "rotation": rotation,
            "jacobian": jac_rows, "tau": tau.as_slice(), "tau_gravity": tau_gravity.as_slice(),
            "tau_drive": tau_drive.as_slice(), "tau_motor": tau_motor.as_slice(),
        });
        println!(
            "{}",
            serde_json::to_string_pretty(&out).expect("plain data")
        );
        return Ok(());
    }
    let p = pose.translation.vector;
    println!(
        "{}: frame {} at ({}, {}, {}) m, world axes",
        model.name(),
        a.frame,
        num(p.x, 6),
        num(p.y, 6),
        num(p.z, 6)
    );
    let mut t = Table::new(&[
        "joint",
        "τ",
        "τ gravity",
        "τ drive",
        "τ motor",
        "J vx",
        "vy",
        "vz",
        "ωx",
        "ωy",
        "ωz",
    ]);
    for (k, j) in model.joints().iter().enumerate() {
        let mut row = vec![
            j.name.clone(),
            num(tau[k], 4),
            num(tau_gravity[k], 4),
            num(tau_drive[k], 4),
            num(tau_motor[k], 4),
        ];
        row.extend((0..6).map(|i| num(jac[(i, k)], 4)));
        t.row(row);
    }
    print!("{}", t.render());
    Ok(())
}
