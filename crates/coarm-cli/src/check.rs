//! `coarm check`: is the carry feasible for every arm and joint, and if not, why.

use crate::report::{Table, num};
use crate::{InputError, load_scene, ui};
use coarm_carry::check::{IkFailures, Report, check};
use coarm_carry::xi::{Shares, infeasibility_proof, shares};
use serde_json::{Value, json};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `coarm check`.
#[derive(clap::Args)]
pub struct Args {
    /// The scene file (TOML); every arm needs `urdf` and `tool`.
    pub scene: PathBuf,
    #[command(flatten)]
    pub watch: crate::watch::Watch,
    /// Print JSON instead of the table.
    #[arg(long)]
    json: bool,
    /// Sample step (s) (default: the scene's `trajectory.dt`).
    #[arg(long, value_name = "DT")]
    dt: Option<f64>,
    /// A folder searched for the packages of `package://` mesh URLs (repeatable), before
    /// COARM_PACKAGE_PATH and ROS_PACKAGE_PATH.
    #[arg(long = "package-path", value_name = "DIR")]
    package_path: Vec<PathBuf>,
}

/// Runs `coarm check`: exit 0 feasible, 1 infeasible.
pub fn run(args: &Args) -> Result<ExitCode, InputError> {
    let scene = load_scene(&args.scene)?;
    let dt = coarm_carry::sample_step(args.dt, &scene)?;
    let rigs = coarm_carry::rigs(&scene)?;
    let Shares {
        xi,
        infeasible: proof,
    } = shares(&scene, &rigs)?;
    let total = scene.trajectory.sample_times(dt).count();
    let bar = (!ui::quiet() && std::io::stderr().is_terminal() && total > 2000)
        .then(|| indicatif::ProgressBar::new(total as u64));
    let packages = coarm_robot::PackagePath::with_environment(&args.package_path);
    let report = check(&scene, &rigs, &xi, dt, &packages, |done, _| {
        if let Some(b) = &bar {
            b.set_position(done as u64);
        }
    })?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    for geometry in &report.unchecked_geometry {
        ui::warn(format_args!("collision geometry not checked: {geometry}"));
    }
    let mut violations = report.violations();
    if let Some(intervals) = &proof {
        violations.insert(
            0,
            format!(
                "no constant ξ keeps every joint within its limit: {}",
                infeasibility_proof(report.arms.iter().map(|a| a.name.as_str()), intervals)
            ),
        );
    }
    let feasible = violations.is_empty();
    // The pipeline holds every grasp rigidly; frictional contacts are the optimal
    // allocator's business (`coarm compare`).
    let contacts: Vec<&str> = scene
        .arms
        .iter()
        .filter(|a| a.contact.is_some())
        .map(|a| a.name.as_str())
        .collect();
    if !contacts.is_empty() {
        ui::note(format_args!(
            "note: grasp.contact of {} is not modelled by check, which holds every grasp rigidly; `coarm compare` allocates within the friction cones",
            contacts.join(", ")
        ));
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&to_json(&report, &violations)).expect("plain data")
        );
    } else if !ui::quiet() {
        ui::print(table(&report, &violations));
    }
    Ok(if feasible {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// The locked joints that carry arms: their load is not part of the verdict.
fn held_table(r: &Report) -> String {
    let mut out = String::new();
    if !r.held.is_empty() {
        out += "\nlocked joints that carry arms (their load is not checked; the verdict is the arms' joints):\n";
        for h in &r.held {
            let torque = match h.torque.finite() {
                Some(v) => format!("holds up to {v:.3} at t = {} s", h.torque.t),
                None => "no sample".into(),
            };
            let limit = match (h.effort_limit, h.utilisation()) {
                (Some(l), Some(u)) => format!("; effort limit {l} ({:.1} %)", 100.0 * u),
                _ => "; no effort limit".into(),
            };
            out += &format!(
                "  {} (held at {}; carries {}): {torque}{limit}\n",
                h.name,
                h.value,
                h.arms.join(", ")
            );
        }
    }
    for note in &r.held_notes {
        out += &format!("\nnote: {note}\n");
    }
    out
}

fn finite(x: f64) -> Value {
    if x.is_finite() { json!(x) } else { Value::Null }
}

fn to_json(r: &Report, violations: &[String]) -> Value {
    json!({
        "scene": r.scene,
        "feasible": violations.is_empty(),
        "samples": r.samples,
        "dt": r.dt,
        "violations": violations,
        "unchecked": r.unchecked(),
        "unchecked_geometry": r.unchecked_geometry,
        "held_joints": r.held.iter().map(|h| json!({
            "name": h.name, "urdf": h.urdf.display().to_string(), "arms": h.arms,
            "value": h.value, "peak_torque": finite(h.torque.value), "t": h.torque.t,
            "effort_limit": h.effort_limit, "utilisation": h.utilisation(),
        })).collect::<Vec<_>>(),
        "held_notes": r.held_notes,
        "collisions": r.collisions.iter().map(|c| json!({
            "a": c.a, "b": c.b, "first": c.first, "samples": c.samples,
        })).collect::<Vec<_>>(),
        "arms": r.arms.iter().map(|a| json!({
            "name": a.name,
            "xi": a.xi,
            "joints": a.joints.iter().map(|j| json!({
                "name": j.name,
                "peak_torque": j.torque.value,
                "t_peak_torque": j.torque.t,
                "effort_limit": j.effort_limit,
                "utilization": j.utilisation(),
                "peak_rate": j.rate.value,
                "t_peak_rate": j.rate.t,
                "velocity_limit": j.velocity_limit,
                "position_min": j.position_range.0,
                "position_max": j.position_range.1,
                "lower": finite(j.position_limits.0),
                "upper": finite(j.position_limits.1),
                "velocity_violations": j.velocity_violations.count,
                "position_violations": j.position_violations.count,
            })).collect::<Vec<_>>(),
            "ik_failures": a.ik_failures.listed.iter().map(|f| json!({
                "t": f.t, "reason": f.kind.to_string(),
                "position_error": f.position_error, "orientation_error": f.orientation_error,
            })).collect::<Vec<_>>(),
            "ik_failure_count": a.ik_failures.count,
            "sigma_min": finite(a.sigma_min.value),
            "t_sigma_min": finite(a.sigma_min.t),
            "structural_force": a.structural.force.value,
            "structural_moment": a.structural.moment.value,
        })).collect::<Vec<_>>(),
    })
}

fn table(r: &Report, violations: &[String]) -> String {
    let mut out = format!("{}: {} samples, dt = {} s\n", r.scene, r.samples, r.dt);
    for a in &r.arms {
        out += &format!(
            "\n{} (ξ = {:.4}): smallest singular value of J {:.4} at t = {} s",
            a.name, a.xi, a.sigma_min.value, a.sigma_min.t
        );
        if a.structural.moment.value > 0.0 {
            out += &format!(
                "; no joint resists up to {:.3} N, {:.3} N·m of its grasp wrench (its structure carries it)",
                a.structural.force.value.max(0.0),
                a.structural.moment.value
            );
        }
        out.push('\n');
        let mut t = Table::new(&[
            "joint",
            "peak |τ|",
            "limit",
            "use",
            "at t (s)",
            "peak |q̇|",
            "limit",
            "q range",
            "limits",
        ]);
        for j in &a.joints {
            let use_ = match j.utilisation() {
                Some(u) if u > 1.0 => ui::paint(ui::BAD, format_args!("{:.1} %", 100.0 * u)),
                Some(u) => format!("{:.1} %", 100.0 * u),
                None => ui::paint(ui::WARN, "unchecked"),
            };
            t.row(vec![
                j.name.clone(),
                num(j.torque.value, 3),
                j.effort_limit.map_or("-".into(), |l| num(l, 1)),
                use_,
                // The time of a peak that is rounding noise (|τ| ≤ 1e-9 N·m) means nothing.
                if j.torque.value > 1e-9 {
                    num(j.torque.t, 2)
                } else {
                    "-".into()
                },
                num(j.rate.value, 3),
                j.velocity_limit.map_or("-".into(), |l| num(l, 2)),
                format!(
                    "{} .. {}",
                    num(j.position_range.0, 3),
                    num(j.position_range.1, 3)
                ),
                format!(
                    "{} .. {}",
                    num(j.position_limits.0, 3),
                    num(j.position_limits.1, 3)
                ),
            ]);
        }
        out += &t.render();
        let IkFailures { listed, count } = &a.ik_failures;
        for f in listed {
            out += &format!(
                "  IK failed at t = {} s: {} (residual {:.3e} m, {:.3e} rad)\n",
                f.t, f.kind, f.position_error, f.orientation_error
            );
        }
        if *count > listed.len() {
            out += &format!("  … and {} more IK failures\n", count - listed.len());
        }
    }
    let unchecked = r.unchecked();
    if !unchecked.is_empty() {
        out += &format!("\nno effort limit, not checked: {}\n", unchecked.join(", "));
    }
    out += &held_table(r);
    if violations.is_empty() {
        out += &format!(
            "\n{}\n",
            ui::paint(ui::GOOD, "feasible: every joint stays within its limits")
        );
    } else {
        out += &format!("\n{}\n", ui::paint(ui::BAD, "INFEASIBLE"));
        for v in violations {
            out += &format!("  - {v}\n");
        }
    }
    out
}
