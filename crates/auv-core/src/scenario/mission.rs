//! `[mission]` and `[controller] kind = "line-of-sight"`: a path and the guidance that follows
//! it ([`crate::guidance`]), flown by [`GuidedClosedLoop`](crate::simulate_dynamic::GuidedClosedLoop)
//! on the actuated REMUS 100.

use nalgebra::{Vector2, Vector3, Vector6};
use serde::{Deserialize, Serialize};

use super::Scenario;
use super::build_remus100::Remus100Plant;
use super::error::ScenarioError;
use super::schema::InitialSpec;
use crate::Error;
use crate::guidance::{
    FollowerGains, Level, LineOfSight, LosLaw, Path, PathFollower, PathLimits, Seabed, Survey,
    Switching,
};

fn thirty() -> f64 {
    30.0
}

fn half() -> f64 {
    0.5
}

fn twenty_five() -> f64 {
    25.0
}

fn yes() -> bool {
    true
}

/// `[mission]`: the path to follow.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, tag = "kind", rename_all = "kebab-case")]
pub enum MissionSpec {
    /// Waypoints joined by fillets ([`Path::from_waypoints`]).
    Waypoints {
        /// `[north, east, down]` (m), two or more.
        waypoints: Vec<[f64; 3]>,
        /// Fillet radius (m, ≥ 0).
        turn_radius: f64,
        /// Largest dive or climb angle of a leg (degrees), default 30.
        #[serde(default = "thirty")]
        max_dive_angle_deg: f64,
    },
    /// A lawnmower survey ([`Survey`]).
    Survey {
        /// The start of the first line (north, east; m).
        origin: [f64; 2],
        /// The course of the first line (degrees from north towards east).
        course_deg: f64,
        /// The length of each line (m).
        length: f64,
        /// The width covered across the lines (m).
        width: f64,
        /// The distance between lines (m).
        spacing: f64,
        /// The depth (m); or give `altitude`.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        depth: Option<f64>,
        /// The altitude above the `[seabed]` (m); or give `depth`.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        altitude: Option<f64>,
        /// Whether the lines step to starboard (default true).
        #[serde(default = "yes")]
        starboard: bool,
        /// The radius of the U-turns' fillets (m).
        turn_radius: f64,
    },
    /// A helix, or a circle with `z_start = z_end` ([`Path::helix`]).
    Helix {
        /// Centre (north, east; m).
        center: [f64; 2],
        /// Radius (m).
        radius: f64,
        /// Depth at the start (m).
        z_start: f64,
        /// Depth at the end (m).
        z_end: f64,
        /// Number of turns.
        turns: f64,
        /// Polar angle of the start about the centre (degrees), default 0.
        #[serde(default)]
        start_angle_deg: f64,
        /// Whether it turns to starboard (default true).
        #[serde(default = "yes")]
        starboard: bool,
    },
}

/// `[seabed]`: a planar seabed ([`Seabed`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeabedSpec {
    /// The depth below the origin (m).
    pub depth: f64,
    /// How much deeper it gets per metre north and east (m/m), default `[0, 0]`: flat.
    #[serde(default)]
    pub gradient: [f64; 2],
}

/// The law of one plane of `[controller] kind = "line-of-sight"`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LawSpec {
    /// Lookahead-based LOS.
    Plain,
    /// Integral LOS (`gain` = σ).
    #[default]
    Integral,
    /// Adaptive LOS (`gain` = γ).
    Adaptive,
}

/// `[controller] kind = "line-of-sight"`: the follower of the `[mission]` path.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GuidanceSpec {
    /// The surge speed (m/s).
    pub speed: f64,
    /// The horizontal law (default `integral`).
    #[serde(default)]
    pub law: LawSpec,
    /// The horizontal lookahead distance (m).
    pub lookahead: f64,
    /// The horizontal law's gain (σ or γ; not for `plain`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gain: Option<f64>,
    /// The vertical law (default `integral`).
    #[serde(default)]
    pub vertical_law: LawSpec,
    /// The vertical lookahead distance (m).
    pub vertical_lookahead: f64,
    /// The vertical law's gain.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertical_gain: Option<f64>,
    /// The largest pitch command (degrees, default 25).
    #[serde(default = "twenty_five")]
    pub max_pitch_deg: f64,
    /// `k_ψ` (1/s, default 0.5).
    #[serde(default = "half")]
    pub heading_gain: f64,
    /// `k_θ` (1/s, default 0.5).
    #[serde(default = "half")]
    pub pitch_gain: f64,
    /// `k_s` of the virtual target (1/s, default 0.5).
    #[serde(default = "half")]
    pub progress_gain: f64,
    /// Switch legs when the vehicle comes within this distance (m) of a leg's end, or its
    /// target passes that end ([`Switching::AcceptanceRadius`]); without it, the target passes
    /// the joints continuously ([`Switching::AlongTrack`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub acceptance_radius: Option<f64>,
}

