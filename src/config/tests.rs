//! Sweep-file parsing and validation: every bad input gives one line naming file and key.

use super::*;
use std::io::Write;

fn write_temp(text: &str) -> tempfile::NamedTempFile {
    let mut f = tempfile::Builder::new().suffix(".toml").tempfile().unwrap();
    f.write_all(text.as_bytes()).unwrap();
    f
}

fn error_of(text: &str) -> String {
    let f = write_temp(text);
    let e = load(f.path(), &[]).unwrap_err().to_string();
    assert!(!e.contains('\n'), "error is not one line: {e}");
    assert!(
        e.contains(&f.path().display().to_string()),
        "no file in: {e}"
    );
    e
}

#[test]
fn seed_file_is_valid_and_holds_the_defaults() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps/seed.toml");
    let l = load(&path, &[]).unwrap();
    assert_eq!(l.file.name, "seed");
    assert_eq!(l.file.gear, GearConfig::default());
    assert_eq!(l.file.operating, OperatingConfig::default());
    assert_eq!(l.file.lubricant, LubricantConfig::default());
    assert_eq!(l.file.stiffness, StiffnessConfig::default());
    assert_eq!(l.file.solids, SolidsConfig::default());
}

#[test]
fn unknown_key_names_key_and_file() {
    let e = error_of("name = \"x\"\n[gear]\nteeth_pinon = 29\n");
    assert!(e.contains("teeth_pinon"), "{e}");
    assert!(e.contains("gear"), "{e}");
}

#[test]
fn unknown_top_level_table_is_refused() {
    let e = error_of("name = \"x\"\n[gearz]\n");
    assert!(e.contains("gearz"), "{e}");
}

#[test]
fn wrong_type_names_key() {
    let e = error_of("name = \"x\"\n[gear]\nhelix_angle_deg = \"twenty\"\n");
    assert!(e.contains("gear.helix_angle_deg"), "{e}");
}

#[test]
fn negative_tooth_count_names_key() {
    let e = error_of("name = \"x\"\n[gear]\nteeth_gear = -69\n");
    assert!(e.contains("gear.teeth_gear"), "{e}");
}

#[test]
fn helix_angle_outside_range_names_key() {
    let e = error_of("name = \"x\"\n[gear]\nhelix_angle_deg = 50.0\n");
    assert!(
        e.contains("gear.helix_angle_deg") && e.contains("45"),
        "{e}"
    );
    let e = error_of("name = \"x\"\n[gear]\nhelix_angle_deg = -1.0\n");
    assert!(e.contains("gear.helix_angle_deg"), "{e}");
}

#[test]
fn zero_face_width_names_key() {
    let e = error_of("name = \"x\"\n[gear]\nface_width_gear_mm = 0.0\n");
    assert!(
        e.contains("gear.face_width_gear_mm") && e.contains("positive"),
        "{e}"
    );
}

#[test]
fn syntax_error_names_line() {
    let e = error_of("name = \"x\"\n[gear\n");
    assert!(e.contains("line 2"), "{e}");
}

#[test]
fn missing_file_is_one_line() {
    let e = load(Path::new("/nonexistent/x.toml"), &[])
        .unwrap_err()
        .to_string();
    assert!(e.contains("/nonexistent/x.toml") && !e.contains('\n'));
}

#[test]
fn overrides_change_values_and_are_validated() {
    let f = write_temp("name = \"x\"\n");
    let l = load(
        f.path(),
        &["gear.helix_angle_deg=15".into(), "dynamics.f_m=0.1".into()],
    )
    .unwrap();
    assert_eq!(l.file.gear.helix_angle_deg, 15.0);
    assert_eq!(l.file.dynamics.f_m, 0.1);
    let e = load(f.path(), &["gear.helix_angle_deg=60".into()]).unwrap_err();
    assert!(e.to_string().contains("gear.helix_angle_deg"));
    let e = load(f.path(), &["gear.nonsense=1".into()]).unwrap_err();
    assert!(e.to_string().contains("nonsense"));
    let e = load(f.path(), &["noequals".into()]).unwrap_err();
    assert!(e.to_string().contains("--set noequals"));
}

#[test]
fn override_bare_word_is_a_string() {
    let f = write_temp("name = \"x\"\n");
    let l = load(f.path(), &["dynamics.model=1dof".into()]).unwrap();
    assert_eq!(l.file.dynamics.model, DynamicsModel::OneDof);
}

#[test]
fn bad_name_is_refused() {
    let e = error_of("name = \"a/b\"\n");
    assert!(e.contains("`name`"), "{e}");
}

#[test]
fn derived_roelands_indices() {
    let l = LubricantConfig {
        derive_roelands: true,
        ..LubricantConfig::default()
    };
    let (z, s0) = l.roelands_indices();
    // Z = α / (5.1e-9 (ln η0 + 9.67)), ln 0.08 = −2.5257
    assert!((z - 2.2e-8 / (5.1e-9 * (0.08f64.ln() + 9.67))).abs() < 1e-12);
    assert!((z - 0.6038).abs() < 1e-3, "{z}");
    assert!((s0 - 0.04 * 165.0 / (0.08f64.ln() + 9.67)).abs() < 1e-12);
}

#[test]
fn every_shipped_sweep_file_is_valid() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap().flatten() {
        let p = e.path();
        if p.extension().is_some_and(|x| x == "toml") {
            load(&p, &[]).unwrap_or_else(|err| panic!("{err}"));
            n += 1;
        }
    }
    assert!(n >= 5, "only {n} sweep files found");
}

/// The point solver's levels follow its grid unless set (issue 24): the deepest with a
/// coarsest grid of at least 9 nodes; a level count the grid cannot take names the key.
#[test]
fn point_levels_follow_the_grid() {
    for (nodes, levels) in [(17, 2), (33, 3), (129, 5), (257, 6), (513, 7), (1025, 8)] {
        assert_eq!(deepest_levels(nodes), levels, "{nodes}");
        let text = format!("name = \"x\"\n[tehl.point]\nnodes = {nodes}\n");
        let sweep = SweepFile::from_toml_str(&text).unwrap();
        assert_eq!(sweep.tehl.point.levels(), levels);
        assert_eq!(sweep.tehl.point.coarsest_nodes(), 9);
    }
    let err = SweepFile::from_toml_str("name = \"x\"\n[tehl.point]\nnodes = 17\nlevels = 4\n")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("tehl.point.levels") && err.contains("2–2"),
        "{err}"
    );
    // every level count the grid cannot take names `levels`, the key set; a bad node count
    // names `nodes` even with `levels` set
    for (set, key) in [
        ("levels = 0", "tehl.point.levels"),
        ("levels = 1", "tehl.point.levels"),
        ("levels = 6", "tehl.point.levels"),
        ("levels = 11", "tehl.point.levels"),
        ("nodes = 257\nlevels = 7", "tehl.point.levels"),
        ("nodes = 100\nlevels = 3", "tehl.point.nodes"),
        ("nodes = 2049", "tehl.point.nodes"),
    ] {
        let text = format!("name = \"x\"\n[tehl.point]\n{set}\n");
        let err = SweepFile::from_toml_str(&text).unwrap_err().to_string();
        assert!(err.contains(key), "{set}: {err}");
        let other = if key.ends_with("levels") {
            "tehl.point.nodes"
        } else {
            "tehl.point.levels"
        };
        assert!(!err.contains(other), "{set}: {err}");
    }
}
