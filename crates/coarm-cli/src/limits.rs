//! `coarm limits`: how heavy an object the arms can carry along the scene's path, how
//! fast, and what gives out first.

use crate::report::num;
use crate::{InputError, load_scene};
use coarm_carry::limits::path::{LegPath, PathIssue, sample_path};
use coarm_carry::limits::{Binding, BindingKind, Sampled, best, topp};
use coarm_carry::xi::shares;
use coarm_limits::Bound;
use coarm_limits::scaling::{BestScaling, BestShares, ScalingError};
use coarm_limits::topp::ToppError;
use serde_json::{Value, json};
use std::path::PathBuf;

/// Every leg of the path, `None` for a hold.
type Legs = Vec<Option<LegPath>>;

/// Arguments of `coarm limits`.
#[derive(clap::Args)]
pub struct Args {
    /// The scene file (TOML); every arm needs `urdf` and `tool`.
    scene: PathBuf,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
    /// Sample step (s) (default: the scene's `trajectory.dt`).
    #[arg(long, value_name = "DT")]
    dt: Option<f64>,
}

/// Runs `coarm limits`.
pub fn run(args: &Args) -> Result<(), InputError> {
    let scene = load_scene(&args.scene)?;
    let dt = coarm_carry::sample_step(args.dt, &scene)?;
    let rigs = coarm_carry::rigs(&scene)?;
    let xi = shares(&scene, &rigs)?.xi;
    let sampled = Sampled::gather(&scene, &rigs, &xi, dt)?;
    let mass = scene.object.mass();
    let duration = sampled.duration();
    let (heaviest, fastest) = (sampled.heaviest_best(), sampled.fastest_best());
    let seeds = best::seeds(&sampled, heaviest.as_ref().ok(), fastest.as_ref().ok());
    let legs = sample_path(&scene, &rigs, &xi, dt);
    let at_scene = legs
        .as_ref()
        .ok()
        .map(|legs| topp::time_optimal(&sampled, legs, 1.0));
    let report = json!({
        "scene": scene.name,
        "samples": sampled.times.len(),
        "dt": dt,
        "mass": mass,
        "duration": duration,
        "scene_xi": {
            "xi": xi,
            "payload": payload_fixed(&sampled, mass),
            "uniform": uniform_fixed(&sampled, duration),
            "time_optimal": time_optimal(&legs, &at_scene, duration),
        },
        "best_xi": {
            "payload": payload_best(&sampled, heaviest, mass),
            "uniform": uniform_best(&sampled, fastest, duration),
            "time_optimal": time_optimal_best(&sampled, &legs, &at_scene, &seeds, duration),
        },
    });
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report).expect("plain data")
        );
    } else {
        print!("{}", text(&report));
    }
    Ok(())
}

fn binding(b: &Binding) -> Value {
    let (kind, bound) = match b.kind {
        BindingKind::Torque(Bound::Upper) => ("torque", Some("upper")),
        BindingKind::Torque(Bound::Lower) => ("torque", Some("lower")),
        BindingKind::Rate => ("velocity", None),
    };
    json!({"arm": b.arm, "joint": b.joint, "t": b.t, "kind": kind, "bound": bound})
}

/// Why a limit does not exist, in words with arm and joint names.
fn why(s: &Sampled, e: &ScalingError, what: &str) -> String {
    let name = |arm: usize, joint: usize| {
        let a = &s.arms[arm];
        format!("{} {}", a.name, a.joints[joint])
    };
    match e {
        ScalingError::OverLimitWhateverTheScale {
            arm,
            sample,
            joint,
            torque,
            limit,
        } => format!(
            "{}: |τ| = {:.4} exceeds its limit {limit:.4} at t = {} s and does not change with the {what}: no {what} helps",
            name(*arm, *joint),
            torque.abs(),
            s.times[*sample]
        ),
        ScalingError::NoCommonScale { lowest, highest } => {
            let at = |b: &Option<coarm_limits::scaling::TorqueBinding>| {
                b.map_or("nothing".to_string(), |b| {
                    format!("{} at t = {} s", name(b.arm, b.joint), s.times[b.sample])
                })
            };
            format!(
                "no {what} holds every limit: {} needs more than {} allows",
                at(lowest),
                at(highest)
            )
        }
        other => other.to_string(),
    }
}

fn none(reason: String) -> Value {
    json!({ "none": reason })
}

fn payload_fixed(s: &Sampled, mass: f64) -> Value {
    match s.heaviest_fixed() {
        Ok(r) => match r.limited_by {
            Some(b) => json!({
                "factor": r.factor,
                "mass": r.factor * mass,
                "binding": binding(&s.torque_binding(&b)),
            }),
            None => none("no checked joint is loaded by the object: no mass limit".into()),
        },
        Err(e) => none(why(s, &e, "payload")),
    }
}

