//! The table of `config::live` held to the computations it describes (issue 38). For a
//! command and a configuration, every key the table calls inert is changed at once to another
//! valid value (floats scaled, counts moved, switches flipped, words swapped for another
//! allowed word) and the command's result is the same to the last bit — so the table cannot
//! call inert what the code reads; a sample of keys it calls live changes the result; and the
//! binary refuses a `--set` or a grid axis on an inert key (exit code 2, naming the key and
//! the key that makes it inert) and two grid points that are the same computation.

use crate::common::*;
use gearsweep::config::live::{self, Reader};
use gearsweep::config::{self, SweepFile};
use std::path::Path;

/// A short record so that one Ω costs milliseconds; the optional keys given so that they are
/// perturbed too.
const BASE: &str = r#"
name = "live"
[dynamics]
f_m = 0.1
mass_ratio_pinion = 0.5
mass_ratio_gear = 0.1
[dynamics.initial]
q = 1.1
[dynamics.record]
transient_min_periods = 50
transient_max_periods = 300
recorded_periods = 32
n_max = 4
lle_blocks = 4
lle_extend_max_periods = 0
[tehl.point]
levels = 4
[sweep]
omega_min = 1.45
omega_max = 1.5
omega_step = 0.05
"#;

/// The base with `sets` (`dotted.key`, TOML value) applied.
fn config(sets: &[(&str, &str)]) -> toml::Table {
    let mut tree: toml::Table = BASE.parse().unwrap();
    for (k, v) in sets {
        config::set_dotted(&mut tree, k, config::parse_value(v)).unwrap();
    }
    tree
}

fn validated(tree: &toml::Table) -> SweepFile {
    config::from_tree("live", tree.clone()).unwrap_or_else(|e| panic!("{e}"))
}

/// The allowed words of an enumerated key, from the deserialiser's message for a wrong one.
fn words(tree: &toml::Table, key: &str) -> Vec<String> {
    let mut t = tree.clone();
    config::set_dotted(&mut t, key, toml::Value::String("no-such-word".into())).unwrap();
    let Err(e) = config::from_tree("live", t) else {
        return Vec::new();
    };
    let msg = e.to_string();
    let Some((_, expected)) = msg.split_once("expected") else {
        return Vec::new();
    };
    expected
        .split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect()
}

fn scaled(v: &toml::Value) -> Option<toml::Value> {
    use toml::Value::*;
    Some(match v {
        Float(f) if *f == 0.0 => Float(0.5),
        Float(f) => Float(f * 1.25),
        Integer(i) => Integer(i + 1),
        Array(a) => Array(a.iter().map(scaled).collect::<Option<Vec<_>>>()?),
        _ => return None,
    })
}

/// Other values of `key` (holding `v`) to try, most likely valid first.
fn alternatives(tree: &toml::Table, key: &str, v: &toml::Value) -> Vec<toml::Value> {
    use toml::Value::*;
    match v {
        Float(f) => [f * 1.25, f * 0.8, f + 0.5, f * 2.0 + 1.0, 0.5]
            .into_iter()
            .filter(|x| x != f)
            .map(Float)
            .collect(),
        Integer(i) => [i + 2, i + 1, i - 1, i * 2, 2 * i - 1, 1]
            .into_iter()
            .filter(|x| x != i)
            .map(Integer)
            .collect(),
        Boolean(b) => vec![Boolean(!b)],
        String(s) => words(tree, key)
            .into_iter()
            .filter(|w| w != s)
            .map(String)
            .collect(),
        Array(_) => scaled(v).into_iter().collect(),
        _ => Vec::new(),
    }
}

/// Every leaf key of a resolved configuration.
fn keys_of(tree: &toml::Table) -> Vec<String> {
    let mut keys = Vec::new();
    live::leaf_keys(tree, "", &mut keys);
    keys.retain(|k| !k.starts_with("grid"));
    keys
}

fn inert_keys(tree: &toml::Table, reader: Reader) -> Vec<String> {
    keys_of(tree)
        .into_iter()
        .filter(|k| live::inert_in(tree, reader, k).is_some())
        .collect()
}

