//! The terminal singularity events of the closed loops (kinematic and 6-DOF): the attitude
//! reaching `cos ψ cos θ = 0` or a rotation by π, the controller's own singular set, the
//! reference stopping.

use std::marker::PhantomData;

use nalgebra::{Const, SVector};

use crate::controllers::Controller;
use crate::error::{SingularityError, SingularityKind};
use crate::integrate::{Direction, Event};
use crate::reference::FlatTrajectory;
use crate::transforms::chained_form::rotation_by_pi_indicator;
use crate::trig::cos;

/// The terminal singularity events of a closed loop (the kinematic [`ClosedLoop`](super::ClosedLoop)
/// and the 6-DOF [`DynamicClosedLoop`](crate::simulate_dynamic::DynamicClosedLoop)): the state
/// holds the attitude `(φ, θ, ψ)` at entries 3–5 and the compensator ζ at `zeta_at..`.
pub(crate) struct TerminalEvents<'a, C, const NC: usize> {
    reference: Option<&'a dyn FlatTrajectory>,
    zeta_at: usize,
    controller: PhantomData<fn() -> C>,
}

impl<'a, C: Controller<NC>, const NC: usize> TerminalEvents<'a, C, NC> {
    /// The events of a loop of controller `C` tracking `reference`, its compensator at
    /// entries `zeta_at..` of the state.
    pub(crate) fn new(reference: Option<&'a dyn FlatTrajectory>, zeta_at: usize) -> Self {
        Self {
            reference,
            zeta_at,
            controller: PhantomData,
        }
    }

    fn zeta<const N: usize>(&self, s: &SVector<f64, N>) -> SVector<f64, NC> {
        SVector::from_fn(|i, _| s[self.zeta_at + i])
    }

    /// Kind of each event (`None`: the attitude event, classified when it fires).
    fn kinds(&self) -> Vec<Option<SingularityKind>> {
        let mut kinds = vec![None, Some(SingularityKind::RotationByPi)];
        if let Some(set) = C::SINGULAR_SET {
            kinds.push(Some(set.kind));
        }
        if self.reference.is_some() {
            kinds.push(Some(SingularityKind::StoppedReference));
        }
        kinds
    }

    /// The terminal events, in the order of [`kinds`](Self::kinds). Indicators that may change
    /// sign (ζ₁, u_d1) are oriented by their sign at the start, so a step that jumps across
    /// zero is still detected.
    ///
    /// The two attitude events skip their trigonometry where the attitude is certainly far
    /// from their singular set, and return `margin` there, a lower bound of their value: only
    /// the sign of an event at the end of a step is used to detect a crossing, and its time is
    /// the zero of the function, where the function is evaluated in full (see
    /// [`attitude_screens`]).
    pub(crate) fn events<const N: usize>(
        &self,
        t0: f64,
        s0: &SVector<f64, N>,
        margin: f64,
    ) -> Vec<Event<'_, Const<N>>> {
        let (attitude_far, by_pi_far) = attitude_screens(margin);
        let attitude = Event::new(move |_t, s: &SVector<f64, N>| {
            if s[4].abs() + s[5].abs() < attitude_far {
                margin
            } else {
                cos(s[4]) * cos(s[5]) - margin
            }
        });
        let by_pi = Event::new(move |_t, s: &SVector<f64, N>| {
            if s[3].abs() + s[4].abs() + s[5].abs() < by_pi_far {
                margin
            } else {
                quaternion_w2(s) - margin
            }
        });
        let mut events = vec![attitude, by_pi];
        if let Some(set) = C::SINGULAR_SET {
            let sign = (set.indicator)(&self.zeta(s0)).signum();
            events.push(Event::new(move |_t, s: &SVector<f64, N>| {
                sign * (set.indicator)(&self.zeta(s)) - margin
            }));
        }
        if let Some(r) = self.reference {
            let sign = r.forward_speed(t0).map_or(1.0, f64::signum);
            events.push(Event::new(move |t, _s: &SVector<f64, N>| {
                r.forward_speed(t).map_or(f64::NAN, |u| sign * u - margin)
            }));
        }
        events
            .into_iter()
            .map(|e| e.terminal().direction(Direction::Decreasing))
            .collect()
    }

    /// The singularity of the event that ended a run at `(t, s)`: the first with a time in
    /// `t_events` (one list per event, in the order of [`events`](Self::events)).
    pub(crate) fn fired<const N: usize>(
        &self,
        t_events: &[Vec<f64>],
        t: f64,
        s: &SVector<f64, N>,
    ) -> SingularityError {
        let fired = t_events.iter().position(|ts| !ts.is_empty()).unwrap_or(0);
        let kind = self.kinds()[fired].unwrap_or_else(|| classify_attitude(s));
        let (quantity, value) = self.indicator(kind, t, s);
        SingularityError::new(kind, quantity, value, s.as_slice()).at_time(t)
    }

    /// The quantity that reached the margin for an event of `kind`, and its value.
    fn indicator<const N: usize>(
        &self,
        kind: SingularityKind,
        t: f64,
        s: &SVector<f64, N>,
    ) -> (&'static str, f64) {
        match kind {
            SingularityKind::PitchGimbalLock => ("cos θ", s[4].cos()),
            SingularityKind::CosPsiCosThetaZero => ("cos ψ cos θ", s[4].cos() * s[5].cos()),
            SingularityKind::RotationByPi => ("(1 + tr R)/4", quaternion_w2(s)),
            SingularityKind::StoppedReference => (
                "u_d1 = ẋ_d",
                self.reference
                    .and_then(|r| r.forward_speed(t).ok())
                    .unwrap_or(f64::NAN),
            ),
            SingularityKind::Zeta1Zero | SingularityKind::SteeringJammed => {
                let indicator =
                    C::SINGULAR_SET.map_or(f64::NAN, |set| (set.indicator)(&self.zeta(s)));
                ("ζ₁", indicator)
            }
        }
    }
}

