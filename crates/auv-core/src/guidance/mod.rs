//! Guidance: paths through waypoints, circles, helices and surveys, and the line-of-sight laws
//! that follow them.
//!
//! * [`path`]: [`Segment`] (straight legs, helical arcs) and [`Path`], parametrized by arc
//!   length, with the along-, cross- and vertical-track errors ([`PathErrors`]) and the
//!   closest point;
//! * [`waypoints`](mod@waypoints): [`Path::from_waypoints`] (legs joined by fillets of the turn
//!   radius, checked against [`PathLimits`]), [`Path::circle`], [`Path::helix`];
//! * [`survey`]: the lawnmower [`Survey`], at a depth or an altitude ([`Level`]);
//! * [`seabed`]: a planar [`Seabed`], for altitudes;
//! * [`los`]: the LOS, integral LOS and adaptive LOS laws ([`LineOfSight`], [`LosLaw`]);
//! * [`follow`]: a path followed by those laws with a virtual target, as the body-velocity
//!   command of an inner loop ([`PathFollower`]);
//! * [`timing`]: a path flown in time within turn-rate and acceleration limits
//!   ([`PathReference`], [`SpeedLimits`]), the flat-output reference of the book's trackers.
//!
//! The conventions are Fossen's (*Handbook of Marine Craft Hydrodynamics and Motion Control*,
//! 2nd ed., 2021, ch. 12) in North–East–Down: courses from north towards east, cross-track
//! error positive to starboard.

pub mod follow;
pub mod los;
pub mod path;
pub mod seabed;
pub mod survey;
pub mod timing;
pub mod waypoints;

pub use follow::{FollowerCommand, FollowerGains, PathFollower, Switching};
pub use los::{LineOfSight, LosLaw};
pub use path::{Path, PathErrors, Segment};
pub use seabed::Seabed;
pub(crate) use seabed::grounded;
pub use survey::{Level, Survey};
pub use timing::{PathReference, SpeedLimits};
pub use waypoints::PathLimits;