/// The resolved configuration of `base` with every key inert for `reader` moved to another
/// valid value (each kept only if the whole still validates), and the keys moved.
fn perturbed(base: &toml::Table, reader: Reader) -> (toml::Table, Vec<String>) {
    let mut tree = live::resolved_tree(&validated(base));
    let mut moved = Vec::new();
    // twice: a value may validate only once another key has moved
    for _ in 0..2 {
        for key in inert_keys(&tree.clone(), reader) {
            if moved.contains(&key) {
                continue;
            }
            let value = lookup(&tree, &key).clone();
            for alt in alternatives(&tree, &key, &value) {
                let mut t = tree.clone();
                config::set_dotted(&mut t, &key, alt).unwrap();
                if config::from_tree("live", t.clone()).is_ok() {
                    tree = t;
                    moved.push(key.clone());
                    break;
                }
            }
        }
    }
    (tree, moved)
}

fn lookup<'a>(tree: &'a toml::Table, key: &str) -> &'a toml::Value {
    live::lookup(tree, key).unwrap_or_else(|| panic!("no {key}"))
}

const OMEGA: f64 = 1.5;

/// What `reader` computes from `file`, as text to compare bit for bit (wall times left out).
fn result(reader: Reader, file: &SweepFile) -> String {
    use gearsweep::dynamics::{initial_state, Model, OrbitSettings};
    use gearsweep::mesh::speed::coefficients_at_omega;
    let model_at = |omega: f64| {
        let c = coefficients_at_omega(file, None, omega).unwrap();
        (Model::new(&c, &file.dynamics), c)
    };
    let settings = OrbitSettings::from_config(&file.dynamics);
    match reader {
        Reader::Mesh => {
            serde_json::to_string(&gearsweep::gear::MeshReport::new(file).unwrap()).unwrap()
        }
        Reader::Chain => {
            let mut c = gearsweep::mesh::chain::run(file, file.chain.variant).unwrap();
            c.compute_ms = 0.0;
            let k = gearsweep::mesh::Coefficients::from_chain(file, &c).unwrap();
            format!("{c:?} {:?} {:?}", k.kbar, k.gbar)
        }
        Reader::Orbit => {
            let (m, _) = model_at(OMEGA);
            let x0 = initial_state(&file.dynamics);
            format!(
                "{:?}",
                gearsweep::continuation::orbit_at(&m, &settings, OMEGA, &x0)
            )
        }
        Reader::Basins => {
            let (m, _) = model_at(OMEGA);
            let rule = file.basins.as_ref().expect("a basin configuration");
            let starts = gearsweep::basins::Starts::new(rule, initial_state(&file.dynamics));
            let map =
                gearsweep::basins::map_basins_in_order(&m, &settings, OMEGA, rule, &starts, &|| {});
            format!("{map:?}")
        }
        Reader::Continue => {
            use gearsweep::continuation::run::{run, Request};
            let (_, c) = model_at(OMEGA);
            let req = Request {
                omega: OMEGA,
                period: Some(1),
                param: None,
                switch: false,
                max_period: 2,
                settings: gearsweep::continuation::Settings {
                    max_points: 4,
                    ..Default::default()
                },
            };
            let o = run(&c, &file.dynamics, &req).unwrap_or_else(|e| panic!("{e}"));
            format!("{:?} {:?}", o.attractor, o.branches)
        }
        Reader::Boundaries => {
            use gearsweep::continuation::boundaries::{map, CurveSettings, Request, Window};
            let (_, c) = model_at(0.6);
            let f_m = file.dynamics.f_m;
            let req = Request {
                key: "dynamics.f_m".into(),
                from_value: f_m,
                window: Window {
                    omega: (0.55, 0.75),
                    value: (0.9 * f_m, 1.1 * f_m),
                },
                slices: vec![f_m],
                max_period: 1,
                settings: CurveSettings::default(),
            };
            let m = map(&c, &file.dynamics, &req).unwrap_or_else(|e| panic!("{e}"));
            assert!(!m.curves.is_empty(), "no curve to compare: {:?}", m.failed);
            format!("{:?} {:?}", m.curves, m.codim2)
        }
        Reader::Sweep => sweep_result(file),
        Reader::Tehl => unreachable!("`gearsweep tehl` is checked through the binary"),
    }
}