/// The bounds below which the attitude events are certainly at least `margin` above zero:
/// `(b₁, b₂)` with
///
/// * `|θ| + |ψ| < b₁ ⇒ cos θ cos ψ ≥ 2·margin`: `cos θ cos ψ = ½(cos(θ − ψ) + cos(θ + ψ))`
///   and both `|θ ± ψ| ≤ |θ| + |ψ|`, so for `|θ| + |ψ| ≤ π` the product is at least
///   `cos(|θ| + |ψ|)`;
/// * `|φ| + |θ| + |ψ| < b₂ ⇒ q₀² ≥ 2·margin`: the angle `α ∈ [0, π]` of `R = R_z(ψ) R_y(θ)
///   R_x(φ)` is its geodesic distance from `I`, which the triangle inequality of the
///   bi-invariant metric bounds by `|ψ| + |θ| + |φ|`, and `q₀² = cos²(α/2)`.
///
/// `2·margin + 10⁻⁹` rather than `margin` leaves room for the rounding of the sums and of the
/// indicators themselves (a few 10⁻¹⁶), whatever the margin.
fn attitude_screens(margin: f64) -> (f64, f64) {
    let level = 2.0 * margin + 1e-9;
    (level.acos(), 2.0 * level.sqrt().acos())
}

/// `(1 + tr R)/4` of the attitude in `s[3..6]`.
fn quaternion_w2<const N: usize>(s: &SVector<f64, N>) -> f64 {
    rotation_by_pi_indicator(&s.fixed_rows::<6>(0).into_owned())
}

/// Which factor of `cos ψ cos θ` vanished.
fn classify_attitude<const N: usize>(s: &SVector<f64, N>) -> SingularityKind {
    if s[4].cos().abs() <= s[5].cos().abs() {
        SingularityKind::PitchGimbalLock
    } else {
        SingularityKind::CosPsiCosThetaZero
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Below the bounds of `attitude_screens` both attitude indicators are at least twice the
    /// margin (so the events' value there, `margin`, is a lower bound of their true value and
    /// has its sign), for margins over the whole allowed range and states right up to the
    /// bounds, the sum split between the angles in every way and with either sign.
    #[test]
    fn attitude_screens_keep_the_indicators_above_twice_the_margin() {
        use std::f64::consts::{FRAC_PI_2, PI};
        let f = |i: u32, k: u32| (f64::from(i * 7919 + k * 104_729) * 0.618_033_988_75).fract();
        let sign = |x: f64| if x < 0.5 { -1.0 } else { 1.0 };
        for margin in [1e-300, 1e-12, 1e-6, 1e-3, 0.1, 0.3, 0.45, 0.499_999] {
            let (b1, b2) = attitude_screens(margin);
            assert!(
                b1 > 0.0 && b1 < FRAC_PI_2 && b2 > 0.0 && b2 < PI,
                "{margin}: {b1}, {b2}"
            );
            let mut closest = f64::INFINITY;
            for i in 0..20_000_u32 {
                // The sum of the absolute angles in (1 − 10⁻⁶, 1) of the bound for most states.
                let reach = 1.0 - 1e-6 * f(i, 1).powi(4) - 0.5 * f64::from(u8::from(i % 8 == 0));
                // One angle zero in one state of sixteen: the attitude bound is sharp there.
                let w1 = if i % 16 == 1 { 0.0 } else { f(i, 2) };
                let w2 = f(i, 3);
                let (a, b) = (w1, 1.0 - w1);
                let (theta, psi) = (
                    sign(f(i, 4)) * a * b1 * reach,
                    sign(f(i, 5)) * b * b1 * reach,
                );
                let attitude = cos(theta) * cos(psi);
                assert!(attitude >= 2.0 * margin, "{margin}: θ = {theta}, ψ = {psi}");
                let (c1, c2) = (w1 * w2, (1.0 - w1) * w2);
                let q = SVector::<f64, 6>::new(
                    0.0,
                    0.0,
                    0.0,
                    sign(f(i, 6)) * c1 * b2 * reach,
                    sign(f(i, 7)) * c2 * b2 * reach,
                    sign(f(i, 8)) * (1.0 - c1 - c2) * b2 * reach,
                );
                let by_pi = quaternion_w2(&q);
                assert!(by_pi >= 2.0 * margin, "{margin}: q = {q:?}");
                closest = closest.min(attitude / margin).min(by_pi / margin);
            }
            // The bounds are not loose for the attitude event: some state comes near 2·margin.
            assert!(
                closest < 2.0 + 1e-9 / margin + 1e-3,
                "{margin}: closest {closest}"
            );
        }
    }
}
