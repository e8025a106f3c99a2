//! Every script in `scripts/` is its own test (they run in parallel and fail by name): `relmo run`
//! into a scratch folder exits 0 and every row of its closing check tables (paper and
//! self-consistency) is within tolerance.
//! `every_script_has_a_test` fails when a script is added without a line below.

use crate::common::scratch;
use std::path::{Path, PathBuf};
use std::process::Command;

/// One row of a check table: its label, whether it passed, and whether it is a paper row
/// (`check`) or a self-consistency row (`invariant`).
struct Row {
    label: String,
    ok: bool,
    paper: bool,
}

/// Run `scripts/<path>` and return the rows of its check tables, asserting success and that
/// every row and each table's summary line agree.
fn run(path: &str) -> Vec<Row> {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts").join(path);
    let out_dir = scratch("script");
    let out = Command::new(env!("CARGO_BIN_EXE_relmo"))
        .arg("run")
        .arg(&script)
        .arg("--out")
        .arg(&*out_dir)
        .output()
        .expect("relmo runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let report = || format!("{path}:\n{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "{path} failed ({}):\n{}", out.status, report());
    let mut rows = Vec::new();
    for (expected, tally, paper) in
        [("paper", "paper checks", true), ("expected", "self-consistency checks", false)]
    {
        let Some(table) = check_table(&stdout, expected, tally) else { continue };
        let summary = format!("{tally}: {0} of {0} within tolerance", table.len());
        assert!(stdout.lines().any(|l| l == summary), "no line `{summary}`:\n{}", report());
        rows.extend(table.into_iter().map(|(label, ok)| Row { label, ok, paper }));
    }
    assert!(!rows.is_empty(), "no checks:\n{}", report());
    let failed: Vec<&str> = rows.iter().filter(|r| !r.ok).map(|r| r.label.as_str()).collect();
    assert!(failed.is_empty(), "failed checks {failed:?}:\n{}", report());
    rows
}

/// The (label, ok) rows between a table's `label | <expected> | ...` header and its
/// `<tally>: ` summary.
fn check_table(stdout: &str, expected: &str, tally: &str) -> Option<Vec<(String, bool)>> {
    let cells = |l: &str| l.split(" | ").map(str::trim).map(String::from).collect::<Vec<_>>();
    let mut lines = stdout
        .lines()
        .skip_while(|l| cells(l)[..] != ["label", expected, "relmo", "|diff|", "tol", "ok"]);
    lines.next()?;
    lines.next()?; // the rule
    let end = format!("{tally}: ");
    let rows = lines
        .take_while(|l| !l.starts_with(&end))
        .map(|l| {
            let c = cells(l);
            (c[0].clone(), c.last().is_some_and(|x| x == "ok"))
        })
        .collect();
    Some(rows)
}

/// B&S Tables 2-4: a paper row for every burn time tau_k and for the number of burns; the
/// total is derived from the printed vectors, so it is a self-consistency row.
fn burn_table(rows: &[Row], table: &str, burns: usize) {
    let paper = |label: &str| rows.iter().any(|r| r.paper && r.label == label);
    for k in 1..=burns {
        assert!(paper(&format!("{table} tau{k}")), "no paper row `{table} tau{k}`");
    }
    let total = format!("{table} total dv / alpha");
    assert!(
        rows.iter().any(|r| !r.paper && r.label.starts_with(&total)),
        "no self-consistency row `{total}...`"
    );
    assert!(paper(&format!("{table}: number of burns")), "no paper row `{table}: number of burns`");
}

macro_rules! script_tests {
    ($($name:ident: $path:literal $(=> burns($table:literal, $burns:literal))?;)*) => {
        /// Every script with a test, relative to `scripts/`.
        const SCRIPTS: &[&str] = &[$($path),*];
        $(
            #[test]
            fn $name() {
                let _rows = run($path);
                $(burn_table(&_rows, $table, $burns);)?
            }
        )*
    };
}

script_tests! {
    tour: "tour.rhai";
    bs_fig02_modes: "burnett_schaub/fig02_modes.rhai";
    bs_fig03_drift: "burnett_schaub/fig03_drift.rhai";
    bs_fig04_relative_orbit: "burnett_schaub/fig04_relative_orbit.rhai";
    bs_fig05_06_decompositions: "burnett_schaub/fig05_06_decompositions.rhai";
    bs_fig07_09_variations: "burnett_schaub/fig07_09_variations.rhai";
    bs_fig10_j2_constants: "burnett_schaub/fig10_j2_constants.rhai";
    bs_fig11_13_impulsive: "burnett_schaub/fig11_13_impulsive.rhai";
    bs_fig14_stable_halo: "burnett_schaub/fig14_stable_halo.rhai";
    bs_fig15_center_modes: "burnett_schaub/fig15_center_modes.rhai";
    bs_fig17_unstable_halo: "burnett_schaub/fig17_unstable_halo.rhai";
    bs_lqr_tracking: "burnett_schaub/lqr_tracking.rhai";
    bs_table1_constants: "burnett_schaub/table1_constants.rhai";
    bs_table2_stable_halo_control: "burnett_schaub/table2_stable_halo_control.rhai"
        => burns("Table 2", 3);
    bs_table3_unstable_halo_center: "burnett_schaub/table3_unstable_halo_center.rhai"
        => burns("Table 3", 5);
    bs_table4_unstable_halo_regulation: "burnett_schaub/table4_unstable_halo_regulation.rhai"
        => burns("Table 4", 6);
    eb_ex1_halo_reconfiguration: "elliott_bosanac/ex1_halo_reconfiguration.rhai";
    eb_ex2_dro_deployment: "elliott_bosanac/ex2_dro_deployment.rhai";
    eb_fig05_08_nrho_natural_motion: "elliott_bosanac/fig05_08_nrho_natural_motion.rhai";
    families_earth_moon_l2_halo: "families/earth_moon_l2_halo.rhai";
    families_all_systems: "families/all_systems.rhai";
    families_nrho_9_2_modes: "families/nrho_9_2_modes.rhai";
    kepler_leo_formation: "kepler/leo_formation.rhai";
    kepler_sso_j2_day: "kepler/sso_j2_day.rhai";
    kepler_heo_reconfiguration: "kepler/heo_reconfiguration.rhai";
    export_oem_and_csv: "export/oem_and_csv.rhai";
}

fn rhai_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).expect("scripts/ is readable").flatten() {
        let p = e.path();
        if p.is_dir() {
            rhai_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rhai") {
            out.push(p);
        }
    }
}

#[test]
fn every_script_has_a_test() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts");
    let mut found = Vec::new();
    rhai_files(&root, &mut found);
    let mut found: Vec<String> = found
        .iter()
        .map(|p| p.strip_prefix(&root).unwrap().to_string_lossy().replace('\\', "/"))
        .collect();
    found.sort();
    let mut listed: Vec<String> = SCRIPTS.iter().map(|s| s.to_string()).collect();
    listed.sort();
    let missing: Vec<&String> = found.iter().filter(|f| !listed.contains(f)).collect();
    let stale: Vec<&String> = listed.iter().filter(|l| !found.contains(l)).collect();
    assert!(missing.is_empty(), "scripts without a test in tests/scripts.rs: {missing:?}");
    assert!(stale.is_empty(), "tests of scripts that do not exist: {stale:?}");
}