impl Scenario {
    /// The `[seabed]`, if given.
    pub(super) fn build_seabed(&self) -> Result<Option<Seabed>, ScenarioError> {
        let Some(b) = self.spec.seabed else {
            return Ok(None);
        };
        Seabed::new(b.depth, Vector2::from(b.gradient))
            .map(Some)
            .map_err(|e| match e {
                Error::InvalidParameter {
                    name,
                    value,
                    reason,
                } => self.key_error(&format!("seabed.{name}"), format!("{value}: {reason}")),
                e => self.core_error("seabed", e),
            })
    }

    /// The [`Survey`] of a `[mission] kind = "survey"` (None for the other kinds).
    fn survey_of(&self, m: &MissionSpec) -> Result<Option<Survey>, ScenarioError> {
        let MissionSpec::Survey {
            origin,
            course_deg,
            length,
            width,
            spacing,
            depth,
            altitude,
            starboard,
            ..
        } = *m
        else {
            return Ok(None);
        };
        let level = match (depth, altitude) {
            (Some(d), None) => Level::Depth(d),
            (None, Some(altitude)) => {
                let Some(seabed) = self.build_seabed()? else {
                    return Err(self.key_error(
                        "mission.altitude",
                        "a survey at an altitude needs a [seabed] table (depth, gradient)",
                    ));
                };
                Level::Altitude { altitude, seabed }
            }
            _ => {
                return Err(self.key_error(
                    "mission",
                    "a survey is flown at a depth or at an altitude: give one of `depth` and \
                     `altitude`",
                ));
            }
        };
        Ok(Some(Survey {
            origin: Vector2::from(origin),
            course: course_deg.to_radians(),
            length,
            width,
            spacing,
            level,
            starboard,
        }))
    }
}

impl Scenario {
    /// The path of `[mission]`.
    pub(super) fn build_mission(&self, m: &MissionSpec) -> Result<Path, ScenarioError> {
        let err = |e: Error| match e {
            Error::InvalidParameter {
                name: "waypoints",
                value,
                reason,
            } => self.key_error(
                "mission.waypoints",
                format!("waypoint {value} (counting from 0): {reason}"),
            ),
            Error::InvalidParameter {
                name: name @ ("altitude" | "depth"),
                value,
                reason,
            } => self.key_error(&format!("mission.{name}"), format!("{value}: {reason}")),
            Error::InvalidParameter {
                name: name @ ("max_dive_angle" | "start_angle" | "course"),
                value,
                reason,
            } => self.key_error(
                &format!("mission.{name}_deg"),
                format!("{} is invalid: {reason}", value.to_degrees()),
            ),
            e => self.core_error("mission", e),
        };
        match *m {
            MissionSpec::Waypoints {
                ref waypoints,
                turn_radius,
                max_dive_angle_deg,
            } => {
                let limits =
                    PathLimits::new(turn_radius, max_dive_angle_deg.to_radians()).map_err(err)?;
                let points: Vec<_> = waypoints.iter().map(|&p| Vector3::from(p)).collect();
                Path::from_waypoints(&points, &limits).map_err(err)
            }
            MissionSpec::Survey { turn_radius, .. } => {
                let survey = self
                    .survey_of(m)?
                    .ok_or_else(|| self.key_error("mission", "not a survey"))?;
                let limits =
                    PathLimits::new(turn_radius, std::f64::consts::FRAC_PI_2).map_err(err)?;
                survey.path(&limits).map_err(|e| match e {
                    // The corners of a survey are its U-turns.
                    Error::InvalidParameter {
                        name: "waypoints", ..
                    } => self.key_error(
                        "mission.turn_radius",
                        format!(
                            "{turn_radius} is too large: the U-turns need spacing and length of \
                             at least 2 turn_radius"
                        ),
                    ),
                    e => err(e),
                })
            }
            MissionSpec::Helix {
                center,
                radius,
                z_start,
                z_end,
                turns,
                start_angle_deg,
                starboard,
            } => Path::helix(
                Vector2::from(center),
                radius,
                z_start,
                z_end,
                turns,
                start_angle_deg.to_radians(),
                starboard,
            )
            .map_err(err),
        }
    }

