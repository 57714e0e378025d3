//! Joint drives: what a joint's motor and gearing add to the torque the rigid bodies need.
//!
//! A motor behind a gear of ratio G with rotor inertia I_m feels the joint's acceleration
//! G times faster: seen from the joint, the rotor is an inertia I_m·G² on the joint's own
//! coordinate (the *armature* of MuJoCo and Pinocchio; Featherstone, "Rigid Body Dynamics
//! Algorithms", 2008, § 9.6, for its place on the diagonal of the mass matrix). Friction in
//! the gear and bearings is a viscous part (URDF `<dynamics damping>`) and a Coulomb part
//! (URDF `<dynamics friction>`), both joint side. The torque a drive must deliver is
//!
//! τ_motor = ID(q, q̇, q̈) + Jᵀw + armature·q̈ + damping·q̇ + friction·s(q̇, q̈),
//!
//! with s the direction of sliding ([`sliding_direction`]).
//!
//! Where the numbers come from in a URDF (read by [`Model::from_urdf_str`]):
//! - `<joint><dynamics damping="…" friction="…"/></joint>`: the standard URDF attributes,
//!   read alike by Pinocchio and Drake;
//! - armature: URDF has no element for it; this crate follows Drake's convention, a
//!   `<transmission>` whose `<actuator>` holds `<drake:rotor_inertia value="I_m"/>` and
//!   `<drake:gear_ratio value="G"/>` (namespace `xmlns:drake="http://drake.mit.edu"`),
//!   armature = I_m·G² (G defaults to 1). It keeps the motor-side numbers as published,
//!   and parsers that do not know it ignore it (urdf-rs drops `<transmission>`).

use nalgebra::DVector;

use crate::checks::check_len;
use crate::error::RobotError;
use crate::model::Model;

/// The namespace of Drake's URDF extensions.
pub const DRAKE_NAMESPACE: &str = "http://drake.mit.edu";

/// A joint rate at or below this (rad/s or m/s) is rest: solving J q̇ = V leaves rates of
/// order 1e-15 on joints that do not move, which must not pick a friction direction.
pub const REST_RATE: f64 = 1e-9;

/// A joint acceleration at or below this (rad/s² or m/s²) does not start a joint at rest
/// moving: the same numerical noise as [`REST_RATE`], on q̈.
pub const REST_ACCELERATION: f64 = 1e-9;

/// One joint's drive, joint side, in SI units (rotational: kg m², N m s/rad, N m;
/// prismatic: kg, N s/m, N).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Drive {
    /// Reflected rotor inertia I_m·G², added to the joint's own inertia.
    pub armature: f64,
    /// Viscous friction coefficient: torque damping·q̇.
    pub damping: f64,
    /// Coulomb friction level: torque friction·s(q̇, q̈), opposing the sliding.
    pub friction: f64,
}

impl Drive {
    /// No armature, no friction: the rigid-body torque is the motor's.
    pub const NONE: Drive = Drive {
        armature: 0.0,
        damping: 0.0,
        friction: 0.0,
    };

    /// The torque this drive adds at joint rate `qd` and acceleration `qdd`.
    pub fn torque(&self, qd: f64, qdd: f64) -> f64 {
        self.armature * qdd + self.damping * qd + self.friction * sliding_direction(qd, qdd)
    }

    /// Checks every value is finite and ≥ 0; `joint` names the joint in the error.
    pub fn checked(self, joint: &str) -> Result<Drive, RobotError> {
        for (field, value) in [
            ("armature", self.armature),
            ("damping", self.damping),
            ("friction", self.friction),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(RobotError::InvalidDrive {
                    joint: joint.to_string(),
                    field,
                    value,
                });
            }
        }
        Ok(self)
    }
}

/// The direction Coulomb friction opposes: sign(q̇) while the joint moves; at rest
/// (|q̇| ≤ [`REST_RATE`]) the sign of q̈, the way the joint starts to slide (friction
/// must be overcome to break away: this is the torque just after the instant), and 0
/// when q̈ is 0 too (|q̈| ≤ [`REST_ACCELERATION`]: a joint held at rest, where
/// friction can hold any torque up to its level, so it adds nothing to the required
/// torque).
pub fn sliding_direction(qd: f64, qdd: f64) -> f64 {
    if qd.abs() > REST_RATE {
        qd.signum()
    } else if qdd.abs() > REST_ACCELERATION {
        qdd.signum()
    } else {
        0.0
    }
}