/// Every unit of the sweep `file`: the plan's units and each chunk's records.
fn sweep_result(file: &SweepFile) -> String {
    use gearsweep::sweep::worker::{run_unit, GridModel};
    let text = toml::to_string(&live::resolved_tree(file)).unwrap();
    let loaded = config::load_text(Path::new("live.toml"), text, &[]).unwrap();
    let plan = gearsweep::sweep::Plan::new(&loaded).unwrap();
    let mut out = format!("{:?} {:?}", plan.branches, plan.units);
    for (g, point) in plan.grid.iter().enumerate() {
        let cache = tempfile::tempdir().unwrap();
        let model = GridModel::new(&point.sweep, cache.path()).unwrap();
        for u in plan.units.iter().filter(|u| u.grid == g) {
            let c = run_unit(&plan, u.index, &model, &|| {});
            out += &format!(
                "{:?} {:?} {:?} {:?} {:?}",
                c.orbits, c.flash, c.basins, c.coefficients.kbar, c.coefficients.gbar
            );
        }
    }
    out
}

/// The table's inert keys of `reader` at `sets`, all moved: the same result, bit for bit; the
/// moved keys leave the table's verdict on every key as it was; at least `least` moved.
fn inert_keys_change_nothing(reader: Reader, sets: &[(&str, &str)], least: usize) {
    let base = config::from_tree("live", config(sets)).unwrap();
    let base_tree = live::resolved_tree(&base);
    let (tree, moved) = perturbed(&config(sets), reader);
    assert!(
        moved.len() >= least,
        "{reader:?} at {sets:?}: only {} keys moved: {moved:?}",
        moved.len()
    );
    assert_eq!(
        inert_keys(&base_tree, reader),
        inert_keys(&tree, reader),
        "{reader:?} at {sets:?}: moving the inert keys made others live"
    );
    let unmoved: Vec<String> = inert_keys(&base_tree, reader)
        .into_iter()
        .filter(|k| !moved.contains(k))
        .collect();
    eprintln!(
        "{reader:?} at {sets:?}: {} inert keys moved, not {unmoved:?}",
        moved.len()
    );
    let other = validated(&tree);
    let (a, b) = (result(reader, &base), result(reader, &other));
    if a != b {
        // name the key the table should not have called inert
        let guilty: Vec<&String> = moved
            .iter()
            .filter(|k| {
                let mut t = base_tree.clone();
                config::set_dotted(&mut t, k, lookup(&tree, k).clone()).unwrap();
                config::from_tree("live", t).is_ok_and(|f| result(reader, &f) != a)
            })
            .collect();
        panic!("{reader:?} at {sets:?}: keys called inert change the result: {guilty:?}");
    }
}

/// A key the table calls live changes the result.
fn live_key_changes_it(reader: Reader, sets: &[(&str, &str)], key: &str, value: &str) {
    let base = validated(&config(sets));
    let tree = live::resolved_tree(&base);
    assert!(
        live::inert_in(&tree, reader, key).is_none(),
        "{reader:?} at {sets:?}: the table calls {key} inert"
    );
    let mut t = config(sets);
    config::set_dotted(&mut t, key, config::parse_value(value)).unwrap();
    let same = result(reader, &base) == result(reader, &validated(&t));
    assert!(
        !same,
        "{reader:?} at {sets:?}: {key} = {value} changed nothing"
    );
}

const TOOTH_ONLY: &[(&str, &str)] = &[];
const EXPLICIT_1DOF: &[(&str, &str)] = &[
    ("dynamics.coefficients", "\"explicit\""),
    ("dynamics.model", "\"1dof\""),
    (
        "dynamics.explicit.kbar",
        "{ a0 = 1.0, a = [0.05], b = [0.02] }",
    ),
];
const NO_FLASH_CHAIN: &[(&str, &str)] = &[
    ("dynamics.coefficients", "\"chain\""),
    ("chain.variant", "\"no-flash\""),
    ("sweep.mode", "\"continuation\""),
];
const BASIN_SWEEP: &[(&str, &str)] = &[
    ("dynamics.coefficients", "\"chain\""),
    ("chain.variant", "\"no-flash\""),
    ("basins.points", "[3, 2]"),
    ("basins.probe_periods", "20"),
];

