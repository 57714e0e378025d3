//! Object trajectories: the paper's piecewise-constant accelerations (integrated exactly
//! in translation and to 1e-11 in rotation), or rest-to-rest legs between waypoints.

use coarm_stick::ObjectMotion;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// Largest rotation sub-step (s) of the Magnus integrator; its local error is O(h⁵).
const ROTATION_STEP: f64 = 1e-3;

/// Tolerance (s) on segment contiguity.
pub const TIME_TOLERANCE: f64 = 1e-9;

/// An interval [from, to) of constant CoM acceleration and angular acceleration (world axes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Start time (s).
    pub from: f64,
    /// End time (s).
    pub to: f64,
    /// CoM linear acceleration (m/s², world axes).
    pub linear: Vector3<f64>,
    /// Angular acceleration (rad/s², world axes).
    pub angular: Vector3<f64>,
}

/// Why segments or waypoints do not make a trajectory.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum TrajectoryError {
    /// No segment at all.
    #[error("no segment: a trajectory needs at least one")]
    Empty,
    /// Segment `index` has `to <= from`.
    #[error("segment {index}: `to` = {to} is not after `from` = {from}")]
    NotIncreasing {
        /// The segment's index.
        index: usize,
        /// Its start (s).
        from: f64,
        /// Its end (s).
        to: f64,
    },
    /// Segment `index` starts before the previous one ends.
    #[error("segment {index} starts at {from}, before the previous one ends at {previous_to}")]
    Overlap {
        /// The segment's index.
        index: usize,
        /// Its start (s).
        from: f64,
        /// The previous segment's end (s).
        previous_to: f64,
    },
    /// Segment `index` starts after the previous one ends.
    #[error("segment {index} starts at {from}, after the previous one ends at {previous_to}")]
    Gap {
        /// The segment's index.
        index: usize,
        /// Its start (s).
        from: f64,
        /// The previous segment's end (s).
        previous_to: f64,
    },
    /// Fewer than two waypoints.
    #[error("{found} waypoint(s): a trajectory needs at least two")]
    TooFewWaypoints {
        /// How many there are.
        found: usize,
    },
    /// Waypoint `index` is not later than the one before.
    #[error("waypoint {index} at t = {t} is not later than the one before (t = {previous})")]
    WaypointTime {
        /// The waypoint's index.
        index: usize,
        /// Its time (s).
        t: f64,
        /// The previous waypoint's time (s).
        previous: f64,
    },
    /// A retimed trajectory needs one timing table per moving leg of its path.
    #[error("{found} timing table(s) for a path of {expected} moving leg(s)")]
    TimingTables {
        /// Moving legs of the path.
        expected: usize,
        /// Tables given.
        found: usize,
    },
    /// A knot of a timing table is wrong: `what` says how, `expected` what it should be.
    #[error("timing table {table}, knot {knot}: {what}: expected {expected}, found {found}")]
    Knot {
        /// The table (0: the first moving leg).
        table: usize,
        /// The knot.
        knot: usize,
        /// What is wrong.
        what: &'static str,
        /// The value it should have (or the bound it must respect).
        expected: f64,
        /// The value given.
        found: f64,
    },
}

/// The object's kinematic state at one instant, world axes; `position` is the CoM.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectState {
    /// Time (s).
    pub t: f64,
    /// CoM position (m).
    pub position: Vector3<f64>,
    /// Object frame → world.
    pub orientation: UnitQuaternion<f64>,
    /// CoM velocity (m/s).
    pub velocity: Vector3<f64>,
    /// Angular velocity (rad/s).
    pub angular_velocity: Vector3<f64>,
    /// CoM acceleration (m/s²).
    pub linear_acceleration: Vector3<f64>,
    /// Angular acceleration (rad/s²).
    pub angular_acceleration: Vector3<f64>,
}

impl ObjectState {
    /// The object's pose in world.
    pub fn pose(&self) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::from(self.position), self.orientation)
    }

    /// The motion the allocation needs (Eqs. (4)–(6)).
    pub fn motion(&self) -> ObjectMotion {
        ObjectMotion {
            orientation: self.orientation,
            linear_acceleration: self.linear_acceleration,
            angular_velocity: self.angular_velocity,
            angular_acceleration: self.angular_acceleration,
        }
    }

    /// The state `tau` seconds later under constant accelerations `linear`, `angular`.
    fn advance(&self, tau: f64, linear: Vector3<f64>, angular: Vector3<f64>) -> ObjectState {
        ObjectState {
            t: self.t + tau,
            position: self.position + self.velocity * tau + linear * (0.5 * tau * tau),
            orientation: rotate(self.orientation, self.angular_velocity, angular, tau),
            velocity: self.velocity + linear * tau,
            angular_velocity: self.angular_velocity + angular * tau,
            linear_acceleration: linear,
            angular_acceleration: angular,
        }
    }
}

