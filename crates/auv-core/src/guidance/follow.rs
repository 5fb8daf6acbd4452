//! Path following: the LOS laws in the horizontal and vertical planes, a virtual target on the
//! path, and the body-velocity command `v_c = [u, p, q, r]` an inner velocity loop tracks.
//!
//! The follower's state is `(s, ξ_h, ξ_v)`: the arc length of a virtual target on the path and
//! the horizontal and vertical laws' states (the integral `e_i`, or the estimate `β̂`; unused
//! by plain LOS). At a pose `q = [x, y, z, φ, θ, ψ]` moving over the ground at `ṗ`:
//!
//! 1. the track errors `(e_x, e_y, e_z)` relative to the target at `s` ([`Path::errors`]);
//! 2. the target moves with the vehicle's speed along the path and closes the along-track gap,
//!    `ṡ = t̂·ṗ + k_s e_x` (a virtual target: Lapierre & Soetanto, *Automatica* 2007, and
//!    Breivik & Fossen, 2004), so `s` never has to be searched for and a survey's legs, which
//!    pass close to one another, are taken in turn;
//! 3. the desired heading `ψ_d` from the horizontal law on `e_y` with the path's course `χ_p(s)`,
//!    and the desired pitch `θ_d` from the vertical law on `−e_z` with the flight-path angle
//!    `γ_p(s)`, limited to `±θ_max`;
//! 4. the Euler-angle rates `ψ̇_d = χ̇_p + k_ψ (ψ_d − ψ)` (with the path's course rate
//!    `χ̇_p = κ_h ṡ cos γ_p` as feedforward), `θ̇_d = k_θ (θ_d − θ)` and `φ̇_d = 0`, turned into
//!    body rates by the inverse of the Euler-rate map (eq. 3.5):
//!
//! ```text
//! p = φ̇ − sin θ ψ̇,   q = cos φ θ̇ + sin φ cos θ ψ̇,   r = −sin φ θ̇ + cos φ cos θ ψ̇,
//! ```
//!
//! with the surge command `u = U`, the cruise speed.
//!
//! The heading is commanded, not the course: in a current the vehicle crabs, which plain LOS
//! leaves as a cross-track offset and the integral and adaptive laws remove
//! ([`los`](super::los)).
//!
//! # Switching legs
//!
//! [`Switching::AlongTrack`] (the default) lets the target run along the whole path: it passes
//! from a leg to the next at their joint, so the switch is continuous. With
//! [`Switching::AcceptanceRadius`] the target is held on the *active leg*, continued beyond its
//! end along its end tangent ([`command_on_leg`](PathFollower::command_on_leg)), and the leg
//! advances when the vehicle enters the sphere of acceptance about the leg's end,
//! `‖p − p_{k+1}‖ ≤ R` (Fossen 2021, ch. 12: the circle of acceptance, in 3-D), or when the
//! target passes the leg's end, so that a vehicle that misses the sphere still goes on. The
//! switch is a discrete event of the closed loop
//! ([`GuidedClosedLoop`](crate::simulate_dynamic::GuidedClosedLoop)), after which the target is
//! placed at the point of the next leg nearest to the vehicle ([`leg_start_state`](PathFollower::leg_start_state)).

use nalgebra::{Vector3, Vector4, Vector6};

use super::los::LineOfSight;
use super::path::{Path, PathErrors};
use crate::geometry::so2::wrap_angle;
use crate::{Error, Result};

/// The follower's gains (1/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FollowerGains {
    /// `k_ψ`, of the heading error.
    pub heading: f64,
    /// `k_θ`, of the pitch error.
    pub pitch: f64,
    /// `k_s`, of the virtual target's along-track gap.
    pub progress: f64,
}

/// How the follower passes from one leg of the path to the next (see the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Switching {
    /// The virtual target runs along the whole path and passes the joints continuously.
    #[default]
    AlongTrack,
    /// The target stays on the active leg until the vehicle comes within this distance (m) of
    /// the leg's end, or the target passes that end.
    AcceptanceRadius(f64),
}

/// What the follower commands at one state, and why.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FollowerCommand {
    /// The body-velocity command `[u, p, q, r]`.
    pub v_c: Vector4<f64>,
    /// The rate of the follower's state `(ṡ, ξ̇_h, ξ̇_v)`.
    pub state_rate: Vector3<f64>,
    /// The track errors relative to the virtual target.
    pub errors: PathErrors,
    /// The desired heading `ψ_d` (rad, wrapped).
    pub heading: f64,
    /// The desired pitch `θ_d` (rad).
    pub pitch: f64,
    /// The index of the path's segment that holds the target (the active leg).
    pub segment: usize,
}

/// A path with the laws that follow it (see the [module docs](self)).
#[derive(Debug, Clone, PartialEq)]
pub struct PathFollower {
    path: Path,
    horizontal: LineOfSight,
    vertical: LineOfSight,
    speed: f64,
    max_pitch: f64,
    gains: FollowerGains,
    switching: Switching,
    /// One single-segment path per leg, for [`Switching::AcceptanceRadius`] (empty otherwise).
    legs: Vec<Path>,
}