fn payload_best(s: &Sampled, heaviest: Result<BestShares, ScalingError>, mass: f64) -> Value {
    match heaviest {
        Ok(r) if r.factor.is_finite() => {
            let bindings: Vec<Value> = r
                .capacities
                .iter()
                .filter_map(|c| c.max_by.map(|b| binding(&s.torque_binding(&b))))
                .collect();
            json!({
                "factor": r.factor,
                "mass": r.factor * mass,
                "xi": r.xi,
                "bindings": bindings,
            })
        }
        Ok(_) => none(
            "an arm has no checked joint the object loads: it could take any mass alone".into(),
        ),
        Err(e) => none(why(s, &e, "payload")),
    }
}

fn uniform_fixed(s: &Sampled, duration: f64) -> Value {
    match s.fastest_fixed() {
        Ok(r) => match r.limited_by {
            Some(l) => json!({
                "factor": r.kappa_min,
                "duration": r.kappa_min * duration,
                "binding": binding(&s.scaling_binding(&l)),
            }),
            None => none("no checked torque or rate grows with speed: no speed limit".into()),
        },
        Err(e) => none(why(s, &e, "speed")),
    }
}

fn uniform_best(s: &Sampled, fastest: Result<BestScaling, ScalingError>, duration: f64) -> Value {
    match fastest {
        Ok(r) => {
            let b = if r.rate_limited {
                s.fastest_rate()
            } else {
                s.tightest(&r.xi, r.u_max)
            };
            json!({
                "factor": r.kappa_min,
                "duration": r.kappa_min * duration,
                "xi": r.xi,
                "binding": b.as_ref().map(binding),
            })
        }
        Err(ScalingError::NoSharesAtRest) => none(
            "no constant shares hold the limits even moving arbitrarily slowly: no speed helps"
                .into(),
        ),
        Err(e) => none(why(s, &e, "speed")),
    }
}

/// The scene's shares' time-optimal timing along its path, if the path was sampled.
type SceneTiming = Option<Result<topp::TimeOptimal, (usize, ToppError)>>;

/// The time-optimal timing along the scene's path with its shares (TOPP-RA).
fn time_optimal(legs: &Result<Legs, PathIssue>, at_scene: &SceneTiming, duration: f64) -> Value {
    match (legs, at_scene) {
        (Err(e), _) => none(e.to_string()),
        (Ok(legs), Some(Ok(r))) => timing(r, legs, duration),
        (Ok(_), Some(Err((leg, e)))) => none(format!("leg {leg}: {e}")),
        (Ok(_), None) => none("the path was not timed".into()),
    }
}

/// The time-optimal timing with the best constant shares the search finds.
fn time_optimal_best(
    s: &Sampled,
    legs: &Result<Legs, PathIssue>,
    at_scene: &SceneTiming,
    seeds: &[Vec<f64>],
    duration: f64,
) -> Value {
    let legs = match legs {
        Ok(legs) => legs,
        Err(e) => return none(e.to_string()),
    };
    let known = at_scene.as_ref().and_then(|r| r.as_ref().ok());
    match best::best_time_optimal(s, legs, seeds, 1.0, known) {
        Some(Ok(b)) => {
            let mut v = timing(&b.timing, legs, duration);
            v["xi"] = json!(b.xi);
            v["evaluations"] = json!(b.evaluations);
            v
        }
        Some(Err((leg, e))) => none(format!("leg {leg}: {e}")),
        None => none(
            "no admissible timing with any shares tried (the scene's, equal, the best for payload and for uniform speed, and the search's)".into(),
        ),
    }
}

fn timing(r: &topp::TimeOptimal, legs: &Legs, duration: f64) -> Value {
    json!({
        "duration": r.duration,
        "factor": r.duration / duration,
        "rate_bound": r.rate_bound,
        "legs": r.legs.iter().zip(legs).map(|(t, l)| match (t, l) {
            (Some(t), Some(l)) => json!({
                "nominal": l.nominal,
                "duration": t.profile.duration(),
                "points": l.s.len(),
            }),
            _ => json!({"hold": true, "duration": 0.0}),
        }).collect::<Vec<Value>>(),
        "stretches": r.stretches.iter().map(stretch).collect::<Vec<Value>>(),
    })
}

fn stretch(st: &topp::Stretch) -> Value {
    let (kind, bound) = match st.bind {
        topp::Bind::Torque(Bound::Upper) => ("torque", Some("upper")),
        topp::Bind::Torque(Bound::Lower) => ("torque", Some("lower")),
        topp::Bind::Velocity => ("velocity", None),
        topp::Bind::Braking => ("braking", None),
        topp::Bind::End => ("end", None),
    };
    let (arm, joint) = match &st.at {
        Some((a, j)) => (Some(a.as_str()), Some(j.as_str())),
        None => (None, None),
    };
    json!({"from": st.from, "to": st.to, "kind": kind, "bound": bound, "arm": arm, "joint": joint})
}