impl Model {
    /// The drive of each joint, in the order of q ([`Drive::NONE`] where the URDF gives none).
    pub fn drives(&self) -> &[Drive] {
        &self.drives
    }

    /// True if some joint has armature or friction.
    pub fn has_drives(&self) -> bool {
        self.drives.iter().any(|d| *d != Drive::NONE)
    }

    /// The same model with joint `joint`'s drive replaced by `drive` (checked: finite, ≥ 0).
    pub fn with_drive(mut self, joint: &str, drive: Drive) -> Result<Model, RobotError> {
        let j = self.moving_joint(joint)?;
        self.drives[j] = drive.checked(joint)?;
        Ok(self)
    }

    /// The same model without any drive (rigid-body torques only).
    pub fn without_drives(mut self) -> Model {
        self.drives.fill(Drive::NONE);
        self
    }

    /// Each joint's drive torque armature·q̈ + damping·q̇ + friction·s(q̇, q̈) into `out`.
    pub fn drive_torques(
        &self,
        qd: &[f64],
        qdd: &[f64],
        out: &mut DVector<f64>,
    ) -> Result<(), RobotError> {
        check_len("qd", qd, self.dof())?;
        check_len("qdd", qdd, self.dof())?;
        check_len("drive torques", out.as_slice(), self.dof())?;
        // On slices: a DVector's own iterator is a strided one.
        let out = out.as_mut_slice().iter_mut();
        for (((o, d), &v), &a) in out.zip(&self.drives).zip(qd).zip(qdd) {
            *o = d.torque(v, a);
        }
        Ok(())
    }

    /// Index in q of the moving joint `name`; an error listing the joints if there is none.
    fn moving_joint(&self, name: &str) -> Result<usize, RobotError> {
        self.joint_index(name).ok_or_else(|| {
            let names: Vec<&str> = self.joints().iter().map(|j| j.name.as_str()).collect();
            RobotError::UnknownJoint {
                joint: name.to_string(),
                joints: names.join(", "),
            }
        })
    }
}

/// Each moving joint's drive, from the URDF text's `<dynamics>` and Drake `<transmission>`
/// elements (see the module documentation), in the order of `model`'s q.
pub(crate) fn read_drives(text: &str, model: &Model) -> Result<Vec<Drive>, RobotError> {
    let found = scan(text).map_err(|e| RobotError::DriveXml(e.to_string()))?;
    let mut drives = vec![Drive::NONE; model.dof()];
    for (name, damping, friction) in &found.dynamics {
        // A fixed joint does not move: its friction never acts.
        if let Some(j) = model.joint_index(name) {
            drives[j].damping = number("dynamics", "damping", damping.as_deref(), name, 0.0)?;
            drives[j].friction = number("dynamics", "friction", friction.as_deref(), name, 0.0)?;
        }
    }
    let mut seen = vec![false; model.dof()];
    for t in &found.transmissions {
        let Some((name, armature)) = t.armature()? else {
            continue;
        };
        // A joint locked by a reduction to a chain does not move: its rotor never turns.
        if model.locked_joints().iter().any(|l| l.name == name) {
            continue;
        }
        let j = model.moving_joint(name)?;
        if std::mem::replace(&mut seen[j], true) {
            return Err(RobotError::TwoTransmissions(name.to_string()));
        }
        drives[j].armature = armature;
    }
    for (drive, joint) in drives.iter_mut().zip(model.joints()) {
        *drive = drive.checked(&joint.name)?;
    }
    Ok(drives)
}

/// What a URDF says of drives, as written: per `<joint>`, its name and `<dynamics>`
/// attributes; per `<transmission>`, what makes its armature.
#[derive(Default)]
struct Found {
    dynamics: Vec<(String, Option<String>, Option<String>)>,
    transmissions: Vec<Transmission>,
}

/// A `<transmission>`: its name, the first `<joint>`'s name, and its first `<actuator>`'s
/// `<drake:rotor_inertia value>` and `<drake:gear_ratio value>`.
#[derive(Default)]
struct Transmission {
    name: Option<String>,
    joint: Option<String>,
    actuators: usize,
    /// `Some` when the element is there, with its `value` when given.
    rotor_inertia: Option<Option<String>>,
    gear_ratio: Option<Option<String>>,
}