impl PathFollower {
    /// Follows `path` at the surge speed `speed` (m/s) with the `horizontal` and `vertical`
    /// laws, the pitch command limited to `±max_pitch` (rad).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `speed`, `max_pitch` (in `(0, π/2)`), or the gains
    /// `heading`, `pitch`, `progress` (positive and finite).
    pub fn new(
        path: Path,
        horizontal: LineOfSight,
        vertical: LineOfSight,
        speed: f64,
        max_pitch: f64,
        gains: FollowerGains,
    ) -> Result<Self> {
        for (name, v) in [
            ("speed", speed),
            ("heading", gains.heading),
            ("pitch", gains.pitch),
            ("progress", gains.progress),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::InvalidParameter {
                    name,
                    value: v,
                    reason: "must be positive and finite",
                });
            }
        }
        if !(max_pitch > 0.0 && max_pitch < std::f64::consts::FRAC_PI_2) {
            return Err(Error::InvalidParameter {
                name: "max_pitch",
                value: max_pitch,
                reason: "must lie in (0, π/2) (rad)",
            });
        }
        Ok(Self {
            path,
            horizontal,
            vertical,
            speed,
            max_pitch,
            gains,
            switching: Switching::AlongTrack,
            legs: Vec::new(),
        })
    }

    /// The follower with the leg-switching rule `switching`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `acceptance_radius` (positive and finite).
    pub fn with_switching(mut self, switching: Switching) -> Result<Self> {
        self.legs.clear();
        if let Switching::AcceptanceRadius(r) = switching {
            if !(r.is_finite() && r > 0.0) {
                return Err(Error::InvalidParameter {
                    name: "acceptance_radius",
                    value: r,
                    reason: "must be positive and finite",
                });
            }
            self.legs = self
                .path
                .segments()
                .iter()
                .map(|seg| Path::new(vec![*seg]))
                .collect::<Result<_>>()?;
        }
        self.switching = switching;
        Ok(self)
    }

    /// The leg-switching rule.
    #[must_use]
    pub const fn switching(&self) -> Switching {
        self.switching
    }

    /// The path.
    #[must_use]
    pub const fn path(&self) -> &Path {
        &self.path
    }

    /// The cruise speed `U`.
    #[must_use]
    pub const fn speed(&self) -> f64 {
        self.speed
    }

    /// The follower's state at the start: the target at the point of the path nearest to the
    /// position, the laws' states at zero.
    #[must_use]
    pub fn initial_state(&self, q: &Vector6<f64>) -> Vector3<f64> {
        Vector3::new(self.path.closest(&q.xyz()), 0.0, 0.0)
    }

    /// The follower's state on entering leg `leg` at the pose `q`: the target at the point of
    /// the leg nearest to the position (as an arc length of the whole path), the laws' states
    /// `law_states` kept.
    #[must_use]
    pub fn leg_start_state(
        &self,
        leg: usize,
        q: &Vector6<f64>,
        law_states: (f64, f64),
    ) -> Vector3<f64> {
        let leg = leg.min(self.path.segments().len() - 1);
        let s = self.path.segment_start(leg) + self.path.segments()[leg].closest(&q.xyz());
        Vector3::new(s, law_states.0, law_states.1)
    }

    /// The command at the pose `q`, moving over the ground at `p_dot`, with the follower's
    /// state `state = (s, ξ_h, ξ_v)`, the target on the whole path ([`Switching::AlongTrack`]).
    #[must_use]
    pub fn command(
        &self,
        q: &Vector6<f64>,
        p_dot: &Vector3<f64>,
        state: &Vector3<f64>,
    ) -> FollowerCommand {
        let segment = self.path.segment_at(state[0]);
        self.command_along(&self.path, 0.0, segment, q, p_dot, state)
    }

    /// The command with the target held on leg `leg` (the path's segment of that index, last
    /// one if beyond), continued beyond its ends along its end tangents
    /// ([`Switching::AcceptanceRadius`]); `state[0]` is still an arc length of the whole path.
    /// Without that switching rule, the same as [`command`](Self::command).
    #[must_use]
    pub fn command_on_leg(
        &self,
        leg: usize,
        q: &Vector6<f64>,
        p_dot: &Vector3<f64>,
        state: &Vector3<f64>,
    ) -> FollowerCommand {
        if self.legs.is_empty() {
            return self.command(q, p_dot, state);
        }
        let leg = leg.min(self.legs.len() - 1);
        let offset = self.path.segment_start(leg);
        self.command_along(&self.legs[leg], offset, leg, q, p_dot, state)
    }

    /// The command on `path`, whose arc length 0 is the follower's `offset`.
    fn command_along(
        &self,
        path: &Path,
        offset: f64,
        segment: usize,
        q: &Vector6<f64>,
        p_dot: &Vector3<f64>,
        state: &Vector3<f64>,
    ) -> FollowerCommand {
        let s = state[0] - offset;
        let errors = path.errors(s, &q.xyz());
        let tangent = path.tangent(s);
        let s_dot = tangent.dot(p_dot) + self.gains.progress * errors.along;
        let course = path.course(s);
        let gamma = path.flight_path_angle(s);
        let (heading, h_rate) = self.horizontal.command(course, errors.cross, state[1]);
        let (pitch, v_rate) = self.vertical.command(gamma, -errors.vertical, state[2]);
        let pitch = pitch.clamp(-self.max_pitch, self.max_pitch);
        let (phi, theta, psi) = (q[3], q[4], q[5]);
        let course_rate = path.horizontal_curvature(s) * s_dot * gamma.cos();
        let psi_dot = self
            .gains
            .heading
            .mul_add(wrap_angle(heading - psi), course_rate);
        let theta_dot = self.gains.pitch * (pitch - theta);
        let (sp, cp) = phi.sin_cos();
        let (st, ct) = theta.sin_cos();
        let v_c = Vector4::new(
            self.speed,
            -st * psi_dot,
            cp * theta_dot + sp * ct * psi_dot,
            -sp * theta_dot + cp * ct * psi_dot,
        );
        FollowerCommand {
            v_c,
            state_rate: Vector3::new(s_dot, h_rate, v_rate),
            errors,
            heading: wrap_angle(heading),
            pitch,
            segment,
        }
    }
}