    /// The follower of `path` with the laws and gains of `g`.
    pub(super) fn build_follower(
        &self,
        g: &GuidanceSpec,
        path: Path,
    ) -> Result<PathFollower, ScenarioError> {
        let law = |spec: LawSpec, gain: Option<f64>, key: &str| -> Result<LosLaw, ScenarioError> {
            let need = || {
                gain.ok_or_else(|| {
                    self.key_error(
                        &format!("controller.{key}"),
                        "the integral and adaptive laws need their gain (σ or γ)",
                    )
                })
            };
            Ok(match spec {
                LawSpec::Plain => LosLaw::Plain,
                LawSpec::Integral => LosLaw::Integral { sigma: need()? },
                LawSpec::Adaptive => LosLaw::Adaptive { gamma: need()? },
            })
        };
        let los = |lookahead: f64, law: LosLaw, key: &str, gain_key: &str| {
            LineOfSight::new(lookahead, law).map_err(|e| match e {
                Error::InvalidParameter {
                    name: "lookahead",
                    value,
                    reason,
                } => self.key_error(
                    &format!("controller.{key}"),
                    format!("{value} is invalid: {reason}"),
                ),
                Error::InvalidParameter { value, reason, .. } => self.key_error(
                    &format!("controller.{gain_key}"),
                    format!("{value} is invalid: {reason}"),
                ),
                e => self.core_error("controller", e),
            })
        };
        let horizontal = los(
            g.lookahead,
            law(g.law, g.gain, "gain")?,
            "lookahead",
            "gain",
        )?;
        let vertical = los(
            g.vertical_lookahead,
            law(g.vertical_law, g.vertical_gain, "vertical_gain")?,
            "vertical_lookahead",
            "vertical_gain",
        )?;
        let gains = FollowerGains {
            heading: g.heading_gain,
            pitch: g.pitch_gain,
            progress: g.progress_gain,
        };
        PathFollower::new(
            path,
            horizontal,
            vertical,
            g.speed,
            g.max_pitch_deg.to_radians(),
            gains,
        )
        .and_then(|f| {
            f.with_switching(
                g.acceptance_radius
                    .map_or(Switching::AlongTrack, Switching::AcceptanceRadius),
            )
        })
        .map_err(|e| match e {
            Error::InvalidParameter {
                name,
                value,
                reason,
            } => {
                let key = match name {
                    "heading" | "pitch" | "progress" => format!("controller.{name}_gain"),
                    "max_pitch" => "controller.max_pitch_deg".to_owned(),
                    other => format!("controller.{other}"),
                };
                let value = if name == "max_pitch" {
                    value.to_degrees()
                } else {
                    value
                };
                self.key_error(&key, format!("{value} is invalid: {reason}"))
            }
            e => self.core_error("controller", e),
        })
    }
}

impl Scenario {
    /// The rules of a line-of-sight scenario: it follows `[mission]` (no `[reference]`) on the
    /// actuated REMUS 100, without `[disturbance]` or `[uncertainty]`; a `[mission]` needs the
    /// line-of-sight controller.
    pub(super) fn check_guidance(
        &self,
        guided: bool,
        remus100: Option<&Remus100Plant>,
    ) -> Result<(), ScenarioError> {
        let s = &self.spec;
        if !guided {
            if s.seabed.is_some() {
                return Err(self.key_error(
                    "seabed",
                    "a [seabed] is used by line-of-sight missions ([controller] kind = \
                     \"line-of-sight\")",
                ));
            }
            if s.mission.is_some() {
                return Err(self.key_error(
                    "mission",
                    "a [mission] is followed by [controller] kind = \"line-of-sight\"; the \
                     chapter-4 trackers fly a path as [reference] kind = \"waypoints\"",
                ));
            }
            return Ok(());
        }
        if s.reference.is_some() {
            return Err(self.key_error(
                "reference",
                "a line-of-sight controller follows the [mission] path: remove [reference]",
            ));
        }
        if !matches!(remus100, Some(Remus100Plant::Actuated { .. })) {
            return Err(self.key_error(
                "model",
                "line-of-sight guidance flies the REMUS 100 on its propeller and fins: \
                 [model] kind = \"remus100\" with a [model.actuators] table",
            ));
        }
        if s.disturbance.is_some() {
            return Err(self.key_error(
                "disturbance",
                "not available with line-of-sight guidance (use the model's current)",
            ));
        }
        if s.uncertainty.is_some() {
            return Err(self.key_error("uncertainty", "not available with line-of-sight guidance"));
        }
        Ok(())
    }

    /// The initial pose of a line-of-sight run: `[initial] q` (any heading: no chained form).
    pub(super) fn build_guided_initial(
        &self,
        i: &InitialSpec,
    ) -> Result<Vector6<f64>, ScenarioError> {
        match (i.q, i.chained, i.power) {
            (Some(q), None, None) => {
                if let Some(k) = q.iter().position(|v| !v.is_finite()) {
                    return Err(self.key_error(
                        "initial.q",
                        format!("component {k} is {}: must be finite", q[k]),
                    ));
                }
                Ok(Vector6::from(q))
            }
            _ => Err(self.key_error(
                "initial",
                "a line-of-sight run starts from a pose: give [initial] q only",
            )),
        }
    }
}

impl Scenario {
    /// The `[mission]` path, if the scenario has one.
    #[must_use]
    pub fn mission_path(&self) -> Option<Path> {
        self.spec
            .mission
            .as_ref()
            .and_then(|m| self.build_mission(m).ok())
    }

    /// The `[mission]`'s waypoints: those given, or a survey's line ends (none for a helix).
    #[must_use]
    pub fn mission_waypoints(&self) -> Vec<Vector3<f64>> {
        match &self.spec.mission {
            Some(MissionSpec::Waypoints { waypoints, .. }) => {
                waypoints.iter().map(|&p| Vector3::from(p)).collect()
            }
            Some(m @ MissionSpec::Survey { .. }) => self
                .survey_of(m)
                .ok()
                .flatten()
                .and_then(|survey| survey.waypoints().ok())
                .unwrap_or_default(),
            _ => Vec::new(),
        }
    }
}