fn time_optimal_text(v: &Value) -> String {
    if let Some(reason) = v["none"].as_str() {
        return format!("none: {reason}\n");
    }
    let f = |k: &str| v[k].as_f64().unwrap_or(f64::NAN);
    let mut out = format!(
        "{:.4} s ({:.4} × today's duration; rate limits alone: ≥ {:.4} s)",
        f("duration"),
        f("factor"),
        f("rate_bound")
    );
    out += &shares_text(v);
    out.push('\n');
    for st in v["stretches"].as_array().into_iter().flatten() {
        let what = match (st["kind"].as_str(), st["bound"].as_str()) {
            (Some("torque"), Some("upper")) => "τ at +τmax",
            (Some("torque"), _) => "τ at −τmax",
            (Some("velocity"), _) => "|q̇| at its limit",
            (Some("braking"), _) => "braking for a limit ahead",
            _ => "end condition",
        };
        let at = match (st["arm"].as_str(), st["joint"].as_str()) {
            (Some(a), Some(j)) => format!("{a} {j}: "),
            _ => String::new(),
        };
        out += &format!(
            "    {:>7.4}–{:<7.4} s  {at}{what}\n",
            st["from"].as_f64().unwrap_or(f64::NAN),
            st["to"].as_f64().unwrap_or(f64::NAN)
        );
    }
    out
}

/// " with ξ = […]" when the result has its own shares.
fn shares_text(v: &Value) -> String {
    match v["xi"].as_array() {
        Some(xi) => {
            let xi: Vec<String> = xi
                .iter()
                .map(|x| format!("{:.4}", x.as_f64().unwrap_or(f64::NAN)))
                .collect();
            format!(" with ξ = [{}]", xi.join(", "))
        }
        None => String::new(),
    }
}

fn binding_text(b: &Value) -> String {
    if b.is_null() {
        return "-".into();
    }
    let what = match (b["kind"].as_str(), b["bound"].as_str()) {
        (Some("torque"), Some("upper")) => "τ at +τmax",
        (Some("torque"), _) => "τ at −τmax",
        _ => "|q̇| at its limit",
    };
    format!(
        "{} {}: {what} at t = {} s",
        b["arm"].as_str().unwrap_or("?"),
        b["joint"].as_str().unwrap_or("?"),
        num(b["t"].as_f64().unwrap_or(f64::NAN), 4)
    )
}

fn limit_text(v: &Value, unit: &str, amount: &str, times: &str) -> String {
    if let Some(reason) = v["none"].as_str() {
        return format!("none: {reason}\n");
    }
    let factor = v["factor"].as_f64().unwrap_or(f64::NAN);
    let value = v[amount].as_f64().unwrap_or(f64::NAN);
    let mut out = format!("{value:.4} {unit} ({factor:.4} × {times})");
    out += &shares_text(v);
    out.push('\n');
    let bindings: Vec<&Value> = match v["bindings"].as_array() {
        Some(list) => list.iter().collect(),
        None => vec![&v["binding"]],
    };
    for b in bindings {
        out += &format!("    binds: {}\n", binding_text(b));
    }
    out
}

fn text(r: &Value) -> String {
    let xi: Vec<String> = r["scene_xi"]["xi"]
        .as_array()
        .into_iter()
        .flatten()
        .map(|x| format!("{:.4}", x.as_f64().unwrap_or(f64::NAN)))
        .collect();
    let mut out = format!(
        "{}: {} samples, dt = {} s; object {} kg, duration {} s\n",
        r["scene"].as_str().unwrap_or(""),
        r["samples"],
        r["dt"],
        r["mass"],
        r["duration"]
    );
    out += &format!("\nwith the scene's shares ξ = [{}]\n", xi.join(", "));
    out += "  heaviest object:  ";
    out += &limit_text(&r["scene_xi"]["payload"], "kg", "mass", "today's mass");
    out += "  fastest uniform:  ";
    out += &limit_text(
        &r["scene_xi"]["uniform"],
        "s",
        "duration",
        "today's duration",
    );
    out += "  time-optimal:     ";
    out += &time_optimal_text(&r["scene_xi"]["time_optimal"]);
    out += "\nwith the best constant shares\n  heaviest object:  ";
    out += &limit_text(&r["best_xi"]["payload"], "kg", "mass", "today's mass");
    out += "  fastest uniform:  ";
    out += &limit_text(
        &r["best_xi"]["uniform"],
        "s",
        "duration",
        "today's duration",
    );
    out += "  time-optimal:     ";
    out += &time_optimal_text(&r["best_xi"]["time_optimal"]);
    out
}