/// Integrates Ṙ = [ω]× R with ω(τ) = w0 + a τ in world axes over `tau`.
///
/// When ω keeps its direction the rotation is about a fixed axis and exact. Otherwise
/// each sub-step uses the Magnus expansion, which for a linear ω(τ) reads
/// Ω = ∫ω dτ + (h³/12) a × w(start): exact to O(h⁵) per step.
fn rotate(
    q0: UnitQuaternion<f64>,
    w0: Vector3<f64>,
    a: Vector3<f64>,
    tau: f64,
) -> UnitQuaternion<f64> {
    let cross = w0.cross(&a);
    if cross.norm() <= 1e-14 * (w0.norm() * a.norm()).max(f64::MIN_POSITIVE) {
        let angle = w0 * tau + a * (0.5 * tau * tau);
        return UnitQuaternion::from_scaled_axis(angle) * q0;
    }
    let steps = (tau / ROTATION_STEP).ceil().max(1.0) as usize;
    let h = tau / steps as f64;
    let mut q = q0;
    for k in 0..steps {
        let w = w0 + a * (k as f64 * h);
        let omega = w * h + a * (0.5 * h * h) + a.cross(&w) * (h * h * h / 12.0);
        q = UnitQuaternion::from_scaled_axis(omega) * q;
    }
    q
}

/// The timing law between two waypoints, as s(u) on u = (t − t_k)/(t_{k+1} − t_k).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Timing {
    /// s = 10u³ − 15u⁴ + 6u⁵: velocity and acceleration vanish at both waypoints.
    Quintic,
    /// Constant acceleration for the fraction `ramp` of the leg, cruise, constant braking.
    Trapezoidal {
        /// Fraction of the leg spent accelerating (and braking), in (0, 0.5].
        ramp: f64,
    },
}

impl Timing {
    /// s(u), s'(u), s''(u) on [0, 1].
    fn profile(self, u: f64) -> (f64, f64, f64) {
        match self {
            Timing::Quintic => (
                u * u * u * (10.0 + u * (-15.0 + 6.0 * u)),
                30.0 * u * u * (1.0 - u) * (1.0 - u),
                60.0 * u * (1.0 - u) * (1.0 - 2.0 * u),
            ),
            Timing::Trapezoidal { ramp } => {
                // Peak speed 1/(1 − ramp) reached with acceleration 1/(ramp·(1 − ramp)).
                let v = 1.0 / (1.0 - ramp);
                let a = v / ramp;
                if u < ramp {
                    (0.5 * a * u * u, a * u, a)
                } else if u <= 1.0 - ramp {
                    (0.5 * v * ramp + v * (u - ramp), v, 0.0)
                } else {
                    let w = 1.0 - u;
                    (1.0 - 0.5 * a * w * w, a * w, -a)
                }
            }
        }
    }
}

/// The object's pose at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Waypoint {
    /// Time (s).
    pub t: f64,
    /// Object frame (CoM) in world.
    pub pose: Isometry3<f64>,
}

#[derive(Debug, Clone)]
enum Path {
    Segments {
        segments: Vec<Segment>,
        /// State at the start of each segment.
        starts: Vec<ObjectState>,
    },
    Waypoints {
        waypoints: Vec<Waypoint>,
        timing: Timing,
    },
    /// The path of `base`, timed by one table per moving leg.
    Retimed {
        base: Box<Trajectory>,
        /// The base's leg each table times.
        legs: Vec<usize>,
        tables: Vec<Vec<Knot>>,
    },
}

/// The object's motion over [start, end]: contiguous constant-acceleration segments
/// from an initial state, or rest-to-rest legs between waypoints.
#[derive(Debug, Clone)]
pub struct Trajectory {
    path: Path,
}

impl Trajectory {
    /// Segments from an initial state; they must be contiguous and increasing.
    pub fn from_segments(
        initial_pose: Isometry3<f64>,
        initial_velocity: Vector3<f64>,
        initial_angular_velocity: Vector3<f64>,
        segments: Vec<Segment>,
    ) -> Result<Self, TrajectoryError> {
        check_segments(&segments)?;
        let mut state = ObjectState {
            t: segments[0].from,
            position: initial_pose.translation.vector,
            orientation: initial_pose.rotation,
            velocity: initial_velocity,
            angular_velocity: initial_angular_velocity,
            linear_acceleration: segments[0].linear,
            angular_acceleration: segments[0].angular,
        };
        let mut starts = Vec::with_capacity(segments.len());
        for s in &segments {
            state.t = s.from;
            state.linear_acceleration = s.linear;
            state.angular_acceleration = s.angular;
            starts.push(state);
            state = state.advance(s.to - s.from, s.linear, s.angular);
        }
        Ok(Self {
            path: Path::Segments { segments, starts },
        })
    }

    /// Rest-to-rest legs between at least two waypoints at increasing times: the CoM on
    /// a straight line, the orientation about the fixed axis of the relative rotation
    /// (the shorter way round), both following `timing`.
    pub fn from_waypoints(
        waypoints: Vec<Waypoint>,
        timing: Timing,
    ) -> Result<Self, TrajectoryError> {
        if waypoints.len() < 2 {
            return Err(TrajectoryError::TooFewWaypoints {
                found: waypoints.len(),
            });
        }
        if let Some(index) = (1..waypoints.len()).find(|&k| waypoints[k].t <= waypoints[k - 1].t) {
            return Err(TrajectoryError::WaypointTime {
                index,
                t: waypoints[index].t,
                previous: waypoints[index - 1].t,
            });
        }
        Ok(Self {
            path: Path::Waypoints { waypoints, timing },
        })
    }

    /// First time (s).
    pub fn start(&self) -> f64 {
        match &self.path {
            Path::Segments { segments, .. } => segments[0].from,
            Path::Waypoints { waypoints, .. } => waypoints[0].t,
            Path::Retimed { tables, .. } => tables[0][0].t,
        }
    }

