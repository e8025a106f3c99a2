//! Files other tools read: CCSDS OEM parsed back by a reader written here from the standard's
//! KVN rules (CCSDS 502.0-B-2: `KEYWORD = value` lines, the required header and metadata
//! keywords, the epoch format, data lines of an epoch and 6 numbers (9 with accelerations),
//! START/STOP_TIME matching the data); CSV and JSON read back with the `csv` and `serde_json`
//! crates and compared with the propagated states at full precision; calendar epochs (UTC vs
//! TDB, leap seconds); the JPL catalogue reader on a hand-written file of published rows; and
//! the bad inputs of each, refused with a clear message.

use crate::common::{assert_rel, scratch, table1_chief, table1_delta};
use relmo::astro::constants::EARTH;
use relmo::astro::elements::oe_diff::deputy_lvlh_at_epoch;
use relmo::astro::kepler::chief::KeplerChief;
use relmo::script::{Relmo, ScriptError, Settings};
use rhai::Scope;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

fn engine(out: &Path) -> Relmo {
    Relmo::new(Settings { out_dir: out.to_path_buf(), ..Settings::default() })
}

fn eval(relmo: &Relmo, code: &str) -> rhai::Dynamic {
    relmo.eval("<t>", &mut Scope::new(), code).unwrap_or_else(|e| panic!("{code}:\n{e}"))
}

fn run(relmo: &Relmo, code: &str) {
    let _ = eval(relmo, code);
}

fn error(code: &str) -> ScriptError {
    let dir = scratch("export-error");
    match engine(&dir).eval("<t>", &mut Scope::new(), code) {
        Ok(v) => panic!("{code} gave {v:?}"),
        Err(e) => e,
    }
}

// ---------------------------------------------------------------------------------------------
// An OEM reader from the standard's rules (not from the writer's code)

/// A calendar epoch `YYYY-MM-DDThh:mm:ss[.d...]` or `YYYY-DDDThh:mm:ss[.d...]` (502.0-B-2
/// 7.5.10) as (days since 1970-01-01, seconds of the day).
fn kvn_epoch(s: &str) -> (i64, f64) {
    let (date, time) = s.split_once('T').unwrap_or_else(|| panic!("epoch without T: {s}"));
    let parts: Vec<&str> = date.split('-').collect();
    let (y, doy): (i64, i64) = match parts[..] {
        [y, m, d] => {
            let (y, m, d): (i64, i64, i64) =
                (y.parse().unwrap(), m.parse().unwrap(), d.parse().unwrap());
            assert!((1..=12).contains(&m) && (1..=31).contains(&d), "date {s}");
            let leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
            let lengths = [31, if leap { 29 } else { 28 }, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31];
            (y, lengths[..(m - 1) as usize].iter().sum::<i64>() + d)
        }
        [y, doy] => (y.parse().unwrap(), doy.parse().unwrap()),
        _ => panic!("epoch date {s}"),
    };
    assert_eq!(parts[0].len(), 4, "four-digit year: {s}");
    let days_before_year: i64 = (1970..y)
        .map(|yy| if (yy % 4 == 0 && yy % 100 != 0) || yy % 400 == 0 { 366 } else { 365 })
        .sum();
    let hms: Vec<&str> = time.split(':').collect();
    assert_eq!(hms.len(), 3, "hh:mm:ss in {s}");
    assert!(hms[0].len() == 2 && hms[1].len() == 2 && hms[2].len() >= 2, "{s}");
    let (h, mi): (f64, f64) = (hms[0].parse().unwrap(), hms[1].parse().unwrap());
    let sec: f64 = hms[2].parse().unwrap();
    assert!(h < 24.0 && mi < 60.0 && sec < 61.0, "{s}");
    (days_before_year + doy - 1, h * 3600.0 + mi * 60.0 + sec)
}

/// Seconds from epoch `a` to epoch `b` (no leap second in between).
fn kvn_seconds(a: &str, b: &str) -> f64 {
    let ((da, sa), (db, sb)) = (kvn_epoch(a), kvn_epoch(b));
    (db - da) as f64 * 86400.0 + (sb - sa)
}

/// One parsed OEM segment.
#[derive(Debug)]
struct Oem {
    header: HashMap<String, String>,
    meta: HashMap<String, String>,
    meta_comments: Vec<String>,
    epochs: Vec<String>,
    states: Vec<[f64; 6]>,
}

