//! The event detector and its refinement on problems with known answers
//! (`event_problems.rs`): the logistic map's period doublings and Feigenbaum's δ,
//! the hardening Duffing oscillator's up and down jumps at the folds of its harmonic balance,
//! and a synthetic crisis.

use super::event_problems::*;
use gearsweep::report::events::{detect, hysteresis, DetectSettings, Event, EventType};
use gearsweep::report::refine::{refinable, refine, Probe};
use gearsweep::report::series::{BranchKind, Series};

/// Detect the events of `s` and refine each to `tol` with `probe`.
fn refined(s: &Series, probe: &dyn Probe, tol: f64) -> Vec<Event> {
    let set = DetectSettings::default();
    let mut evs = detect(s, &set);
    for e in &mut evs {
        let i = s
            .points
            .windows(2)
            .position(|w| w[0].omega == e.bracket[0] && w[1].omega == e.bracket[1])
            .unwrap();
        let (a, b) = (&s.points[i], &s.points[i + 1]);
        if refinable(e, a, b) {
            refine(e, a, b, s.branch.continues(), probe, tol, &set);
        }
    }
    evs
}

#[test]
fn logistic_map_period_doublings_and_feigenbaum() {
    // r = 2.90 … 3.57 in steps of 0.002; doublings refined to 1e-6
    let s = sweep(&Logistic, 2.90, 3.568, 0.002, BranchKind::Up);
    let evs = refined(&s, &Logistic, 1e-6);
    let pd: Vec<&Event> = evs
        .iter()
        .filter(|e| e.kind == EventType::PeriodDoubling)
        .collect();
    let found: Vec<(String, String, f64)> = pd
        .iter()
        .map(|e| (e.from.clone(), e.to.clone(), e.omega))
        .collect();
    assert_eq!(
        pd.len(),
        4,
        "period doublings: {found:?}; all events: {evs:#?}"
    );
    for (k, (e, &r)) in pd.iter().zip(&LOGISTIC_DOUBLINGS).enumerate() {
        let n = 1u32 << k;
        assert_eq!(
            (e.from.as_str(), e.to.as_str()),
            (format!("P-{n}").as_str(), format!("P-{}", 2 * n).as_str())
        );
        // 1e-6 bisection plus the slow convergence next to a doubling (multiplier → −1)
        assert!(
            (e.omega - r).abs() < 2e-5,
            "r{} = {} (published {r})",
            k + 1,
            e.omega
        );
        assert!(e.evidence.contains("-1"), "{}", e.evidence);
    }
    // the ratio of successive intervals approaches δ: (r3 − r2)/(r4 − r3) = 4.656 from the
    // published r_n, 0.28 % below δ; held to 1 %
    let r: Vec<f64> = pd.iter().map(|e| e.omega).collect();
    let delta = (r[2] - r[1]) / (r[3] - r[2]);
    assert!(
        (delta / FEIGENBAUM_DELTA - 1.0).abs() < 0.01,
        "δ estimate {delta}"
    );
    // nothing but the doublings (no jumps, no crises) in the periodic range
    assert!(
        evs.iter().all(|e| e.kind == EventType::PeriodDoubling),
        "{evs:#?}"
    );
}

