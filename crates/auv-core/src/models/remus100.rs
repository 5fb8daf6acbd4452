//! REMUS 100 parameters after Prestero (2001), from the project's data file
//! `crates/auv-core/data/remus100.toml` (every value with its source; read its header).

use nalgebra::{Matrix3, Matrix6, Vector3};
use serde::Deserialize;

use super::marine_craft::{MarineCraftParams, TorpedoHydrodynamics};
use crate::{Error, Result};

/// The data file, with its source notes.
pub const REMUS100_TOML: &str = include_str!("../../data/remus100.toml");

/// Which of Prestero's coefficient sets to use (never mix them).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Remus100Set {
    /// Tables 4.2/4.3 as derived in Prestero's chapter 4 (strip theory and semi-empirical
    /// formulas), before any correction.
    Derived,
    /// The Appendix B/C values: Tables 4.2/4.3 with the Table 8.2 correction factors (roll
    /// damping and added inertia, sway, pitch and yaw damping) of the simulator that Prestero
    /// verified against field data. The default: it is the set whose motions were checked
    /// against the real vehicle. (Its Zww and Mqq factors are inconsistent with Table 8.2, as the
    /// data file notes; we use the tabulated values.)
    #[default]
    FieldAdjusted,
}

#[derive(Deserialize)]
struct File {
    vehicle: Vehicle,
    added_mass: AddedMass,
    damping: Damping,
    lift: Lift,
    coupled: Coupled,
    adjusted: Adjusted,
}

#[derive(Deserialize)]
#[allow(non_snake_case)]
struct Vehicle {
    weight_N: f64,
    buoyancy_N: f64,
    mass_kg: f64,
    r_cg_m: [f64; 3],
    r_cb_m: [f64; 3],
    Ixx_kg_m2: f64,
    Iyy_kg_m2: f64,
    Izz_kg_m2: f64,
}

#[derive(Deserialize)]
#[allow(non_snake_case)]
struct AddedMass {
    Xudot: f64,
    Yvdot: f64,
    Yrdot: f64,
    Zwdot: f64,
    Zqdot: f64,
    Kpdot: f64,
    Mwdot: f64,
    Mqdot: f64,
    Nvdot: f64,
    Nrdot: f64,
}

#[derive(Deserialize)]
#[allow(non_snake_case)]
struct Damping {
    Xuu: f64,
    Yvv: f64,
    Yrr: f64,
    Zww: f64,
    Zqq: f64,
    Kpp: f64,
    Mww: f64,
    Mqq: f64,
    Nvv: f64,
    Nrr: f64,
}

#[derive(Deserialize)]
#[allow(non_snake_case)]
struct Lift {
    Yuvl: f64,
    Zuwl: f64,
    Muwl: f64,
    Nuvl: f64,
    Yuvf: f64,
    Zuwf: f64,
    Muwf: f64,
    Nuvf: f64,
}

#[derive(Deserialize)]
#[allow(non_snake_case)]
struct Coupled {
    Yurf: f64,
    Zuqf: f64,
    Muqf: f64,
    Nurf: f64,
}

#[derive(Deserialize)]
#[allow(non_snake_case)]
struct Adjusted {
    Kpp: f64,
    Kpdot: f64,
    Yvv: f64,
    Zww: f64,
    Mqq: f64,
    Nrr: f64,
}

/// The REMUS 100 parameters (origin at the centre of buoyancy, x forward, z down) for a
/// Fossen-form [`MarineCraft`](super::MarineCraft).
///
/// The added-mass matrix is `M_A = −[X_u̇, Y_v̇, …]` with the symmetric cross-terms
/// `M_A[1,5] = −Y_ṙ`, `M_A[2,4] = −Z_q̇`. Because `C_A(ν_r)` is built from `M_A`, only the lift
/// parts (body `…l` and fin `…f`) of Prestero's combined coefficients (Yuv, Yur, …, Nur) go into
/// the damping; the added-mass cross-terms and the Munk moment come from `C_A` (the data file's
/// header explains why, and a test checks that `C_A` reproduces Prestero's Tables C.6–C.8).
///
/// # Errors
/// [`Error::InvalidParameter`] if the shipped data file cannot be read (a build defect).
pub fn remus100(set: Remus100Set) -> Result<MarineCraftParams> {
    let f: File = toml::from_str(REMUS100_TOML).map_err(|_| Error::InvalidParameter {
        name: "remus100.toml",
        value: f64::NAN,
        reason: "the shipped REMUS 100 data file does not parse",
    })?;
    let (v, a, d, l, c) = (&f.vehicle, &f.added_mass, &f.damping, &f.lift, &f.coupled);
    let adjusted = set == Remus100Set::FieldAdjusted;
    let pick = |derived: f64, field: f64| if adjusted { field } else { derived };
    let mut m_a = Matrix6::from_diagonal(&nalgebra::Vector6::new(
        -a.Xudot,
        -a.Yvdot,
        -a.Zwdot,
        -pick(a.Kpdot, f.adjusted.Kpdot),
        -a.Mqdot,
        -a.Nrdot,
    ));
    m_a[(1, 5)] = -a.Yrdot;
    m_a[(5, 1)] = -a.Nvdot;
    m_a[(2, 4)] = -a.Zqdot;
    m_a[(4, 2)] = -a.Mwdot;
    let hydrodynamics = TorpedoHydrodynamics {
        xuu: d.Xuu,
        yvv: pick(d.Yvv, f.adjusted.Yvv),
        yrr: d.Yrr,
        yuv: l.Yuvl + l.Yuvf,
        yur: c.Yurf,
        zww: pick(d.Zww, f.adjusted.Zww),
        zqq: d.Zqq,
        zuw: l.Zuwl + l.Zuwf,
        zuq: c.Zuqf,
        kpp: pick(d.Kpp, f.adjusted.Kpp),
        mww: d.Mww,
        mqq: pick(d.Mqq, f.adjusted.Mqq),
        muw: l.Muwl + l.Muwf,
        muq: c.Muqf,
        nvv: d.Nvv,
        nrr: pick(d.Nrr, f.adjusted.Nrr),
        nuv: l.Nuvl + l.Nuvf,
        nur: c.Nurf,
    };
    Ok(MarineCraftParams {
        mass: v.mass_kg,
        r_g: Vector3::from(v.r_cg_m),
        r_b: Vector3::from(v.r_cb_m),
        inertia: Matrix3::from_diagonal(&Vector3::new(v.Ixx_kg_m2, v.Iyy_kg_m2, v.Izz_kg_m2)),
        added_mass: m_a,
        weight: v.weight_N,
        buoyancy: v.buoyancy_N,
        hydrodynamics,
    })
}