/// Parse an OEM (one segment) by the KVN rules, asserting each of them.
fn read_oem(text: &str) -> Oem {
    let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty()).peekable();
    let keyword = |l: &str| -> (String, String) {
        let (k, v) = l.split_once('=').unwrap_or_else(|| panic!("not `KEYWORD = value`: {l}"));
        let k = k.trim();
        assert!(
            !k.is_empty()
                && k.chars().all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_'),
            "keyword {k:?}"
        );
        assert!(!v.trim().is_empty(), "empty value of {k}");
        (k.to_string(), v.trim().to_string())
    };
    let first = lines.next().expect("an OEM has lines");
    assert_eq!(keyword(first), ("CCSDS_OEM_VERS".into(), "2.0".into()), "first line");
    let mut header = HashMap::new();
    while let Some(l) = lines.next_if(|l| *l != "META_START") {
        if l.starts_with("COMMENT") {
            continue;
        }
        let (k, v) = keyword(l);
        assert!(
            ["CREATION_DATE", "ORIGINATOR", "MESSAGE_ID"].contains(&k.as_str()),
            "header keyword {k}"
        );
        header.insert(k, v);
    }
    for k in ["CREATION_DATE", "ORIGINATOR"] {
        assert!(header.contains_key(k), "header without {k}");
    }
    kvn_epoch(&header["CREATION_DATE"]);
    assert_eq!(lines.next(), Some("META_START"));
    let (mut meta, mut meta_comments) = (HashMap::new(), Vec::new());
    for l in lines.by_ref() {
        if l == "META_STOP" {
            break;
        }
        if let Some(c) = l.strip_prefix("COMMENT") {
            // Metadata comments come first (502.0-B-2 7.8.4).
            assert!(meta.is_empty(), "COMMENT after a metadata keyword: {l}");
            meta_comments.push(c.trim().to_string());
            continue;
        }
        let (k, v) = keyword(l);
        assert!(meta.insert(k.clone(), v).is_none(), "{k} twice");
    }
    for k in [
        "OBJECT_NAME",
        "OBJECT_ID",
        "CENTER_NAME",
        "REF_FRAME",
        "TIME_SYSTEM",
        "START_TIME",
        "STOP_TIME",
    ] {
        assert!(meta.contains_key(k), "metadata without {k}");
    }
    let systems =
        ["UTC", "TAI", "TT", "TDB", "GPS", "TCB", "TCG", "UT1", "ET", "GMST", "MET", "MRT", "SCLK"];
    assert!(systems.contains(&meta["TIME_SYSTEM"].as_str()), "TIME_SYSTEM {}", meta["TIME_SYSTEM"]);
    let (mut epochs, mut states) = (Vec::new(), Vec::new());
    for l in lines {
        assert!(!l.starts_with("COMMENT") || epochs.is_empty(), "data COMMENT after data: {l}");
        if l.starts_with("COMMENT") {
            continue;
        }
        let tokens: Vec<&str> = l.split_whitespace().collect();
        assert!(
            tokens.len() == 7 || tokens.len() == 10,
            "data line of {} tokens: {l}",
            tokens.len()
        );
        kvn_epoch(tokens[0]);
        let mut x = [0.0; 6];
        for k in 0..6 {
            x[k] =
                tokens[k + 1].parse().unwrap_or_else(|_| panic!("not a number: {}", tokens[k + 1]));
        }
        epochs.push(tokens[0].to_string());
        states.push(x);
    }
    assert!(!epochs.is_empty(), "no data lines");
    for w in epochs.windows(2) {
        assert!(kvn_seconds(&w[0], &w[1]) > 0.0, "epochs not increasing: {} {}", w[0], w[1]);
    }
    assert!(
        kvn_seconds(&meta["START_TIME"], &epochs[0]).abs() < 1e-9,
        "START_TIME is not the first epoch"
    );
    assert!(
        kvn_seconds(&epochs[epochs.len() - 1], &meta["STOP_TIME"]).abs() < 1e-9,
        "STOP_TIME is not the last epoch"
    );
    Oem { header, meta, meta_comments, epochs, states }
}