    /// Last time (s).
    pub fn end(&self) -> f64 {
        match &self.path {
            Path::Segments { segments, .. } => segments[segments.len() - 1].to,
            Path::Waypoints { waypoints, .. } => waypoints[waypoints.len() - 1].t,
            Path::Retimed { tables, .. } => tables[tables.len() - 1].last().expect("2 knots").t,
        }
    }

    /// The state at `t`, or `None` outside [start, end]. Segment (leg) k holds on
    /// [from, to); the last one includes its end.
    pub fn state_at(&self, t: f64) -> Option<ObjectState> {
        if !(self.start()..=self.end()).contains(&t) {
            return None;
        }
        Some(match &self.path {
            Path::Segments { segments, starts } => {
                let k = segments
                    .partition_point(|s| s.to <= t)
                    .min(segments.len() - 1);
                let s = &segments[k];
                starts[k].advance(t - s.from, s.linear, s.angular)
            }
            Path::Waypoints { waypoints, timing } => {
                let k = waypoints
                    .partition_point(|w| w.t <= t)
                    .clamp(1, waypoints.len() - 1);
                leg_state(&waypoints[k - 1], &waypoints[k], *timing, t)
            }
            Path::Retimed { base, legs, tables } => {
                let i = tables
                    .partition_point(|knots| knots[knots.len() - 1].t < t)
                    .min(tables.len() - 1);
                let (s, sd, sdd) = along(&tables[i], t);
                ObjectState {
                    t,
                    ..base.legs()[legs[i]].state(s, sd, sdd)
                }
            }
        })
    }

    /// Sample times start, start + dt, ..., and the end itself. A grid time within
    /// [`TIME_TOLERANCE`] of the end is the end: no sample falls a rounding error past it
    /// (`start + k·dt` can exceed `end` by an ulp when the duration is a multiple of dt).
    pub fn sample_times(&self, dt: f64) -> impl Iterator<Item = f64> + '_ {
        let (start, end) = (self.start(), self.end());
        // Grid points with start + k·dt < end − tolerance: k < (end − start − tol) / dt.
        let before_end = ((end - start - TIME_TOLERANCE) / dt).ceil().max(1.0) as usize;
        (0..before_end)
            .map(move |k| start + k as f64 * dt)
            .chain(std::iter::once(end))
    }

    /// The states at [`Trajectory::sample_times`], each advanced from the one before
    /// (constant memory, and no re-integration from the segment start).
    pub fn states(&self, dt: f64) -> impl Iterator<Item = ObjectState> + '_ {
        let mut last: Option<(usize, ObjectState)> = None;
        self.sample_times(dt).map(move |t| {
            let state = match (&self.path, last) {
                (Path::Segments { segments, .. }, Some((k, prev)))
                    if t >= prev.t && (t < segments[k].to || k + 1 == segments.len()) =>
                {
                    let s = &segments[k];
                    prev.advance(t - prev.t, s.linear, s.angular)
                }
                _ => self
                    .state_at(t)
                    .expect("sample times lie on the trajectory"),
            };
            if let Path::Segments { segments, .. } = &self.path {
                let k = segments
                    .partition_point(|s| s.to <= t)
                    .min(segments.len() - 1);
                last = Some((k, state));
            }
            state
        })
    }
}

impl Trajectory {
    /// The same path run `kappa` times slower (`t → κt`, κ > 0): times × κ, velocities
    /// ÷ κ, accelerations ÷ κ² (the state at κt is the state at t with these scalings;
    /// for waypoint legs because s(u) depends on u = (t − t_k)/(t_{k+1} − t_k) alone).
    pub fn slowed(&self, kappa: f64) -> Trajectory {
        let path = match &self.path {
            Path::Segments { segments, starts } => {
                let scaled: Vec<Segment> = segments
                    .iter()
                    .map(|s| Segment {
                        from: s.from * kappa,
                        to: s.to * kappa,
                        linear: s.linear / (kappa * kappa),
                        angular: s.angular / (kappa * kappa),
                    })
                    .collect();
                let first = &starts[0];
                return Trajectory::from_segments(
                    first.pose(),
                    first.velocity / kappa,
                    first.angular_velocity / kappa,
                    scaled,
                )
                .expect("scaling by κ > 0 keeps segments contiguous and increasing");
            }
            Path::Waypoints { waypoints, timing } => Path::Waypoints {
                waypoints: waypoints
                    .iter()
                    .map(|w| Waypoint {
                        t: w.t * kappa,
                        pose: w.pose,
                    })
                    .collect(),
                timing: *timing,
            },
            Path::Retimed { base, legs, tables } => Path::Retimed {
                base: base.clone(),
                legs: legs.clone(),
                tables: tables
                    .iter()
                    .map(|knots| {
                        knots
                            .iter()
                            .map(|k| Knot {
                                t: k.t * kappa,
                                s: k.s,
                                sd: k.sd / kappa,
                            })
                            .collect()
                    })
                    .collect(),
            },
        };
        Trajectory { path }
    }
}

/// The state at `t` on the leg from `a` to `b`.
fn leg_state(a: &Waypoint, b: &Waypoint, timing: Timing, t: f64) -> ObjectState {
    let span = b.t - a.t;
    let (s, ds, dds) = timing.profile(((t - a.t) / span).clamp(0.0, 1.0));
    ObjectState {
        t,
        ..line_state(a, b, s, ds / span, dds / (span * span))
    }
}