#[test]
fn mesh_reads_the_gear_pair_and_the_operating_point_only() {
    inert_keys_change_nothing(Reader::Mesh, TOOTH_ONLY, 100);
    live_key_changes_it(Reader::Mesh, TOOTH_ONLY, "operating.torque_nm", "100.0");
    live_key_changes_it(
        Reader::Mesh,
        TOOTH_ONLY,
        "solids.density_kg_per_m3",
        "7000.0",
    );
}

#[test]
fn tooth_only_dynamics_read_no_chain_no_oil_and_no_flash() {
    inert_keys_change_nothing(Reader::Orbit, TOOTH_ONLY, 80);
    inert_keys_change_nothing(Reader::Sweep, TOOTH_ONLY, 80);
    live_key_changes_it(Reader::Orbit, TOOTH_ONLY, "stiffness.c_a", "1.2");
    live_key_changes_it(
        Reader::Orbit,
        TOOTH_ONLY,
        "dynamics.support_stiffness",
        "1.0",
    );
    live_key_changes_it(Reader::Sweep, TOOTH_ONLY, "dynamics.f_m", "0.05");
}

const PHYSICAL_BACKLASH: &[(&str, &str)] = &[("dynamics.half_backlash_um", "60.0")];

/// With a physical half backlash (model §14) the torque moves f_a, so it is live in the tooth-only dynamics; every key called inert still changes
/// nothing.
#[test]
fn a_physical_backlash_makes_the_torque_live_in_the_dynamics() {
    let tree = live::resolved_tree(&validated(&config(TOOTH_ONLY)));
    assert!(live::inert_in(&tree, Reader::Orbit, "operating.torque_nm").is_some());
    inert_keys_change_nothing(Reader::Orbit, PHYSICAL_BACKLASH, 80);
    live_key_changes_it(
        Reader::Orbit,
        PHYSICAL_BACKLASH,
        "operating.torque_nm",
        "2400.0",
    );
    live_key_changes_it(
        Reader::Sweep,
        PHYSICAL_BACKLASH,
        "operating.torque_nm",
        "2400.0",
    );
    live_key_changes_it(
        Reader::Orbit,
        PHYSICAL_BACKLASH,
        "dynamics.half_backlash_um",
        "40.0",
    );
}

/// A torque grid is planned with a physical backlash (each point its own f_a), refused as
/// inert without one, and a grid axis over f_a beside the backlash is refused naming both.
#[test]
fn a_torque_grid_needs_a_physical_backlash() {
    let tmp = tempfile::tempdir().unwrap();
    let grid = "[grid]\n\"operating.torque_nm\" = [2400.0, 4800.0]\n";
    let plain = write_file(
        tmp.path(),
        "plain.toml",
        &format!("name = \"plain\"\n{grid}"),
    );
    let o = gearsweep().args(["plan", &plain]).output().unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr_of(&o));
    assert!(
        stderr_of(&o).contains("operating.torque_nm"),
        "{}",
        stderr_of(&o)
    );
    let physical = write_file(
        tmp.path(),
        "physical.toml",
        &format!("name = \"physical\"\n[dynamics]\nhalf_backlash_um = 60.0\n{grid}"),
    );
    run_ok(&["plan", &physical]);
    let loaded = config::load(std::path::Path::new(&physical), &[]).unwrap();
    let plan = gearsweep::sweep::Plan::new(&loaded).unwrap();
    let f_a: Vec<f64> = plan.grid.iter().map(|g| g.sweep.dynamics.f_a).collect();
    assert!((f_a[1] / f_a[0] - 2.0).abs() < 1e-12, "{f_a:?}");
    let both = write_file(
        tmp.path(),
        "both.toml",
        "name = \"both\"\n[dynamics]\nhalf_backlash_um = 60.0\n[grid]\n\"dynamics.f_a\" = [0.1, 0.2]\n",
    );
    let o = gearsweep().args(["plan", &both]).output().unwrap();
    let err = stderr_of(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("dynamics.f_a") && err.contains("half_backlash_um"),
        "{err}"
    );
}