fn read(path: PathBuf) -> String {
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

// ---------------------------------------------------------------------------------------------
// OEM

const TABLE1: &str = "let chief = kepler(#{ a: 8600.0, e: 0.2, i: deg(25.0), raan: 0.0, \
    argp: deg(270.001), f: deg(90.0), epoch: epoch(\"2027-03-01T12:00:00 UTC\") });\n\
    let delta = #{ da: 0.0, de: 0.0002, di: deg(0.02), draan: 0.0, dargp: 0.0, df: deg(0.003) };\n\
    let x0 = chief.deputy(delta);\n\
    let eph = chief.ephemerides(x0, #{ to: chief.period, points: 101 });\n";

/// The Table 1 chief and deputy, propagated here by the core (the same truth as the binding).
fn table1_tracks() -> relmo::astro::kepler::chief::Tracks {
    let chief = KeplerChief::of_body(&table1_chief(), EARTH, false).unwrap();
    let x0 = deputy_lvlh_at_epoch(&chief.gravity, &chief.elements, &table1_delta()).unwrap();
    chief.tracks(&x0, 0.0, chief.period(), 101).unwrap()
}

#[test]
fn oem_of_a_kepler_chief_deputy_and_relative_motion_reads_back() {
    let dir = scratch("oem");
    let relmo = engine(&dir);
    run(
        &relmo,
        &format!(
            "{TABLE1}write_oem(eph.chief, \"chief\", #{{ object_name: \"CHIEF\", object_id: \"2027-001A\" }});\n\
             write_oem(eph.deputy, \"deputy.oem\", #{{ object_name: \"DEPUTY\", object_id: \"2027-001B\" }});\n\
             write_oem(eph.relative, \"sub/relative\", #{{ object_name: \"DEPUTY\", object_id: \"2027-001B\", center: \"CHIEF\" }});"
        ),
    );
    let tracks = table1_tracks();
    for (file, states, frame, center) in [
        ("chief.oem", &tracks.chief, "EME2000", "EARTH"),
        ("deputy.oem", &tracks.deputy, "EME2000", "EARTH"),
        ("sub/relative.oem", &tracks.relative, "RELMO_LVLH", "CHIEF"),
    ] {
        let oem = read_oem(&read(dir.join(file)));
        assert_eq!(oem.meta["REF_FRAME"], frame, "{file}");
        assert_eq!(oem.meta["CENTER_NAME"], center, "{file}");
        assert_eq!(oem.meta["TIME_SYSTEM"], "UTC");
        assert_eq!(oem.header["ORIGINATOR"], "relmo");
        assert_eq!(oem.meta["START_TIME"], "2027-03-01T12:00:00.000000000");
        assert_eq!(oem.states.len(), 101);
        // The frame is stated: a non-standard one says so.
        let comments = oem.meta_comments.join(" ");
        assert_eq!(comments.contains("not a CCSDS"), frame != "EME2000", "{file}: {comments}");
        if frame == "RELMO_LVLH" {
            assert!(
                comments.contains("x radial outward") && comments.contains("angular momentum"),
                "{comments}"
            );
        }
        // Full precision: the numbers are the propagated states, bit for bit; the epochs are
        // the sample times to hifitime's nanosecond.
        for (k, x) in oem.states.iter().enumerate() {
            for i in 0..6 {
                assert_eq!(x[i], states[k][i], "{file} line {k} component {i}");
            }
            let t = kvn_seconds(&oem.epochs[0], &oem.epochs[k]);
            assert!(
                (t - tracks.times[k]).abs() < 2e-9,
                "{file} epoch {k}: {t} vs {}",
                tracks.times[k]
            );
        }
    }
    // The deputy is about 0.74 km from the chief (Table 1), in inertial space as in LVLH.
    let d = (tracks.deputy[0] - tracks.chief[0]).fixed_rows::<3>(0).norm();
    assert_rel(d, tracks.relative[0].fixed_rows::<3>(0).norm(), 1e-9);
}

#[test]
fn oem_of_the_nrho_is_dimensional_in_the_stated_rotating_frame() {
    let dir = scratch("oem-nrho");
    let relmo = engine(&dir);
    let extremes: rhai::Array = eval(
        &relmo,
        "let em = cr3bp(\"earth-moon\");\n\
         let nrho = em.halo(#{ l: 2, branch: \"south\", period: days(29.530589 / 4.5) });\n\
         let e = nrho.ephemeris(#{ points: 50, epoch: \"2027-03-01T12:00:00 TDB\" });\n\
         write_oem(e, \"nrho\", #{ object_name: \"NRHO\", object_id: \"N1\" });\n\
         write_csv(e, \"nrho\"); write_json(e, \"nrho\");\n\
         [nrho.perilune, nrho.apolune]",
    )
    .cast();
    let (perilune, apolune) = (extremes[0].as_float().unwrap(), extremes[1].as_float().unwrap());
    let oem = read_oem(&read(dir.join("nrho.oem")));
    assert_eq!(oem.meta["TIME_SYSTEM"], "TDB");
    assert_eq!(oem.meta["REF_FRAME"], "RELMO_CR3BP_ROTATING");
    assert_eq!(oem.meta["CENTER_NAME"], "EARTH-MOON BARYCENTER");
    let comments = oem.meta_comments.join(" ");
    assert!(comments.contains("not a CCSDS") && comments.contains("LU = 384400 km"), "{comments}");
    // The CSV holds the same samples nondimensional: OEM = CSV * (LU, LU/TU), t * TU.
    let (lu, tu) = (384400.0, 375190.25);
    let mut csv = csv::Reader::from_path(dir.join("nrho.csv")).unwrap();
    let header: Vec<String> = csv.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(header, ["t_tu", "x_lu", "y_lu", "z_lu", "vx_lu_tu", "vy_lu_tu", "vz_lu_tu"]);
    let rows: Vec<Vec<f64>> =
        csv.records().map(|r| r.unwrap().iter().map(|c| c.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 50);
    for (k, row) in rows.iter().enumerate() {
        let t = kvn_seconds(&oem.epochs[0], &oem.epochs[k]);
        assert!((t - row[0] * tu).abs() < 2e-9 * tu.max(t), "epoch {k}");
        for i in 0..3 {
            assert_rel(oem.states[k][i], row[i + 1] * lu, 1e-15);
            assert_rel(oem.states[k][i + 3], row[i + 4] * (lu / tu), 1e-15);
        }
    }
    // Distances to the Moon from the file alone: the epoch is the apolune (~71000 km), and no
    // sample comes closer than the perilune.
    let moon = lu * (1.0 - 0.012150585609624);
    let r: Vec<f64> = oem
        .states
        .iter()
        .map(|x| ((x[0] - moon).powi(2) + x[1] * x[1] + x[2] * x[2]).sqrt())
        .collect();
    let lo = r.iter().copied().fold(f64::MAX, f64::min);
    assert_rel(r[0], apolune, 1e-6);
    assert!(lo >= perilune * (1.0 - 1e-9) && apolune > 60_000.0, "{lo} {perilune} {apolune}");
    let json: serde_json::Value = serde_json::from_str(&read(dir.join("nrho.json"))).unwrap();
    assert_eq!(json["units"]["t"], "TU");
    assert_eq!(json["frame"], "CR3BP rotating (barycentric)");
    assert_eq!(json["epoch"], "2027-03-01T12:00:00 TDB");
    assert_eq!(json["lu_km"], lu);
    assert_eq!(json["states"][7][2].as_f64().unwrap(), rows[7][3]);
}

// ---------------------------------------------------------------------------------------------
// CSV and JSON

/// The numpy `genfromtxt(names=True)` view: the first line is the names, no comment lines,
/// every other line numbers only.
fn assert_numpy_readable(text: &str) {
    let mut lines = text.lines();
    let names: Vec<&str> = lines.next().expect("a header").split(',').collect();
    for n in &names {
        assert!(
            n.chars().next().is_some_and(|c| c.is_ascii_lowercase())
                && n.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_'),
            "column name {n:?}"
        );
    }
    for l in lines {
        assert!(!l.starts_with('#'), "comment line {l}");
        let cells: Vec<&str> = l.split(',').collect();
        assert_eq!(cells.len(), names.len(), "{l}");
        assert!(cells.iter().all(|c| c.parse::<f64>().is_ok()), "{l}");
    }
}

#[test]
fn ephemeris_csv_and_json_hold_the_propagated_states_at_full_precision() {
    let dir = scratch("csv");
    let relmo = engine(&dir);
    run(&relmo, &format!("{TABLE1}write_csv(eph.relative, \"rel\"); write_json(eph.relative, \"rel\"); write_csv(eph.chief, \"chief.csv\");"));
    let tracks = table1_tracks();
    let text = read(dir.join("rel.csv"));
    assert_numpy_readable(&text);
    let mut csv = csv::Reader::from_reader(text.as_bytes());
    let header: Vec<String> = csv.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(header, ["t_s", "x_km", "y_km", "z_km", "vx_km_s", "vy_km_s", "vz_km_s"]);
    let rows: Vec<Vec<f64>> =
        csv.records().map(|r| r.unwrap().iter().map(|c| c.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), tracks.times.len());
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row[0], tracks.times[k]);
        for i in 0..6 {
            assert_eq!(row[i + 1], tracks.relative[k][i], "row {k} column {i}");
        }
    }
    let json: serde_json::Value = serde_json::from_str(&read(dir.join("rel.json"))).unwrap();
    assert_eq!(
        json["units"],
        serde_json::json!({ "t": "s", "position": "km", "velocity": "km/s" })
    );
    assert_eq!(json["frame"], "LVLH");
    assert_eq!(json["epoch"], "2027-03-01T12:00:00 UTC");
    assert_eq!(json["time_scale"], "UTC");
    for k in [0, 50, 100] {
        assert_eq!(json["t"][k].as_f64().unwrap(), tracks.times[k]);
        for i in 0..6 {
            assert_eq!(json["states"][k][i].as_f64().unwrap(), tracks.relative[k][i]);
        }
    }
    let chief = read(dir.join("chief.csv"));
    assert_numpy_readable(&chief);
    let second: Vec<f64> =
        chief.lines().nth(1).unwrap().split(',').map(|c| c.parse().unwrap()).collect();
    assert_eq!(second[1..], tracks.chief[0].as_slice()[..]);
}

