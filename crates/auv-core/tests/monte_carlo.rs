//! Monte Carlo studies: deterministic per seed whatever the thread count, failures in their
//! slot, metrics consistent with a plain run.

use auv_core::Error;
use auv_core::monte_carlo::{MonteCarlo, Perturbation, summarize};
use auv_core::scenario::Scenario;

fn study(runs: usize, seed: u64, threads: Option<usize>, spread: f64) -> MonteCarlo {
    MonteCarlo::new(
        runs,
        seed,
        Perturbation {
            initial_spread: [spread, spread, spread, 0.05, 0.05, 0.05],
            mass_spread: 0.2,
            reseed_disturbances: true,
            ..Perturbation::default()
        },
        threads,
    )
    .unwrap()
}

/// A short version of a built-in scenario.
fn short(name: &str, end: f64) -> Scenario {
    let mut spec = Scenario::builtin(name).unwrap().spec().clone();
    spec.time.end = end;
    Scenario::from_spec(spec).unwrap()
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let s = short("book-6.1-lyapunov-redesign", 20.0);
    let one = study(12, 3, Some(1), 0.1).run(&s).unwrap();
    let two = study(12, 3, Some(2), 0.1).run(&s).unwrap();
    let three = study(12, 3, Some(3), 0.1).run(&s).unwrap();
    assert_eq!(one, two);
    assert_eq!(one, three);
    assert!(one.iter().enumerate().all(|(i, m)| m.index == i));
    // Another seed gives other runs; the same seed the same perturbations.
    let other = study(12, 4, Some(2), 0.1).run(&s).unwrap();
    assert_ne!(one[0].q0, other[0].q0);
    assert_ne!(one[0].final_error, other[0].final_error);
}

#[test]
fn a_study_run_in_parts_is_the_whole_study() {
    let s = short("book-6.1-lyapunov-redesign", 20.0);
    let mc = study(10, 5, Some(2), 0.1);
    let whole = mc.run(&s).unwrap();
    let mut parts = mc.run_part(&s, 0..3, None, |_| {}).unwrap();
    parts.extend(mc.run_part(&s, 3..10, None, |_| {}).unwrap());
    assert_eq!(whole, parts);
    assert!(mc.run_part(&s, 3..3, None, |_| {}).unwrap().is_empty());
    let err = mc.run_part(&s, 8..11, None, |_| {}).unwrap_err();
    assert!(
        matches!(
            err,
            Error::InvalidParameter {
                name: "indices",
                ..
            }
        ),
        "{err:?}"
    );
}

#[test]
fn perturbations_stay_within_their_spread_and_reseed_the_noise() {
    let s = Scenario::builtin("book-6.2-robust-backstepping-matched").unwrap();
    let mc = study(50, 9, None, 0.3);
    let q0 = s.initial_configuration().unwrap();
    let mut seeds = std::collections::HashSet::new();
    for i in 0..50 {
        let spec = mc.perturbed_spec(&s, i).unwrap();
        let q = spec.initial.q.unwrap();
        for k in 0..6 {
            let spread = if k < 3 { 0.3 } else { 0.05 };
            assert!((q[k] - q0[k]).abs() <= spread, "run {i}, q[{k}]");
        }
        let auv_core::scenario::schema::ModelSpec::ReducedDynamics { mass } = spec.model else {
            panic!("model");
        };
        let base = match s.spec().model {
            auv_core::scenario::schema::ModelSpec::ReducedDynamics { mass } => mass,
            _ => unreachable!(),
        };
        for k in 0..4 {
            let ratio = mass[k][k] / base[k][k];
            assert!(
                (0.8..=1.2).contains(&ratio),
                "run {i}: M[{k}][{k}] × {ratio}"
            );
        }
        // Congruence keeps M symmetric positive definite: the scenario builds.
        Scenario::from_spec(spec).unwrap();
        let lyap = Scenario::builtin("book-6.1-lyapunov-redesign").unwrap();
        let spec = mc.perturbed_spec(&lyap, i).unwrap();
        seeds.insert(
            spec.uncertainty
                .unwrap()
                .input
                .unwrap()
                .random
                .unwrap()
                .seed,
        );
    }
    assert_eq!(seeds.len(), 50, "a new noise seed per run");
}