#[test]
fn the_one_dof_model_reads_no_bearing_and_explicit_harmonics_only_when_explicit() {
    inert_keys_change_nothing(Reader::Orbit, EXPLICIT_1DOF, 80);
    live_key_changes_it(
        Reader::Orbit,
        EXPLICIT_1DOF,
        "dynamics.explicit.kbar.a0",
        "0.9",
    );
    live_key_changes_it(Reader::Orbit, EXPLICIT_1DOF, "dynamics.initial.dq", "0.3");
}

#[test]
fn the_no_flash_chain_reads_no_oil_and_a_continuation_reads_its_direction() {
    inert_keys_change_nothing(Reader::Sweep, NO_FLASH_CHAIN, 80);
    inert_keys_change_nothing(Reader::Continue, NO_FLASH_CHAIN, 80);
    live_key_changes_it(Reader::Sweep, NO_FLASH_CHAIN, "sweep.direction", "\"up\"");
}

#[test]
fn a_basin_study_reads_no_branches_no_flash_and_not_the_components_it_spans() {
    inert_keys_change_nothing(Reader::Basins, BASIN_SWEEP, 80);
    inert_keys_change_nothing(Reader::Sweep, BASIN_SWEEP, 80);
    live_key_changes_it(Reader::Basins, BASIN_SWEEP, "dynamics.initial.y_p", "0.2");
    live_key_changes_it(
        Reader::Basins,
        BASIN_SWEEP,
        "basins.ranges",
        "[[0.0, 2.0], [-1.0, 1.0]]",
    );
}

/// `gearsweep boundaries` reads what a continuation does, but the Ω range of `[sweep]`: its
/// window comes from the command line.
#[test]
fn boundaries_read_the_dynamics_but_not_the_sweep_range() {
    inert_keys_change_nothing(Reader::Boundaries, TOOTH_ONLY, 80);
    let tree = live::resolved_tree(&validated(&config(TOOTH_ONLY)));
    assert!(live::inert_in(&tree, Reader::Boundaries, "sweep.omega_min").is_some());
    live_key_changes_it(Reader::Boundaries, TOOTH_ONLY, "dynamics.zeta_m", "0.05");
}

#[test]
fn the_chain_command_reads_no_dynamics_but_f_a() {
    inert_keys_change_nothing(Reader::Chain, NO_FLASH_CHAIN, 80);
    live_key_changes_it(
        Reader::Chain,
        NO_FLASH_CHAIN,
        "operating.torque_nm",
        "3000.0",
    );
}