/// The object on the straight line and fixed-axis turn from `a` to `b` at the fraction
/// `s` of the way, moving along it at ṡ = `sd`, s̈ = `sdd`: X(s) is linear in s (CoM
/// a + s·d, orientation exp(s·θ)·R_a), so velocity d·ṡ, ω = θ·ṡ, acceleration d·s̈,
/// ω̇ = θ·s̈ (`t` is set to s).
fn line_state(a: &Waypoint, b: &Waypoint, s: f64, sd: f64, sdd: f64) -> ObjectState {
    let d = b.pose.translation.vector - a.pose.translation.vector;
    // World-frame rotation from a to b: R_b = exp(θ) R_a.
    let theta = (b.pose.rotation * a.pose.rotation.inverse()).scaled_axis();
    ObjectState {
        t: s,
        position: a.pose.translation.vector + d * s,
        orientation: UnitQuaternion::from_scaled_axis(theta * s) * a.pose.rotation,
        velocity: d * sd,
        angular_velocity: theta * sd,
        linear_acceleration: d * sdd,
        angular_acceleration: theta * sdd,
    }
}

/// One knot of a retimed leg's timing table: at time `t` the path position is `s`,
/// moving along the path at ṡ = `sd` (s̈ is constant from one knot to the next).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Knot {
    /// Time (s).
    pub t: f64,
    /// Path position (the leg's parameter, [`PathLeg::range`]).
    pub s: f64,
    /// ṡ (1/s of the parameter).
    pub sd: f64,
}

/// Relative tolerance on a timing table's s: its ends and the constant-s̈ identity.
pub const KNOT_TOLERANCE: f64 = 1e-9;

/// (s, ṡ, s̈) at `t` on a timing table: on [t_k, t_{k+1}], s̈ = (ṡ_{k+1} − ṡ_k)/Δt,
/// s = s_k + ṡ_k·τ + ½s̈·τ², ṡ = ṡ_k + s̈·τ with τ = t − t_k.
fn along(knots: &[Knot], t: f64) -> (f64, f64, f64) {
    let k = knots
        .partition_point(|x| x.t <= t)
        .clamp(1, knots.len() - 1)
        - 1;
    let (a, b) = (knots[k], knots[k + 1]);
    let sdd = (b.sd - a.sd) / (b.t - a.t);
    let tau = (t - a.t).clamp(0.0, b.t - a.t);
    (
        a.s + a.sd * tau + 0.5 * sdd * tau * tau,
        a.sd + sdd * tau,
        sdd,
    )
}

/// The checks of [`Trajectory::retimed`] on one table.
fn check_knots(
    table: usize,
    knots: &[Knot],
    range: (f64, f64),
    rest: (f64, f64),
    previous_end: Option<f64>,
) -> Result<(), TrajectoryError> {
    let bad = |knot, what, expected, found| {
        Err(TrajectoryError::Knot {
            table,
            knot,
            what,
            expected,
            found,
        })
    };
    if knots.len() < 2 {
        return bad(0, "knots in the table (at least)", 2.0, knots.len() as f64);
    }
    let tol = KNOT_TOLERANCE * (range.1 - range.0).abs().max(1.0);
    let last = knots.len() - 1;
    for (k, x) in knots.iter().enumerate() {
        if !x.t.is_finite() {
            return bad(k, "a finite time", 0.0, x.t);
        }
        if !(x.sd.is_finite() && x.sd >= 0.0) {
            return bad(k, "ṡ finite and ≥ (lower bound)", 0.0, x.sd);
        }
        if k > 0 && x.t <= knots[k - 1].t {
            return bad(k, "a time after the previous knot's", knots[k - 1].t, x.t);
        }
    }
    if let Some(end) = previous_end
        && (knots[0].t - end).abs() > TIME_TOLERANCE
    {
        return bad(0, "t where the previous table ends", end, knots[0].t);
    }
    if (knots[0].s - range.0).abs() > tol {
        return bad(0, "s at the start of the leg", range.0, knots[0].s);
    }
    if (knots[last].s - range.1).abs() > tol {
        return bad(last, "s at the end of the leg", range.1, knots[last].s);
    }
    if rest.0 == 0.0 && knots[0].sd != 0.0 {
        return bad(0, "ṡ where the leg starts at rest", 0.0, knots[0].sd);
    }
    if rest.1 == 0.0 && knots[last].sd != 0.0 {
        return bad(last, "ṡ where the leg ends at rest", 0.0, knots[last].sd);
    }
    for k in 0..last {
        let (a, b) = (knots[k], knots[k + 1]);
        let expected = a.s + 0.5 * (a.sd + b.sd) * (b.t - a.t);
        if (b.s - expected).abs() > tol {
            return bad(
                k + 1,
                "s = s_k + ½(ṡ_k + ṡ_k+1)·Δt (constant s̈)",
                expected,
                b.s,
            );
        }
    }
    Ok(())
}

/// An object speed at or below this (m/s, rad/s) is rest: the segment trajectories'
/// integrated velocities leave rounding errors of order 1e-17 where they stop.
pub const REST_SPEED: f64 = 1e-9;