#[test]
fn families_arrays_of_maps_and_histories_are_tidy_tables() {
    let dir = scratch("tables");
    let relmo = engine(&dir);
    run(
        &relmo,
        "let f = cr3bp(\"earth-moon\").family(\"lyapunov\", #{ l: 1, max_members: 12 });\n\
         write_csv(f, \"family\"); write_json(f, \"family\");\n\
         let rows = []; for k in 0..5 { rows.push(#{ t_s: k * 0.1, dv_mps: 1.0 / (k + 3), burn: k, ok: k < 3 }); }\n\
         write_csv(rows, \"rows\", [\"t_s\", \"dv_mps\", \"burn\", \"ok\"]);\n\
         write_json(rows, \"rows\", #{ units: #{ t: \"s\", dv: \"m/s\" }, frame: \"LVLH\" });\n\
         let chief = kepler(#{ a: 8600.0, e: 0.2, i: deg(25.0), argp: deg(270.001), f: deg(90.0) });\n\
         let h = chief.osculating([0.1, 0.2, 0.0, 0.0, 0.0, 0.0], #{ j2: true, orbits: 1, points: 30 });\n\
         h.write_csv(\"history\"); h.write_json(\"history\");",
    );
    let fam = read(dir.join("family.csv"));
    assert_numpy_readable(&fam);
    assert!(
        fam.starts_with("index,period_tu,period_days,jacobi,x0_lu,y0_lu,z0_lu,vx0_lu_tu,"),
        "{fam}"
    );
    let json: serde_json::Value = serde_json::from_str(&read(dir.join("family.json"))).unwrap();
    assert_eq!(json["units"]["t"], "TU");
    assert_eq!(json["frame"], "CR3BP rotating (barycentric)");
    let n = fam.lines().count() - 1;
    assert_eq!(json["rows"].as_array().unwrap().len(), n);
    // The CSV's numbers and the JSON's are the same f64.
    let row3: Vec<f64> =
        fam.lines().nth(4).unwrap().split(',').map(|c| c.parse().unwrap()).collect();
    for (i, x) in row3.iter().enumerate() {
        assert_eq!(json["rows"][3][i].as_f64().unwrap(), *x);
    }
    // Jacobi constant of each member's epoch state, from the file alone (mu of earth-moon).
    let mu: f64 = json["system"]["mu"].as_f64().unwrap();
    let x = &row3[4..10];
    let (r1, r2) = (
        ((x[0] + mu).powi(2) + x[1] * x[1] + x[2] * x[2]).sqrt(),
        ((x[0] - 1.0 + mu).powi(2) + x[1] * x[1] + x[2] * x[2]).sqrt(),
    );
    let c = x[0] * x[0] + x[1] * x[1] + 2.0 * (1.0 - mu) / r1 + 2.0 * mu / r2
        - (x[3] * x[3] + x[4] * x[4] + x[5] * x[5]);
    assert_rel(c, row3[3], 1e-12);

    let rows = read(dir.join("rows.csv"));
    assert_numpy_readable(&rows);
    let mut csv = csv::Reader::from_reader(rows.as_bytes());
    assert_eq!(csv.headers().unwrap().iter().collect::<Vec<_>>(), ["t_s", "dv_mps", "burn", "ok"]);
    let recs: Vec<csv::StringRecord> = csv.records().map(Result::unwrap).collect();
    assert_eq!(recs[2][1].parse::<f64>().unwrap(), 1.0 / 5.0);
    assert_eq!(recs[1][0].parse::<f64>().unwrap(), 0.1);
    assert_eq!((&recs[4][2], &recs[4][3], &recs[0][3]), ("4", "0", "1"));
    let json: serde_json::Value = serde_json::from_str(&read(dir.join("rows.json"))).unwrap();
    assert_eq!(json["units"]["dv"], "m/s");
    assert_eq!(json["data"][2]["dv_mps"].as_f64().unwrap(), 1.0 / 5.0);

    let hist = read(dir.join("history.csv"));
    assert_numpy_readable(&hist);
    assert!(
        hist.starts_with("t_s,c1_km,c2_km,c3_km,c4_km,c5_km,c6_km,x_km,y_km,z_km,xdot_km_s,"),
        "{hist}"
    );
    let json: serde_json::Value = serde_json::from_str(&read(dir.join("history.json"))).unwrap();
    assert_eq!(json["units"]["t"], "s");
    assert_eq!(json["frame"], "LVLH");
    let first: Vec<f64> =
        hist.lines().nth(1).unwrap().split(',').map(|c| c.parse().unwrap()).collect();
    assert_eq!(first[1], json["constants"][0][0].as_f64().unwrap());
    assert_eq!(first[7], json["states"][0][0].as_f64().unwrap());
    assert_rel(first[7], 0.1, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Epochs

#[test]
fn epochs_are_hifitime_calendar_dates_with_their_scale() {
    let dir = scratch("epoch");
    let relmo = engine(&dir);
    let f = |code: &str| eval(&relmo, code).as_float().unwrap();
    let s = |code: &str| eval(&relmo, code).into_string().unwrap();
    // UTC - TDB of the same reading: 37 leap seconds + 32.184 s (TT - TAI) + TDB - TT (|.| < 1.7
    // ms); in 2027 the leap seconds are still 37.
    let d = f("epoch(\"2027-03-01T12:00:00 UTC\") - epoch(\"2027-03-01T12:00:00 TDB\")");
    assert!((d - 69.184).abs() < 1.7e-3, "{d}");
    assert_eq!(
        f("epoch(\"2027-03-01T12:00:00 TT\") - epoch(\"2027-03-01T12:00:00 TAI\")"),
        -32.184
    );
    assert_eq!(f("epoch(\"2027-03-01T12:00:00 UTC\").leap_seconds"), 37.0);
    assert_eq!(f("epoch(\"2016-06-01T00:00:00 UTC\").leap_seconds"), 36.0);
    // Elapsed seconds count the leap second of 2016-12-31: 120 s after 23:59:00 is 00:00:59.
    assert_eq!(
        s("(epoch(\"2016-12-31T23:59:00 UTC\") + 120).to_string()"),
        "2017-01-01T00:00:59 UTC"
    );
    assert_eq!(
        s("(epoch(\"2026-12-31T23:59:00 UTC\") + 120.0).to_string()"),
        "2027-01-01T00:01:00 UTC"
    );
    assert_eq!(
        f("epoch(\"2017-01-01T00:00:00 UTC\") - epoch(\"2016-12-31T00:00:00 UTC\")"),
        86401.0
    );
    // A TDB epoch steps in TDB seconds; the text reads back.
    assert_eq!(
        s("(epoch(\"2027-03-01 12:00:00.25 tdb\") + 86400).to_string()"),
        "2027-03-02T12:00:00.25 TDB"
    );
    let tdb = s("epoch(\"2027-03-01T12:00:00 UTC\").in_scale(\"TDB\").to_string()");
    assert!(tdb.starts_with("2027-03-01T12:01:09.18") && tdb.ends_with(" TDB"), "{tdb}");
    let back = f(&format!("epoch(\"{tdb}\") - epoch(\"2027-03-01T12:00:00 UTC\")"));
    assert!(back.abs() < 1e-9, "{back}");
    // A chief carries its epoch; its times stay seconds from it.
    let chief = s(
        "kepler(#{ a: 7000.0, e: 0.01, i: 0.5, epoch: \"2027-03-01T12:00:00 TDB\" }).to_string()",
    );
    assert!(chief.ends_with("; epoch 2027-03-01T12:00:00 TDB"), "{chief}");
    assert_eq!(s("kepler(#{ a: 7000.0, e: 0.01, i: 0.5 }).with_epoch(epoch(\"2030-01-01T00:00:00 UTC\")).epoch.to_string()"), "2030-01-01T00:00:00 UTC");
}

// ---------------------------------------------------------------------------------------------
// JPL catalogue

fn data_file(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name)
}

/// Run `script` from a scratch folder holding `files` (name, text); the value or the error.
fn run_with(files: &[(&str, &str)], script: &str) -> Result<rhai::Dynamic, ScriptError> {
    let dir = scratch("jpl");
    for (name, text) in files {
        std::fs::write(dir.join(name), text).unwrap();
    }
    std::fs::write(dir.join("s.rhai"), script).unwrap();
    engine(&dir.join("out")).run_file(&dir.join("s.rhai"))
}

#[test]
fn jpl_catalogue_rows_become_corrected_orbits_with_their_published_values() {
    let text = read(data_file("jpl_earth_moon_l1_halo_north.json"));
    let v = run_with(
        &[("halo.json", &text)],
        "let os = jpl_orbits(\"halo.json\");\n\
         os.map(|o| #{ system: o.system.name, label: o.label, t: o.period, c: o.jacobi, nu: o.stability, \
         pt: o.published.period, pc: o.published.jacobi, ps: o.published.stability, closure: o.closure, \
         x0: o.state0[0], px0: o.published.state[0] })",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let rows: rhai::Array = v.cast();
    let published: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(rows.len(), 4);
    for (k, row) in rows.iter().enumerate() {
        let m = row.read_lock::<rhai::Map>().unwrap();
        let g = |key: &str| m[key].as_float().unwrap();
        let p = |i: usize| published["data"][k][i].as_str().unwrap().parse::<f64>().unwrap();
        // The JPL system is recognised by its mass ratio and units.
        assert_eq!(m["system"].clone().into_string().unwrap(), "earth-moon-jpl");
        assert!(m["label"].clone().into_string().unwrap().starts_with("custom"), "row {k}");
        assert_eq!((g("pt"), g("pc"), g("ps"), g("px0")), (p(7), p(6), p(8), p(0)));
        // Corrected at the published period: the states move by no more than the catalogue's
        // own closure error, the Jacobi constant agrees to 1e-9 and the stability index (the
        // larger |nu|) to 1e-4 relative (it grows like lambda ~ 2200).
        assert!(g("closure") < 1e-10, "row {k}");
        assert_eq!(g("t"), p(7));
        assert!((g("x0") - p(0)).abs() < 1e-8, "row {k}: x0 {} vs {}", g("x0"), p(0));
        assert!((g("c") - p(6)).abs() < 1e-9, "row {k}: C {} vs {}", g("c"), p(6));
        let nu: rhai::Array = m["nu"].clone().cast();
        let nu_max = nu.iter().map(|n| n.as_float().unwrap().abs()).fold(0.0, f64::max);
        assert_rel(nu_max, p(8), 1e-4);
    }
}

#[test]
fn files_not_in_the_jpl_format_are_refused_naming_the_field_and_row() {
    let good = read(data_file("jpl_earth_moon_l1_halo_north.json"));
    let refused = |text: &str| -> String {
        match run_with(&[("c.json", text)], "jpl_orbits(\"c.json\")") {
            Ok(v) => panic!("accepted: {v:?}"),
            Err(e) => e.to_string(),
        }
    };
    let e = refused(&good.replace("\"mass_ratio\"", "\"massratio\""));
    assert!(e.contains("system.mass_ratio: missing"), "{e}");
    let e = refused(&good.replace("\"2.7457245134756847\"", "\"two\""));
    assert!(e.contains("data row 1 (period): expected a number, got \"two\""), "{e}");
    let e = refused(&good.replace("\"stability\"\n", "\"stab\"\n"));
    assert!(e.contains("fields: no column \"stability\""), "{e}");
    let e = refused(&good.replace("\"count\": \"4\"", "\"count\": \"5\""));
    assert!(e.contains("count: 5 but data has 4 rows"), "{e}");
    let e = refused("{ \"signature\": { \"source\": \"NASA/JPL Three-Body Periodic Orbits API\" },\n  \"system\": [1, 2] }");
    assert!(e.contains("system: missing or not an object"), "{e}");
    let e = refused("{\n  \"a\": 1,\n  oops\n}");
    assert!(e.contains("line 3") && e.contains("not JSON"), "{e}");
    let e = refused("{ \"signature\": { \"source\": \"JPL SBDB API\" } }");
    assert!(e.contains("signature.source"), "{e}");
    let e = refused("{}");
    assert!(e.contains("signature: missing"), "{e}");
    // The path rules of import: nothing outside the script's folder.
    for name in ["../c.json", "/etc/passwd", "sub/../../c.json"] {
        let e = run_with(&[], &format!("jpl_orbits(\"{name}\")")).unwrap_err().to_string();
        assert!(e.contains("refused"), "{name}: {e}");
    }
    let e = run_with(&[], "jpl_orbits(\"missing.json\")").unwrap_err().to_string();
    assert!(e.contains("cannot read"), "{e}");
}

// ---------------------------------------------------------------------------------------------
// Bad inputs

#[test]
fn bad_epochs_and_empty_or_epochless_trajectories_are_refused() {
    let e = error("epoch(\"2027-03-01T12:00:00 XYZ\")");
    assert!(
        e.message.contains("unknown time scale \"XYZ\" (known: UTC, TAI, TT, TDB, GPS)"),
        "{e}"
    );
    let e = error("epoch(\"next tuesday UTC\")");
    assert!(e.message.contains("not YYYY-MM-DDThh:mm:ss"), "{e}");
    let e = error("epoch(\"2027-02-30T12:00:00 UTC\")");
    assert!(e.message.contains("not a calendar date"), "{e}");
    let e = error("epoch(\"2027-03-01T12:00:00\")");
    assert!(e.message.contains("no time scale"), "{e}");
    let e = error("kepler(#{ a: 7000.0, e: 0.0, i: 0.0, epoch: \"yesterday\" })");
    assert!(e.message.contains("option `epoch`"), "{e}");
    assert_eq!(e.line, Some(1));
    let e = error("kepler(#{ a: 7000.0, e: 0.0, i: 0.0, epoch: 3 })");
    assert!(e.message.contains("expected an Epoch"), "{e}");
    // An OEM needs an epoch and data.
    let e = error("let c = kepler(#{ a: 7000.0, e: 0.0, i: 0.0 });\nwrite_oem(c.ephemeris(#{ to: 100.0, points: 3 }), \"x\")");
    assert!(e.message.contains("has no epoch"), "{e}");
    assert_eq!(e.line, Some(2));
    let e = error("write_csv([], \"x\")");
    assert!(e.message.contains("empty"), "{e}");
    let e = error("write_csv([#{ a: 1 }, #{ b: 2 }], \"x\")");
    assert!(e.message.contains("row 1"), "{e}");
    let e = error("write_json(#{ x: 1.0 / 0.0 }, \"x\")");
    assert!(e.message.contains("value.x = inf"), "{e}");
    let e = error("let c = kepler(#{ a: 7000.0, e: 0.0, i: 0.0, epoch: \"2027-03-01T12:00:00 UTC\" });\nwrite_oem(c.ephemeris(#{ to: 100.0, points: 3 }), \"../x\")");
    assert!(e.message.contains("`..` is refused"), "{e}");
    let e = error("let c = kepler(#{ a: 7000.0, e: 0.0, i: 0.0, epoch: \"2027-03-01T12:00:00 UTC\" });\nwrite_oem(c.ephemeris(#{ to: 100.0 }), \"x\", #{ object_name: \"A\\nB\" })");
    assert!(e.message.contains("OBJECT_NAME") && e.message.contains("control characters"), "{e}");
    // The writer itself refuses an empty trajectory (no script builds one).
    use relmo::export::ephemeris::{Ephemeris, Frame};
    use relmo::export::oem::{oem, OemError, OemMeta};
    let empty = Ephemeris {
        object: "x".into(),
        times: vec![],
        states: vec![],
        units: relmo::export::Units::KEPLER,
        frame: Frame::Lvlh { chief: "C".into() },
        epoch: Some(relmo::export::epoch::parse("2027-03-01T12:00:00 UTC").unwrap()),
    };
    let meta = OemMeta {
        object_name: "X".into(),
        object_id: "X".into(),
        center_name: None,
        ref_frame: None,
        originator: "relmo".into(),
        creation: empty.epoch.unwrap(),
        epoch: None,
        comments: vec![],
    };
    let err = oem(&empty, &meta).unwrap_err();
    assert_eq!(err, OemError::Empty);
    assert!(err.to_string().contains("empty"), "{err}");
}