fn stderr_of(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

/// The issue's six `--set`s on the tooth-only seed file: each runs the same orbit as without
/// it, so each is refused with exit code 2, the message naming the key, the key that makes it
/// inert and, where one exists, the remedy.
#[test]
fn a_set_that_changes_nothing_is_refused_naming_both_keys() {
    let coefficients = "dynamics.coefficients = \"tooth-only\"";
    for (set, because, remedy) in [
        (
            "chain.variant=thermal",
            coefficients,
            Some("set dynamics.coefficients = \"chain\""),
        ),
        ("tehl.point.nodes=257", "chain.contact", None),
        (
            "dynamics.explicit.kbar.a0=0.9",
            coefficients,
            Some("set dynamics.coefficients = \"explicit\""),
        ),
        (
            "chain.speed=follow-omega",
            coefficients,
            Some("set dynamics.coefficients = \"chain\""),
        ),
        (
            "operating.torque_nm=100",
            coefficients,
            Some("set dynamics.coefficients = \"chain\""),
        ),
        (
            "lubricant.eta0_pa_s=0.2",
            coefficients,
            Some("set dynamics.coefficients = \"chain\""),
        ),
    ] {
        let o = gearsweep()
            .args(["orbit", &seed(), "--omega", "1.5", "--set", set])
            .output()
            .unwrap();
        let err = stderr_of(&o);
        let key = set.split('=').next().unwrap();
        assert_eq!(o.status.code(), Some(2), "--set {set}: {err}");
        assert!(
            err.contains(&format!("--set `{key}` changes nothing")),
            "{err}"
        );
        assert!(err.contains(because), "--set {set}: {err}");
        match remedy {
            Some(r) => assert!(err.contains(r), "--set {set}: {err}"),
            None => assert!(
                err.contains("no setting makes it live"),
                "--set {set}: {err}"
            ),
        }
        assert_eq!(err.lines().count(), 1, "{err}");
    }
    // the same key is read once the coefficients come from the chain's film
    let o = run_ok(&[
        "plan",
        &seed(),
        "--set",
        "dynamics.coefficients=chain",
        "--set",
        "lubricant.eta0_pa_s=0.2",
    ]);
    assert!(!stderr_of(&o).contains("eta0"), "{}", stderr_of(&o));
}

/// A grid axis the rest of the file makes inert, and two grid points that are the same
/// computation, are refused by the commands that compute the grid; a one-point command takes
/// the axis as a key of the file (a note).
#[test]
fn an_inert_grid_axis_and_repeated_grid_points_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let axis = write_file(
        tmp.path(),
        "axis.toml",
        "name = \"axis\"\n[grid]\n\"chain.variant\" = [\"no-flash\", \"thermal\"]\n",
    );
    let out = tmp.path().join("out").display().to_string();
    for args in [vec!["plan", &axis], vec!["sweep", &axis, "--out", &out]] {
        let cmd = args[0];
        let o = gearsweep().args(&args).output().unwrap();
        let err = stderr_of(&o);
        assert_eq!(o.status.code(), Some(2), "{cmd}: {err}");
        assert!(
            err.contains("the grid axis `chain.variant` changes nothing")
                && err.contains("dynamics.coefficients = \"tooth-only\""),
            "{err}"
        );
    }
    let o = run_ok(&["mesh", &axis, "--point", "1"]);
    assert!(stderr_of(&o).contains("note: ") && stderr_of(&o).contains("chain.variant"));
    // live at one grid point, inert at the other: the points that differ only there repeat
    let repeated = write_file(
        tmp.path(),
        "repeated.toml",
        "name = \"repeated\"\n[dynamics]\ncoefficients = \"chain\"\n[grid]\n\
         \"chain.variant\" = [\"no-flash\", \"isothermal\"]\n\"lubricant.eta0_pa_s\" = [0.08, 0.1]\n",
    );
    let o = gearsweep().args(["plan", &repeated]).output().unwrap();
    let err = stderr_of(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("grid points 0 and 1 are the same computation")
            && err.contains("lubricant.eta0_pa_s")
            && err.contains("chain.variant = \"no-flash\""),
        "{err}"
    );
    let twice = write_file(
        tmp.path(),
        "twice.toml",
        "name = \"twice\"\n[grid]\n\"dynamics.f_m\" = [0.1, 0.1]\n",
    );
    let o = gearsweep().args(["plan", &twice]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr_of(&o).contains("identical"), "{}", stderr_of(&o));
}

/// An inert key written in the file is one line of note on stderr per cause; the command
/// runs.
#[test]
fn an_inert_key_in_the_file_is_a_note() {
    let o = run_ok(&["plan", &seed()]);
    let err = stderr_of(&o);
    let notes: Vec<&str> = err.lines().filter(|l| l.starts_with("note: ")).collect();
    assert!(
        notes
            .iter()
            .any(|l| l.contains("keys of [lubricant]") && l.contains("`gearsweep sweep`")),
        "{err}"
    );
    assert!(
        notes.iter().any(|l| l.contains("gear.clearance_coeff")),
        "{err}"
    );
    // the defaults written out are not all inert: the gear pair is read
    assert!(
        !notes.iter().any(|l| l.contains("gear.teeth_pinion")),
        "{err}"
    );
}