/// One leg of the object's geometric path X(s), the form time-optimal retiming works on:
/// the object at path position s moving with ṡ, s̈ ([`PathLeg::state`]) has velocity
/// X′(s)·ṡ and acceleration X′(s)·s̈ + X″(s)·ṡ² (angular alike).
#[derive(Debug, Clone, Copy)]
pub enum PathLeg<'a> {
    /// From one waypoint to the next: s ∈ [0, 1] the fraction of the way, X′ = (d, θ),
    /// X″ = 0.
    Line {
        /// Start of the leg.
        from: Waypoint,
        /// End of the leg.
        to: Waypoint,
    },
    /// A segment trajectory as one leg, s the nominal time: X′(s) and X″(s) are the
    /// nominal velocity and acceleration at t = s.
    Timed {
        /// The trajectory.
        trajectory: &'a Trajectory,
    },
}

impl PathLeg<'_> {
    /// The range of s.
    pub fn range(&self) -> (f64, f64) {
        match self {
            PathLeg::Line { .. } => (0.0, 1.0),
            PathLeg::Timed { trajectory } => (trajectory.start(), trajectory.end()),
        }
    }

    /// The leg's duration on the nominal timing (s).
    pub fn nominal_duration(&self) -> f64 {
        match self {
            PathLeg::Line { from, to } => to.t - from.t,
            PathLeg::Timed { trajectory } => trajectory.end() - trajectory.start(),
        }
    }

    /// Whether the object moves on this leg at all (a waypoint repeated is a hold).
    pub fn moves(&self) -> bool {
        match self {
            PathLeg::Line { from, to } => {
                let d = to.pose.translation.vector - from.pose.translation.vector;
                let turn = (to.pose.rotation * from.pose.rotation.inverse()).angle();
                d.norm() > 0.0 || turn > 0.0
            }
            PathLeg::Timed { .. } => true,
        }
    }

    /// ṡ at the start and at the end on the nominal timing: 0 where the object is at rest
    /// (every waypoint leg), 1 for a segment trajectory that starts (ends) moving, whose
    /// parameter is its time.
    pub fn end_speeds(&self) -> (f64, f64) {
        match self {
            PathLeg::Line { .. } => (0.0, 0.0),
            PathLeg::Timed { trajectory } => {
                let moving = |t: f64| {
                    trajectory.state_at(t).is_some_and(|s| {
                        s.velocity.norm() > REST_SPEED || s.angular_velocity.norm() > REST_SPEED
                    })
                };
                let speed = |t| if moving(t) { 1.0 } else { 0.0 };
                (speed(trajectory.start()), speed(trajectory.end()))
            }
        }
    }

    /// The object at path position `s` (clamped to the range) moving with ṡ = `sd`,
    /// s̈ = `sdd`; its `t` is s.
    pub fn state(&self, s: f64, sd: f64, sdd: f64) -> ObjectState {
        match self {
            PathLeg::Line { from, to } => line_state(from, to, s.clamp(0.0, 1.0), sd, sdd),
            PathLeg::Timed { trajectory } => {
                let n = trajectory
                    .state_at(s.clamp(trajectory.start(), trajectory.end()))
                    .expect("clamped to the trajectory");
                ObjectState {
                    t: s,
                    velocity: n.velocity * sd,
                    angular_velocity: n.angular_velocity * sd,
                    linear_acceleration: n.velocity * sdd + n.linear_acceleration * (sd * sd),
                    angular_acceleration: n.angular_velocity * sdd
                        + n.angular_acceleration * (sd * sd),
                    ..n
                }
            }
        }
    }
}

impl Trajectory {
    /// The geometric path, leg by leg: one [`PathLeg::Line`] per pair of successive
    /// waypoints, or the whole segment trajectory as one [`PathLeg::Timed`].
    pub fn legs(&self) -> Vec<PathLeg<'_>> {
        match &self.path {
            Path::Waypoints { waypoints, .. } => waypoints
                .windows(2)
                .map(|w| PathLeg::Line {
                    from: w[0],
                    to: w[1],
                })
                .collect(),
            Path::Segments { .. } => vec![PathLeg::Timed { trajectory: self }],
            Path::Retimed { base, .. } => base.legs(),
        }
    }

    /// The path of `base` timed by `tables`, one per moving leg of it in order (a hold, a
    /// waypoint repeated, takes no time): s(t) on each leg with constant s̈ between knots
    /// ([`Knot`]), the object at X(s(t)) ([`PathLeg::state`]).
    ///
    /// Errors ([`TrajectoryError::TimingTables`], [`TrajectoryError::Knot`]): not one
    /// table per moving leg; a table with fewer than 2 knots; times not increasing or
    /// not contiguous from one table to the next; the first (last) s not the start (end)
    /// of its leg; a ṡ negative or not finite; ṡ not 0 where the leg starts or ends at
    /// rest; s_{k+1} − s_k ≠ ½(ṡ_k + ṡ_{k+1})·(t_{k+1} − t_k) (constant s̈).
    pub fn retimed(base: Trajectory, tables: Vec<Vec<Knot>>) -> Result<Self, TrajectoryError> {
        let all = base.legs();
        let legs: Vec<usize> = (0..all.len()).filter(|&i| all[i].moves()).collect();
        if tables.len() != legs.len() || legs.is_empty() {
            return Err(TrajectoryError::TimingTables {
                expected: legs.len(),
                found: tables.len(),
            });
        }
        let mut previous_end: Option<f64> = None;
        for (table, (knots, &leg)) in tables.iter().zip(&legs).enumerate() {
            let range = all[leg].range();
            let rest = all[leg].end_speeds();
            check_knots(table, knots, range, rest, previous_end)?;
            previous_end = Some(knots[knots.len() - 1].t);
        }
        Ok(Trajectory {
            path: Path::Retimed {
                base: Box::new(base),
                legs,
                tables,
            },
        })
    }
}

