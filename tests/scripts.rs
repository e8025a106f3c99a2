//! Every script in `scripts/` runs, writes into its own output folder, and passes its checks.

use std::path::{Path, PathBuf};
use std::process::Command;

fn scripts(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            scripts(&p, out);
        } else if p.extension().is_some_and(|x| x == "rhai") {
            out.push(p);
        }
    }
}

#[test]
fn every_script_runs_and_passes_its_checks() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut all = Vec::new();
    scripts(&root.join("scripts"), &mut all);
    all.sort();
    assert!(all.iter().any(|p| p.ends_with("tour.rhai")), "the tour exists");
    let out_dir = std::env::temp_dir().join(format!("relmo-scripts-{}", std::process::id()));
    let mut failures = Vec::new();
    for script in &all {
        let out = Command::new(env!("CARGO_BIN_EXE_relmo"))
            .arg("run")
            .arg(script)
            .arg("--out")
            .arg(&out_dir)
            .output()
            .expect("relmo runs");
        if !out.status.success() {
            failures.push(format!(
                "{}:\n{}\n{}",
                script.display(),
                String::from_utf8_lossy(&out.stdout),
                String::from_utf8_lossy(&out.stderr)
            ));
        }
    }
    assert!(failures.is_empty(), "scripts failed:\n{}", failures.join("\n"));
}