impl Transmission {
    /// The joint it drives and its armature I_m·G², when its `<actuator>` gives a
    /// `<drake:rotor_inertia>` (`None` otherwise: a transmission for other tools).
    fn armature(&self) -> Result<Option<(&str, f64)>, RobotError> {
        let Some(rotor) = &self.rotor_inertia else {
            return Ok(None);
        };
        let label = self.name.as_deref().unwrap_or("(unnamed)");
        let joint = self
            .joint
            .as_deref()
            .ok_or_else(|| RobotError::TransmissionWithoutJoint(label.to_string()))?;
        let inertia = number(
            "drake:rotor_inertia",
            "value",
            rotor.as_deref(),
            joint,
            f64::NAN,
        )?;
        let ratio = match &self.gear_ratio {
            Some(g) => number("drake:gear_ratio", "value", g.as_deref(), joint, f64::NAN)?,
            None => 1.0,
        };
        if !ratio.is_finite() {
            return Err(RobotError::InvalidDrive {
                joint: joint.to_string(),
                field: "gear_ratio",
                value: ratio,
            });
        }
        Ok(Some((joint, inertia * ratio * ratio)))
    }
}

/// One streaming pass over the text (quick-xml, namespaces resolved), keeping only the
/// elements above.
fn scan(text: &str) -> Result<Found, quick_xml::Error> {
    use quick_xml::events::{BytesStart, Event};
    use quick_xml::name::{Namespace, ResolveResult};

    let attribute = |e: &BytesStart, key: &[u8]| -> Result<Option<String>, quick_xml::Error> {
        match e.try_get_attribute(key)? {
            Some(a) => Ok(Some(a.unescape_value()?.into_owned())),
            None => Ok(None),
        }
    };
    let mut reader = quick_xml::NsReader::from_str(text);
    let mut found = Found::default();
    // Local names of the open elements, the root `<robot>` first.
    let mut open: Vec<Vec<u8>> = Vec::new();
    loop {
        let (ns, event) = reader.read_resolved_event()?;
        let drake =
            matches!(ns, ResolveResult::Bound(Namespace(n)) if n == DRAKE_NAMESPACE.as_bytes());
        let (e, empty) = match event {
            Event::Start(e) => (e, false),
            Event::Empty(e) => (e, true),
            Event::End(_) => {
                open.pop();
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let local = e.local_name().as_ref().to_vec();
        let parents: Vec<&[u8]> = open.iter().map(Vec::as_slice).collect();
        match (parents.as_slice(), local.as_slice()) {
            ([_], b"joint") if !drake => {
                let name = attribute(&e, b"name")?.unwrap_or_default();
                found.dynamics.push((name, None, None));
            }
            ([_, b"joint"], b"dynamics") if !drake => {
                if let Some(last) = found.dynamics.last_mut() {
                    last.1 = attribute(&e, b"damping")?;
                    last.2 = attribute(&e, b"friction")?;
                }
            }
            ([_], b"transmission") if !drake => {
                found.transmissions.push(Transmission {
                    name: attribute(&e, b"name")?,
                    ..Transmission::default()
                });
            }
            ([_, b"transmission"], b"joint") if !drake => {
                if let Some(t) = found.transmissions.last_mut().filter(|t| t.joint.is_none()) {
                    t.joint = attribute(&e, b"name")?;
                }
            }
            ([_, b"transmission"], b"actuator") if !drake => {
                if let Some(t) = found.transmissions.last_mut() {
                    t.actuators += 1;
                }
            }
            ([_, b"transmission", b"actuator"], b"rotor_inertia" | b"gear_ratio") if drake => {
                if let Some(t) = found.transmissions.last_mut().filter(|t| t.actuators == 1) {
                    let slot = match local.as_slice() {
                        b"rotor_inertia" => &mut t.rotor_inertia,
                        _ => &mut t.gear_ratio,
                    };
                    if slot.is_none() {
                        *slot = Some(attribute(&e, b"value")?);
                    }
                }
            }
            _ => {}
        }
        if !empty {
            open.push(local);
        }
    }
    Ok(found)
}

/// The number in attribute `attribute` (`default` when absent); `label` (the element's
/// tag) and `joint` name it in the error.
fn number(
    label: &str,
    attribute: &'static str,
    text: Option<&str>,
    joint: &str,
    default: f64,
) -> Result<f64, RobotError> {
    match text {
        None => Ok(default),
        Some(text) => text.trim().parse().map_err(|_| RobotError::DriveNumber {
            joint: joint.to_string(),
            element: label.to_string(),
            attribute,
            found: text.to_string(),
        }),
    }
}