#[test]
fn a_failing_run_keeps_its_slot_and_the_others_complete() {
    // Starting near the rotation-by-π set with a large spread: some runs leave the domain of
    // the chained form (an invalid scenario or a singularity), the rest run to the end.
    let mut spec = Scenario::builtin("book-4.4-dynamic-feedback")
        .unwrap()
        .spec()
        .clone();
    spec.time.end = 2.0;
    spec.initial.chained = None;
    spec.initial.q = Some([0.0, 0.0, 1.0, 0.0, 0.0, 1.45]);
    let s = Scenario::from_spec(spec).unwrap();
    let mc = MonteCarlo::new(
        40,
        1,
        Perturbation {
            initial_spread: [0.0, 0.0, 0.0, 0.0, 0.0, 0.3],
            ..Perturbation::default()
        },
        Some(2),
    )
    .unwrap();
    let metrics = mc.run(&s).unwrap();
    assert_eq!(metrics.len(), 40);
    let failed: Vec<_> = metrics.iter().filter(|m| m.failure.is_some()).collect();
    assert!(
        !failed.is_empty() && failed.len() < 40,
        "{} failed",
        failed.len()
    );
    for m in &failed {
        assert!(
            matches!(
                m.failure,
                Some(Error::Singularity(_) | Error::Scenario(_) | Error::Domain(_))
            ),
            "{:?}",
            m.failure
        );
    }
    for m in metrics.iter().filter(|m| m.failure.is_none()) {
        assert!((m.t_end - 2.0).abs() < 1e-12);
        assert!(m.final_error.is_finite());
    }
    let summary = summarize(&metrics);
    assert_eq!(summary.failures, failed.len());
    assert_eq!(summary.runs, 40);
}

/// Run 0 of a study without perturbation is the scenario itself: its metrics agree with the
/// samples of a plain run.
#[test]
fn metrics_agree_with_a_plain_run() {
    let s = short("book-4.3", 5.0);
    let mc = MonteCarlo::new(1, 0, Perturbation::default(), Some(1)).unwrap();
    let m = &mc.run(&s).unwrap()[0];
    let run = s.run().unwrap();
    let errors: Vec<f64> = run
        .samples
        .iter()
        .map(|x| x.q_error().unwrap().norm())
        .collect();
    let last = *errors.last().unwrap();
    assert!((m.final_error - last).abs() < 1e-12 * (1.0 + last));
    let max = errors.iter().copied().fold(0.0, f64::max);
    assert!((m.max_error - max).abs() < 1e-12);
    let ise: f64 = run
        .samples
        .windows(2)
        .map(|w| {
            0.5 * (w[1].t - w[0].t)
                * (w[0].q_error().unwrap().norm_squared() + w[1].q_error().unwrap().norm_squared())
        })
        .sum();
    assert!((m.integral_squared_error - ise).abs() < 1e-9 * ise);
    assert_eq!(m.nfev, run.stats.nfev);
}

#[test]
fn invalid_studies_are_rejected() {
    let p = Perturbation::default();
    assert!(MonteCarlo::new(0, 0, p, None).is_err());
    assert!(MonteCarlo::new(1, 0, p, Some(0)).is_err());
    let bad = Perturbation {
        mass_spread: 1.0,
        ..p
    };
    assert!(MonteCarlo::new(1, 0, bad, None).is_err());
    let bad = Perturbation {
        initial_spread: [f64::NAN; 6],
        ..p
    };
    assert!(MonteCarlo::new(1, 0, bad, None).is_err());
}

#[test]
fn an_interrupted_study_says_for_every_run_what_became_of_it() {
    use auv_core::integrate::IntegrationError;
    use auv_core::simulate::Interrupt;
    let base = short("book-4.3", 2.0);
    let s = study(8, 3, Some(2), 0.1);
    // Never asked to stop: the study of `run`.
    let never = Interrupt::new(|| false);
    assert_eq!(
        s.run_interruptible(&base, Some(&never), |_| {}).unwrap(),
        s.run(&base).unwrap()
    );
    // Asked to stop before anything ran: every run fails with the interruption at its start.
    let at_once = Interrupt::new(|| true);
    let metrics = s.run_interruptible(&base, Some(&at_once), |_| {}).unwrap();
    assert_eq!(metrics.len(), 8);
    for m in &metrics {
        assert!(
            matches!(
                m.failure,
                Some(Error::Integration(IntegrationError::Interrupted { t })) if t == 0.0
            ),
            "{:?}",
            m.failure
        );
    }
    assert_eq!(summarize(&metrics).failures, 8);
}
