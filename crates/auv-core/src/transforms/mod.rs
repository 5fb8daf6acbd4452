//! Coordinate and input transformations of the AUV kinematic model: chained form (§3.3) and
//! power form (§4.5.2).