fn check_segments(segments: &[Segment]) -> Result<(), TrajectoryError> {
    if segments.is_empty() {
        return Err(TrajectoryError::Empty);
    }
    for (index, s) in segments.iter().enumerate() {
        if s.to <= s.from {
            return Err(TrajectoryError::NotIncreasing {
                index,
                from: s.from,
                to: s.to,
            });
        }
        if index > 0 {
            let previous_to = segments[index - 1].to;
            if s.from < previous_to - TIME_TOLERANCE {
                return Err(TrajectoryError::Overlap {
                    index,
                    from: s.from,
                    previous_to,
                });
            }
            if s.from > previous_to + TIME_TOLERANCE {
                return Err(TrajectoryError::Gap {
                    index,
                    from: s.from,
                    previous_to,
                });
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn segment(from: f64, to: f64, linear: [f64; 3], angular: [f64; 3]) -> Segment {
        Segment {
            from,
            to,
            linear: linear.into(),
            angular: angular.into(),
        }
    }

    fn tumbling() -> Trajectory {
        Trajectory::from_segments(
            Isometry3::translation(0.1, -0.2, 0.3),
            Vector3::new(0.2, 0.0, -0.1),
            Vector3::new(0.3, -0.5, 0.8),
            vec![
                segment(0.0, 0.7, [0.5, 0.1, 0.2], [1.0, 0.4, -0.3]),
                segment(0.7, 1.5, [-0.2, 0.0, 0.3], [-0.5, 1.2, 0.6]),
            ],
        )
        .unwrap()
    }

    #[test]
    fn paper_profile_ends_at_rest_after_the_hand_computed_rise() {
        // a = +0.063 on [0, 0.64), 0 until 2.56, -0.063 until 3.2 (the paper's section 4).
        let a = 0.063;
        let t = Trajectory::from_segments(
            Isometry3::identity(),
            Vector3::zeros(),
            Vector3::zeros(),
            vec![
                segment(0.0, 0.64, [0.0, 0.0, a], [0.0; 3]),
                segment(0.64, 2.56, [0.0; 3], [0.0; 3]),
                segment(2.56, 3.2, [0.0, 0.0, -a], [0.0; 3]),
            ],
        )
        .unwrap();
        let end = t.state_at(3.2).unwrap();
        // Rise = a·0.64² (two ramps of ½·a·0.64²) + a·0.64·1.92 (cruise).
        let rise = a * 0.64 * 0.64 + a * 0.64 * 1.92;
        assert!((end.position.z - rise).abs() < 1e-12, "{}", end.position.z);
        assert!(end.velocity.norm() < 1e-12);
        assert_eq!(t.state_at(0.3).unwrap().linear_acceleration.z, a);
        assert_eq!(t.state_at(1.5).unwrap().linear_acceleration.z, 0.0);
        assert_eq!(t.state_at(3.0).unwrap().linear_acceleration.z, -a);
        assert!(t.state_at(3.2000001).is_none());
        assert!(t.state_at(-0.1).is_none());
    }

    #[test]
    fn velocities_are_derivatives_of_the_pose() {
        let t = tumbling();
        let h = 1e-5;
        for &time in &[0.05, 0.4, 0.69, 0.71, 1.2, 1.45] {
            let (a, b, c) = (
                t.state_at(time - h).unwrap(),
                t.state_at(time).unwrap(),
                t.state_at(time + h).unwrap(),
            );
            let v = (c.position - a.position) / (2.0 * h);
            assert!((v - b.velocity).norm() < 1e-8, "v at {time}");
            // World angular velocity: R(t+h) R(t-h)ᵀ ≈ exp(2h ω).
            let w = (c.orientation * a.orientation.inverse()).scaled_axis() / (2.0 * h);
            assert!(
                (w - b.angular_velocity).norm() < 1e-7,
                "ω at {time}: {w} vs {}",
                b.angular_velocity
            );
            let dw = (c.angular_velocity - a.angular_velocity) / (2.0 * h);
            assert!((dw - b.angular_acceleration).norm() < 1e-8);
        }
    }

    #[test]
    fn rotation_is_converged_against_a_finer_integration() {
        // The same motion integrated with 1/8 of the step must agree to 1e-11.
        let (q0, w0, a) = (
            UnitQuaternion::identity(),
            Vector3::new(0.3, -0.5, 0.8),
            Vector3::new(1.0, 0.4, -0.3),
        );
        let coarse = rotate(q0, w0, a, 0.7);
        let mut fine = q0;
        let n = 8 * (0.7 / ROTATION_STEP).ceil() as usize;
        let h = 0.7 / n as f64;
        for k in 0..n {
            fine = rotate(fine, w0 + a * (k as f64 * h), a, h);
        }
        assert!(coarse.angle_to(&fine) < 1e-11, "{}", coarse.angle_to(&fine));
    }

    #[test]
    fn fixed_axis_rotation_matches_the_closed_form() {
        let axis = Vector3::new(1.0, 2.0, -2.0) / 3.0;
        let q = rotate(UnitQuaternion::identity(), axis * 0.5, axis * 2.0, 1.5);
        // θ = 0.5·1.5 + ½·2·1.5² = 3.0 rad about `axis`.
        let expected = UnitQuaternion::from_scaled_axis(axis * 3.0);
        assert!(q.angle_to(&expected) < 1e-14);
    }

    #[test]
    fn segments_must_be_contiguous_and_increasing() {
        let id = Isometry3::identity();
        let z = Vector3::zeros();
        let make = |s| Trajectory::from_segments(id, z, z, s).map(|_| ());
        assert_eq!(make(vec![]), Err(TrajectoryError::Empty));
        assert!(matches!(
            make(vec![
                segment(0.0, 1.0, [0.0; 3], [0.0; 3]),
                segment(0.9, 2.0, [0.0; 3], [0.0; 3])
            ]),
            Err(TrajectoryError::Overlap { index: 1, .. })
        ));
        assert!(matches!(
            make(vec![
                segment(0.0, 1.0, [0.0; 3], [0.0; 3]),
                segment(1.1, 2.0, [0.0; 3], [0.0; 3])
            ]),
            Err(TrajectoryError::Gap { index: 1, .. })
        ));
        assert!(matches!(
            make(vec![segment(1.0, 1.0, [0.0; 3], [0.0; 3])]),
            Err(TrajectoryError::NotIncreasing { index: 0, .. })
        ));
    }

    #[test]
    fn sample_times_cover_the_trajectory_and_its_end() {
        let t = tumbling();
        let times: Vec<f64> = t.sample_times(0.5).collect();
        assert_eq!(times, vec![0.0, 0.5, 1.0, 1.5]);
        let times: Vec<f64> = t.sample_times(0.4).collect();
        assert_eq!(times.len(), 5);
        assert_eq!(*times.last().unwrap(), 1.5);
    }
}

#[cfg(test)]
mod waypoint_tests {
    use super::*;

    fn pose(xyz: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::from(Vector3::from(xyz)),
            UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
        )
    }

    fn three_legs(timing: Timing) -> Trajectory {
        Trajectory::from_waypoints(
            vec![
                Waypoint {
                    t: 0.0,
                    pose: pose([0.0, 0.0, 0.5], [0.0, 0.0, 0.0]),
                },
                Waypoint {
                    t: 1.5,
                    pose: pose([0.3, 0.1, 0.7], [0.2, -0.4, 1.0]),
                },
                Waypoint {
                    t: 2.5,
                    pose: pose([0.3, -0.2, 0.6], [-0.1, 0.3, -0.5]),
                },
                Waypoint {
                    t: 4.0,
                    pose: pose([0.0, 0.0, 0.5], [0.0, 0.0, 0.0]),
                },
            ],
            timing,
        )
        .unwrap()
    }

    #[test]
    fn waypoints_are_reached_at_rest() {
        for timing in [Timing::Quintic, Timing::Trapezoidal { ramp: 0.25 }] {
            let t = three_legs(timing);
            for (time, xyz) in [
                (1.5, [0.3, 0.1, 0.7]),
                (2.5, [0.3, -0.2, 0.6]),
                (4.0, [0.0, 0.0, 0.5]),
            ] {
                let s = t.state_at(time).unwrap();
                assert!((s.position - Vector3::from(xyz)).norm() < 1e-14);
                assert!(s.velocity.norm() < 1e-14 && s.angular_velocity.norm() < 1e-14);
            }
            let end = t.state_at(4.0).unwrap();
            assert!(end.orientation.angle() < 1e-14);
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let h = 1e-6;
        for timing in [Timing::Quintic, Timing::Trapezoidal { ramp: 0.3 }] {
            let t = three_legs(timing);
            for &time in &[0.2, 0.7, 1.2, 1.9, 2.8, 3.9] {
                let (a, b, c) = (
                    t.state_at(time - h).unwrap(),
                    t.state_at(time).unwrap(),
                    t.state_at(time + h).unwrap(),
                );
                assert!(((c.position - a.position) / (2.0 * h) - b.velocity).norm() < 1e-8);
                assert!(
                    ((c.velocity - a.velocity) / (2.0 * h) - b.linear_acceleration).norm() < 1e-6
                );
                let w = (c.orientation * a.orientation.inverse()).scaled_axis() / (2.0 * h);
                assert!(
                    (w - b.angular_velocity).norm() < 1e-8,
                    "{timing:?} ω at {time}"
                );
                let dw = (c.angular_velocity - a.angular_velocity) / (2.0 * h);
                assert!((dw - b.angular_acceleration).norm() < 1e-6);
            }
        }
    }

    #[test]
    fn quintic_peak_speed_is_15_over_8_of_the_mean() {
        // s'(½) = 30·¼·¼ = 15/8: the peak speed of a quintic leg is 1.875× its mean speed.
        let t = three_legs(Timing::Quintic);
        let v = t.state_at(0.75).unwrap().velocity.norm();
        let mean: f64 = Vector3::new(0.3, 0.1, 0.2).norm() / 1.5;
        assert!((v / mean - 1.875).abs() < 1e-12);
    }

    #[test]
    fn trapezoid_cruises_at_the_peak_speed() {
        // ramp 0.25: peak speed = mean / (1 − 0.25), constant over the middle half.
        let t = three_legs(Timing::Trapezoidal { ramp: 0.25 });
        let mean: f64 = Vector3::new(0.3, 0.1, 0.2).norm() / 1.5;
        for time in [0.5, 0.75, 1.0] {
            let s = t.state_at(time).unwrap();
            assert!((s.velocity.norm() - mean / 0.75).abs() < 1e-12);
            assert!(s.linear_acceleration.norm() < 1e-12);
        }
    }

    #[test]
    fn waypoint_times_must_increase() {
        let w = |t| Waypoint {
            t,
            pose: Isometry3::identity(),
        };
        assert_eq!(
            Trajectory::from_waypoints(vec![w(0.0)], Timing::Quintic).err(),
            Some(TrajectoryError::TooFewWaypoints { found: 1 })
        );
        assert_eq!(
            Trajectory::from_waypoints(vec![w(0.0), w(1.0), w(1.0)], Timing::Quintic).err(),
            Some(TrajectoryError::WaypointTime {
                index: 2,
                t: 1.0,
                previous: 1.0
            })
        );
    }

    #[test]
    fn streamed_states_equal_direct_evaluation() {
        let seg = Trajectory::from_segments(
            Isometry3::identity(),
            Vector3::new(0.1, 0.0, 0.0),
            Vector3::new(0.0, 0.4, 0.2),
            vec![
                Segment {
                    from: 0.0,
                    to: 0.55,
                    linear: Vector3::new(0.0, 0.0, 1.0),
                    angular: Vector3::new(0.5, 0.0, 0.1),
                },
                Segment {
                    from: 0.55,
                    to: 1.0,
                    linear: Vector3::zeros(),
                    angular: Vector3::new(0.0, -0.3, 0.0),
                },
            ],
        )
        .unwrap();
        for traj in [seg, three_legs(Timing::Quintic)] {
            let mut n = 0;
            for (streamed, t) in traj.states(0.05).zip(traj.sample_times(0.05)) {
                let direct = traj.state_at(t).unwrap();
                assert_eq!(streamed.t, t);
                assert!((streamed.position - direct.position).norm() < 1e-12);
                assert!(streamed.orientation.angle_to(&direct.orientation) < 1e-11);
                assert!((streamed.angular_velocity - direct.angular_velocity).norm() < 1e-12);
                n += 1;
            }
            assert_eq!(n, traj.sample_times(0.05).count());
        }
    }

    /// A segment trajectory retimed by the identity timing s = t (ṡ = 1 at every knot)
    /// is itself; timed twice as slow (s = t/2, ṡ = ½) it is [`Trajectory::slowed`] by 2.
    #[test]
    fn retimed_by_the_identity_is_the_trajectory_and_by_half_speed_is_slowed() {
        let base = Trajectory::from_segments(
            Isometry3::translation(0.1, -0.2, 0.3),
            Vector3::new(0.2, 0.0, -0.1),
            Vector3::new(0.3, -0.5, 0.8),
            vec![Segment {
                from: 0.0,
                to: 0.7,
                linear: Vector3::new(0.5, 0.1, 0.2),
                angular: Vector3::new(1.0, 0.4, -0.3),
            }],
        )
        .unwrap();
        let (t0, t1) = (base.start(), base.end());
        let knots = |kappa: f64| {
            (0..=10)
                .map(|k| {
                    let s = t0 + (t1 - t0) * k as f64 / 10.0;
                    Knot {
                        t: t0 + kappa * (s - t0),
                        s,
                        sd: 1.0 / kappa,
                    }
                })
                .collect::<Vec<_>>()
        };
        let same = Trajectory::retimed(base.clone(), vec![knots(1.0)]).unwrap();
        let slow = Trajectory::retimed(base.clone(), vec![knots(2.0)]).unwrap();
        let reference = base.slowed(2.0);
        for k in 0..=40 {
            let t = t0 + (t1 - t0) * k as f64 / 40.0;
            let (a, b) = (same.state_at(t).unwrap(), base.state_at(t).unwrap());
            assert!((a.position - b.position).norm() < 1e-12);
            assert!((a.linear_acceleration - b.linear_acceleration).norm() < 1e-12);
            assert!((a.angular_acceleration - b.angular_acceleration).norm() < 1e-12);
            let t2 = t0 + 2.0 * (t - t0);
            let (c, d) = (slow.state_at(t2).unwrap(), reference.state_at(t2).unwrap());
            assert!((c.velocity - d.velocity).norm() < 1e-12);
            assert!((c.angular_velocity - d.angular_velocity).norm() < 1e-12);
            assert!((c.linear_acceleration - d.linear_acceleration).norm() < 1e-12);
        }
    }

    /// A timing table whose s does not follow constant s̈ is refused, naming the knot.
    #[test]
    fn a_timing_table_off_constant_acceleration_is_refused() {
        let a = Waypoint {
            t: 0.0,
            pose: Isometry3::identity(),
        };
        let b = Waypoint {
            t: 1.0,
            pose: Isometry3::translation(1.0, 0.0, 0.0),
        };
        let base = Trajectory::from_waypoints(vec![a, b], Timing::Quintic).unwrap();
        let knot = |t, s, sd| Knot { t, s, sd };
        // s̈ = 1 then −1: s(1) = ½, s(2) = 1.
        let good = vec![
            knot(0.0, 0.0, 0.0),
            knot(1.0, 0.5, 1.0),
            knot(2.0, 1.0, 0.0),
        ];
        assert!(Trajectory::retimed(base.clone(), vec![good]).is_ok());
        let bad = vec![
            knot(0.0, 0.0, 0.0),
            knot(1.0, 0.6, 1.0),
            knot(2.0, 1.0, 0.0),
        ];
        assert!(matches!(
            Trajectory::retimed(base, vec![bad]),
            Err(TrajectoryError::Knot { knot: 1, .. })
        ));
    }
}