/// sweeps/README.md's "When a key is live" names every key and table of the rules, so that a
/// rule cannot be added or renamed without its line.
#[test]
fn the_sweep_files_readme_names_every_key_of_the_rules() {
    let doc =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps/README.md"))
            .unwrap();
    let section = &doc[doc.find("## When a key is live").expect("the section")..];
    for rule in live::RULES {
        for p in rule.keys.iter().chain(rule.except).filter(|p| **p != "*") {
            let table = p.strip_suffix('.').map(|t| format!("`[{t}]`"));
            assert!(
                section.contains(&format!("`{p}`")) || table.is_some_and(|t| section.contains(&t)),
                "sweeps/README.md, When a key is live, does not name {p}"
            );
        }
    }
}

/// The chain with an oil film (isothermal: the cheaper film), the point contact solved at its
/// critical points, the film's own traction, a Newtonian oil with derived Roelands indices.
const FILM_CHAIN: &[(&str, &str)] = &[
    ("dynamics.coefficients", "\"chain\""),
    ("chain.variant", "\"isothermal\""),
    ("chain.contact", "\"point\""),
    ("friction.model", "\"film\""),
    ("lubricant.rheology", "\"newtonian\""),
    ("lubricant.derive_roelands", "true"),
];

/// Tooth-only dynamics with the flash temperature recorded: the thermal film table.
const FLASH_RECORD: &[(&str, &str)] = &[("dynamics.record.flash", "true")];

#[test]
#[ignore = "slow tier: scripts/test.sh --slow"]
fn the_film_chain_reads_the_oil_but_not_the_point_contact_nor_what_its_laws_switch_off() {
    inert_keys_change_nothing(Reader::Orbit, FILM_CHAIN, 50);
    live_key_changes_it(Reader::Orbit, FILM_CHAIN, "lubricant.eta0_pa_s", "0.1");
    live_key_changes_it(Reader::Orbit, FILM_CHAIN, "chain.table_load_nodes", "4");
    inert_keys_change_nothing(Reader::Chain, FILM_CHAIN, 50);
    live_key_changes_it(Reader::Chain, FILM_CHAIN, "tehl.point.nodes", "65");
    live_key_changes_it(Reader::Chain, FILM_CHAIN, "dynamics.f_a", "0.2");
}

#[test]
#[ignore = "slow tier: scripts/test.sh --slow"]
fn a_flash_record_reads_the_thermal_film_and_flash_but_not_the_friction_nor_the_variant() {
    inert_keys_change_nothing(Reader::Sweep, FLASH_RECORD, 40);
    live_key_changes_it(Reader::Sweep, FLASH_RECORD, "flash.bulk_rise_k", "10.0");
    live_key_changes_it(Reader::Sweep, FLASH_RECORD, "lubricant.t0_k", "313.0");
}

/// `gearsweep tehl line FILE` on a configuration and on it with every key the table calls
/// inert for `tehl` moved: the same solve to the last bit (its wall time aside).
#[test]
fn tehl_reads_the_oil_the_solids_and_the_solver_only() {
    let tmp = tempfile::tempdir().unwrap();
    let line = |tree: &toml::Table, name: &str| {
        let file = write_file(tmp.path(), name, &toml::to_string(tree).unwrap());
        let o = run_ok(&[
            "tehl",
            "line",
            &file,
            "--load-n-per-mm",
            "531",
            "--radius-mm",
            "27.9",
            "--ue",
            "3",
            "--us",
            "0.5",
            "--json",
        ]);
        let mut v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        v.as_object_mut().unwrap().remove("wall_ms");
        v.to_string()
    };
    let base = config(TOOTH_ONLY);
    let (moved_tree, moved) = perturbed(&base, Reader::Tehl);
    assert!(moved.len() > 80, "{}: {moved:?}", moved.len());
    let base_tree = live::resolved_tree(&validated(&base));
    assert_eq!(line(&base_tree, "a.toml"), line(&moved_tree, "b.toml"));
    let mut thinner = base_tree.clone();
    config::set_dotted(&mut thinner, "lubricant.eta0_pa_s", toml::Value::Float(0.1)).unwrap();
    assert_ne!(line(&base_tree, "a.toml"), line(&thinner, "c.toml"));
}