#[test]
fn hardening_duffing_jumps_at_the_harmonic_balance_folds() {
    let (lo, hi) = duffing_folds(&DUFFING);
    assert!(lo > 1.0 && hi > lo, "folds {lo} {hi}");
    let up = sweep(&DUFFING, 0.80, 1.80, 0.01, BranchKind::Up);
    let down = sweep(&DUFFING, 0.80, 1.80, 0.01, BranchKind::Down);
    let ev_up = refined(&up, &DUFFING, 1e-4);
    let ev_down = refined(&down, &DUFFING, 1e-4);
    let jumps = |evs: &[Event]| -> Vec<Event> {
        evs.iter()
            .filter(|e| matches!(e.kind, EventType::Fold | EventType::Jump))
            .cloned()
            .collect()
    };
    let (ju, jd) = (jumps(&ev_up), jumps(&ev_down));
    assert_eq!(ju.len(), 1, "up sweep: {ev_up:#?}");
    assert_eq!(jd.len(), 1, "down sweep: {ev_down:#?}");
    // the up sweep falls off the resonant branch at the upper fold, the down sweep jumps onto
    // it at the lower fold; the side left behind loses stability at +1: a fold
    for (e, want, what) in [(&ju[0], hi, "up"), (&jd[0], lo, "down")] {
        assert_eq!(e.kind, EventType::Fold, "{what}: {e:?}");
        assert!(e.refined);
        let rel = (e.omega - want).abs() / want;
        eprintln!(
            "{what}: fold at {:.5}, harmonic balance {want:.5} ({:+.3} %)",
            e.omega,
            100.0 * (e.omega / want - 1.0)
        );
        assert!(
            rel < DUFFING_FOLD_RTOL,
            "{what}: {} vs harmonic balance {want}",
            e.omega
        );
    }
    // and the branches differ exactly between the two folds
    let h = hysteresis(&up, &down, &DetectSettings::default());
    assert_eq!(h.len(), 1, "{h:#?}");
    assert!(
        h[0].omega > lo - 0.011 && h[0].omega_end.unwrap() < hi + 0.011,
        "{:?}",
        h[0]
    );
}

#[test]
fn a_sudden_change_of_a_chaotic_attractor_is_a_crisis() {
    let s = synthetic_crisis();
    let evs = detect(&s, &DetectSettings::default());
    assert_eq!(evs.len(), 2, "{evs:#?}");
    assert!(evs.iter().all(|e| e.kind == EventType::Crisis), "{evs:#?}");
    assert!(evs[0].bracket[0] < CRISIS_OMEGA && evs[0].bracket[1] > CRISIS_OMEGA);
    assert_eq!(
        (evs[1].from.as_str(), evs[1].to.as_str()),
        ("chaotic", "P-4")
    );
    assert!(evs[1].bracket[0] < 1.295 && evs[1].bracket[1] > 1.295);
}

/// A follow-omega sweep's events are refined like any other (issue 22): the report's orbit
/// runs take the coefficients at each Ω from the same table the sweep used
/// (`mesh::speed::OmegaCoefficients`), where they used to be left unrefined. The isothermal
/// chain at three speeds over 0.55–0.70, up and down: the low jump's fold and its grazing.
#[test]
fn a_follow_omega_sweeps_events_are_refined() {
    use crate::common::*;
    let tmp = tempfile::tempdir().unwrap();
    let file = write_file(
        tmp.path(),
        "fo.toml",
        "name = \"fo\"\n[dynamics]\ncoefficients = \"chain\"\n[chain]\nvariant = \"isothermal\"\n\
         speed = \"follow-omega\"\nspeed_nodes = 3\n[sweep]\nomega_min = 0.55\nomega_max = 0.70\n\
         omega_step = 0.01\nmode = \"shooting\"\ndirection = \"both\"\nsegment_len = 16\n",
    );
    let out = tmp.path().join("r");
    run_ok(&["sweep", &file, "--out", out.to_str().unwrap(), "--no-plot"]);
    let o = run_ok(&["report", out.to_str().unwrap(), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let events = v["events"].as_array().unwrap();
    let typed: Vec<&serde_json::Value> = events
        .iter()
        .filter(|e| e["type"] != "hysteresis")
        .collect();
    assert!(
        typed.iter().any(|e| e["type"] == "fold"),
        "no fold found: {events:?}"
    );
    for e in &typed {
        assert_eq!(e["refined"], true, "{e}");
        let b = e["bracket"].as_array().unwrap();
        let (lo, hi) = (b[0].as_f64().unwrap(), b[1].as_f64().unwrap());
        let w = e["omega"].as_f64().unwrap();
        assert!(w >= lo.min(hi) - 1e-12 && w <= lo.max(hi) + 1e-12, "{e}");
    }
    assert!(v["probes"].as_u64().unwrap() > 0);
}
