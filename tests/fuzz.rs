//! A fuzzer of the whole script surface (issue 14, item 5): every function the engine
//! registers, taken from its own metadata (the source of `relmo doc`), called with arguments
//! drawn from a pool of edge values and of valid objects; random lines into a REPL session,
//! in process and through the `relmo` binary's piped REPL; random scripts from a small
//! grammar. Each call runs under a small operation budget and a wall-clock watchdog.
//!
//! A failure is a panic (an "internal error"), an abort or signal (the test binary or the
//! REPL process dies; the journal file names the call), a call past its time budget, a
//! non-finite number in a result, or a non-finite argument accepted into a numeric result.
//!
//! The run is deterministic for a seed. `cargo test --release` runs a fixed seed (a few
//! thousand calls in a few seconds); a longer run is
//! `RELMO_FUZZ_SCALE=100 RELMO_FUZZ_SEED=$RANDOM cargo test --release --test all fuzz:: -- --nocapture`
//! (the README's "Fuzzing" section). The generator is `fastrand` (a small, seedable PRNG; no
//! statistical quality is needed, only reproducibility).

use relmo::astro::interrupt::Flag;
use relmo::script::convert::{Matrix, Vector};
use relmo::script::errors::Cause;
use relmo::script::modes::ModalConstants;
use relmo::script::{Relmo, Settings};
use rhai::{Array, Dynamic, Map, Scope, AST};
use std::collections::HashMap;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// The objects every run starts from: at least one valid value of each script type, so
/// that methods are reached (a failure's reproducer is this text plus its call).
const SETUP: &str = r#"
let ch = kepler(#{ a: 8600.0, e: 0.2, i: deg(25), argp: deg(270.001), f: deg(90) });
let ch0 = kepler(#{ a: 7000.0, e: 0.0, i: deg(45) });
let chj2 = kepler(#{ a: 7000.0, e: 0.01, i: deg(50), f: 0.3, j2: true });
let m = ch.modes();
let mc = ch.modes("cartesian", #{ normalize: false });
let mcw = ch0.modes();
let x0 = ch.deputy(#{ de: 0.0002, di: deg(0.02), df: deg(0.003) });
let c0 = m.constants(x0);
let ct = [0.0, 0.0, 0.0, 0.0, 3.61, 0.0];
let em = cr3bp("earth-moon");
let se = cr3bp("sun-earth");
let halo = em.halo(#{ l: 2, branch: "north", period: days(9.504) });
let shalo = em.halo(#{ l: 2, branch: "south", period: days(14.47) });
let fam = em.family("halo", #{ l: 2, branch: "north" });
let om = halo.modes();
let g = shalo.geometric();
let es = g.nonsingular_elements([1e-6, 0, 0, 0, 1e-6, 0], 0.0);
let tr = g.shoot(#{ tof: 0.1 * g.period, from: #{ eps: 5.2e-5 },
    free: ["hdot", "epsdot", "thetadot"], guess: [0.0, (1.3e-5 - 5.2e-5) / (0.1 * g.period), 0.0],
    constraints: #{ h: 0.0, eps: 1.3e-5, epsdot: 0.0 } });
let p = m.plan_impulsive(c0, ct, #{ from: 1590.6, to: 12724.7, points: 40 });
let p2 = m.two_burn(c0, ct, 1000.0, 3000.0);
let hp = om.plan_impulsive([0, 0, 1e-6, 0, 0, 0], [1e-6, 0, 0, 0, 0, 0],
    #{ from: 0.0, to: 2.0, points: 10 });
let lq = m.lqr(c0, ct, #{ from: 0.0, to: ch.period, r: 1.0, samples: 50 });
let h = chj2.osculating(chj2.deputy(#{ di: 1e-4 }), #{ orbits: 2, points: 50 });
let err = ();
try { kepler(#{}); } catch (e) { err = e; }
"#;

/// Edge values by kind, as script source (evaluated once after [`SETUP`]; a source the
/// engine refuses is left out of the pool: that value cannot exist in a script).
const FLOATS: &[&str] = &[
    "(0.0/0.0)",
    "(1.0/0.0)",
    "(-1.0/0.0)",
    "0.0",
    "-0.0",
    "1e308",
    "-1e308",
    "1e-308",
    "5e-324",
    "1.0",
    "-1.0",
    "0.5",
    "2.0",
    "3.0",
    "7.0",
    "1e6",
    "-1e6",
    "1e-12",
    "1e300",
    "-1e300",
    "100.0",
    "1000.0",
    "1590.6",
    "0.1",
    "ch.period",
    "halo.period",
    "3.141592653589793",
    "1e15",
];
const INTS: &[&str] = &[
    "0",
    "1",
    "-1",
    "2",
    "3",
    "5",
    "6",
    "7",
    "10",
    "100",
    "1000000",
    "4294967296",
    "46341",
    "9223372036854775807",
    "(-9223372036854775807 - 1)",
    "-5",
    "400",
];
const STRINGS: &[&str] = &[
    r#""""#,
    r#""halo""#,
    r#""dro""#,
    r#""lyapunov""#,
    r#""north""#,
    r#""south""#,
    r#""earth-moon""#,
    r#""sun-earth""#,
    r#""spherical""#,
    r#""cartesian""#,
    r#""cw""#,
    r#""auto""#,
    r#""in-plane""#,
    r#""out-of-plane""#,
    r#""fuzz.svg""#,
    r#""fuzz.csv""#,
    r#""sub/fuzz.json""#,
    r#"".""#,
    r#""..""#,
    r#""/tmp/relmo-fuzz.svg""#,
    r#""\x01""#,
    r#""rotating""#,
    r#""lvlh""#,
    r#""fd""#,
    r#""stm""#,
    r#""moon""#,
    r#""earth""#,
    r#""3d""#,
    r#""xz""#,
    r#""grid""#,
    r#""dashed""#,
    r#""red""#,
    r#""halo.svg""#,
    r#""é€𝜇""#,
    r#""xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx""#,
];
const ARRAYS: &[&str] = &[
    "[]",
    "[1.0]",
    "[(0.0/0.0)]",
    "[1.0, 2.0]",
    "[1.0, 2.0, 3.0]",
    "[1, 0, 0, 0, 0, 0]",
    "[1e-4, 0, 0, 0, 1e-4, 0]",
    "[(0.0/0.0), 0, 0, 0, 0, 0]",
    "[0, 0, 0, (1.0/0.0), 0, 0]",
    "[1e308, 1e308, 1e308, 1e308, 1e308, 1e308]",
    "[1, 2, 3, 4, 5, 6, 7]",
    "[[1.0, 2.0], [3.0, 4.0]]",
    "[[1.0], [2.0, 3.0]]",
    r#"["a", "b"]"#,
    "[#{}]",
    "[c0, c0]",
    "[h]",
    "[h, h]",
    "[1000.0, 3000.0]",
    "[0.0, 1.0, 2.0]",
    "[1000.0, 1000.0]",
    "ct",
    "halo.state0.to_array()",
    "linspace(0.0, 100.0, 5000)",
    "[1, 3, 5, 6]",
    "[2, 3]",
    "[800, 600]",
    "[true]",
    "[[1, 0], [0, 1]]",
    "[1e-320]",
];
const VECS: &[&str] = &[
    "x0",
    "halo.state0",
    "zeros(6)",
    "zeros(0)",
    "zeros(3)",
    "vec([1.0, 2.0, 3.0])",
    "vec([1e-4, 0, 0, 0, 1e-4, 0])",
    "em.lpoint(1)",
    "vec([1e308, 1e308, 1e308, 1e308, 1e308, 1e308])",
    "{ let v = zeros(6); v[0] = 0.0/0.0; v }",
    "{ let v = zeros(6); v[5] = 1.0/0.0; v }",
    "vec([1.0, 0.0, 0.0])",
    "vec([1e-300, 1e-300])",
    "c0.to_vec()",
];
const MATS: &[&str] = &[
    "identity(6)",
    "identity(3)",
    "identity(0)",
    "identity(1)",
    "m.psi(0.0)",
    "mat([[1e155, 0], [0, 1e155]])",
    "mat([[1e-170, 0], [0, 1e-170]])",
    "{ let a = identity(6); a[0][5] = 0.0/0.0; a }",
    "{ let a = identity(6); a[2][2] = 1.0/0.0; a }",
    "mat([[1, 2], [2, 4]])",
    "mat([[1e-320]])",
    "identity(2) * 1e300",
    "mat([[1, 2, 3]])",
    "halo.monodromy()",
    "(identity(4) * 1e110)",
];
const CONSTANTS: &[&str] =
    &["c0", "m.constants([1e-4, 0, 0, 0, 1e-4, 0])", "om.constants([1e-6, 0, 0, 0, 0, 0])"];
const MAPS: &[&str] = &["#{}", "#{ zzz: 1 }", "#{ from: 0.0 }", "#{ points: 3 }"];
const BOOLS: &[&str] = &["true", "false"];
/// The setup's objects: (variable, script type).
const OBJECTS: &[&str] = &[
    "ch", "ch0", "chj2", "m", "mc", "mcw", "em", "se", "halo", "shalo", "fam", "om", "g", "es",
    "tr", "p", "p2", "hp", "lq", "h", "err",
];

/// Pool entries: the source that builds a value and the value.
#[derive(Clone)]
struct Value {
    source: String,
    value: Dynamic,
}

/// The kinds arguments are drawn from, by the declared parameter type.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
enum Kind {
    Float,
    Int,
    Str,
    Array,
    Vec,
    Mat,
    Constants,
    Map,
    Bool,
}

/// A registered function, from the engine's metadata.
#[derive(Clone, Debug)]
struct Function {
    /// The metadata name (`psi`, `get$period`, `index$get$`, `+`).
    name: String,
    /// Declared parameter types (`Modes`, `float`, `ModalConstants|Vec`, `&mut Vec`, `?`).
    params: Vec<String>,
}

impl Function {
    /// The call as script text over the variables a0, a1, ...
    fn code(&self) -> String {
        let args: Vec<String> = (0..self.params.len()).map(|i| format!("a{i}")).collect();
        self.code_with(&args)
    }

    /// The call as script text with `args` (expressions) as the arguments.
    fn code_with(&self, args: &[String]) -> String {
        let args: Vec<String> = args.iter().map(|a| format!("({a})")).collect();
        let n = self.name.as_str();
        if let Some(prop) = n.strip_prefix("get$") {
            return format!("{}.{prop}", args.first().map_or("()", String::as_str));
        }
        match (n, args.as_slice()) {
            ("index$get$", [a, i]) => return format!("{a}[{i}]"),
            // Assignment needs a variable: the call form of `code` (a0 is one).
            ("index$set$", [a, i, x]) => return format!("{a}[{i}] = {x}; {a}"),
            _ => {}
        }
        if !n.starts_with(|c: char| c.is_alphabetic() || c == '_') {
            return match args.as_slice() {
                [a] => format!("{n} {a}"),
                [a, b, ..] => format!("{a} {n} {b}"),
                [] => n.to_string(),
            };
        }
        format!("{n}({})", args.join(", "))
    }
}

/// Names rhai's own packages also define (operators, indexers, `len`, `to_string`): a call
/// with only plain values (numbers, strings, arrays, maps) reaches rhai's function, not
/// relmo's, so its result is not judged.
fn shared_name(name: &str) -> bool {
    matches!(name, "len" | "to_string" | "to_debug")
        || name.starts_with("index$")
        || !name.starts_with(|c: char| c.is_alphabetic() || c == '_')
}

/// Whether a value is of a relmo type (not a plain rhai value).
fn relmo_type(d: &Dynamic) -> bool {
    !(d.is_float()
        || d.is_int()
        || d.is_bool()
        || d.is_string()
        || d.is_array()
        || d.is_map()
        || d.is_unit()
        || d.is_char())
}

impl Function {
    /// Whether a call with `args` reaches relmo's function (see [`shared_name`]).
    fn ours(&self, args: &[Value]) -> bool {
        !shared_name(&self.name) || args.iter().any(|a| relmo_type(&a.value))
    }
}

/// The script functions and types of the engine, from `gen_fn_metadata_to_json`.
fn functions(relmo: &Relmo) -> Vec<Function> {
    let json = relmo.engine.gen_fn_metadata_to_json(false).expect("metadata");
    let value: serde_json::Value = serde_json::from_str(&json).expect("metadata is JSON");
    value["functions"]
        .as_array()
        .expect("a function list")
        .iter()
        .filter_map(|f| {
            let name = f["name"].as_str()?.to_string();
            let n = f["numParams"].as_u64()? as usize;
            let declared: Vec<String> = f["params"]
                .as_array()
                .map(|ps| {
                    ps.iter()
                        .map(|p| {
                            p["type"].as_str().unwrap_or("?").trim_start_matches("&mut ").into()
                        })
                        .collect()
                })
                .unwrap_or_default();
            let params = (0..n).map(|i| declared.get(i).cloned().unwrap_or("?".into())).collect();
            Some(Function { name, params })
        })
        .collect()
}

/// The first non-finite number in a value (independent of the library's own check, which
/// it tests): floats, `Vec`, `Mat`, `ModalConstants`, arrays and maps.
fn non_finite(d: &Dynamic) -> Option<f64> {
    if let Ok(x) = d.as_float() {
        return (!x.is_finite()).then_some(x);
    }
    if let Some(a) = d.read_lock::<Array>() {
        return a.iter().find_map(non_finite);
    }
    if let Some(m) = d.read_lock::<Map>() {
        return m.values().find_map(non_finite);
    }
    let slice = |xs: &[f64]| xs.iter().copied().find(|x| !x.is_finite());
    if let Some(v) = d.read_lock::<Vector>() {
        return slice(v.0.as_slice());
    }
    if let Some(m) = d.read_lock::<Matrix>() {
        return slice(m.0.as_slice());
    }
    d.read_lock::<ModalConstants>().and_then(|c| slice(c.c.as_slice()))
}

/// Whether a value holds any float (a numeric result).
fn has_float(d: &Dynamic) -> bool {
    if d.is_float() || d.is::<ModalConstants>() {
        return true;
    }
    if let Some(v) = d.read_lock::<Vector>() {
        return !v.0.is_empty();
    }
    if let Some(m) = d.read_lock::<Matrix>() {
        return !m.0.is_empty();
    }
    if let Some(a) = d.read_lock::<Array>() {
        return a.iter().any(has_float);
    }
    if let Some(m) = d.read_lock::<Map>() {
        return m.values().any(has_float);
    }
    false
}

/// Knobs of a run (environment: `RELMO_FUZZ_SEED`, `RELMO_FUZZ_SCALE`, and
/// `RELMO_FUZZ_SKIP=inverse,plot` to leave functions out while a finding is being fixed).
struct Plan {
    seed: u64,
    skip: Vec<String>,
    calls: usize,
    lines: usize,
    scripts: usize,
    piped_lines: usize,
}

impl Plan {
    fn from_env() -> Self {
        let var = |k: &str| std::env::var(k).ok().and_then(|v| v.parse::<u64>().ok());
        let scale = var("RELMO_FUZZ_SCALE").unwrap_or(1).max(1) as usize;
        Plan {
            seed: var("RELMO_FUZZ_SEED").unwrap_or(14),
            skip: std::env::var("RELMO_FUZZ_SKIP")
                .map(|s| s.split(',').map(|n| n.trim().to_string()).collect())
                .unwrap_or_default(),
            calls: 3000 * scale,
            lines: 400 * scale,
            scripts: 150 * scale,
            piped_lines: 300 * scale,
        }
    }
}

/// Wall-clock budget of one call: at `SOFT` the watchdog raises the engine's interrupt flag
/// (as Ctrl-C would); a call still running `GRACE` later has ignored it (a failure); at
/// `HARD` the watchdog prints the call and aborts the test (a hang cannot be unwound).
const SOFT: Duration = Duration::from_secs(3);
const GRACE: Duration = Duration::from_millis(1500);
const HARD: Duration = Duration::from_secs(60);
/// Operation budget of one call or script (the default is 5e8).
const MAX_OPERATIONS: u64 = 200_000;

/// The call in progress, shared with the watchdog.
#[derive(Default)]
struct Current {
    started: Option<Instant>,
    repro: String,
    interrupted: bool,
}

/// A failure: its class and a reproducer.
struct Finding {
    class: &'static str,
    function: String,
    repro: String,
    detail: String,
}

struct Fuzzer {
    relmo: Relmo,
    base: Scope<'static>,
    rng: fastrand::Rng,
    pool: HashMap<Kind, Vec<Value>>,
    objects: HashMap<String, Vec<Value>>,
    keys: HashMap<String, Vec<String>>,
    asts: HashMap<String, AST>,
    current: Arc<Mutex<Current>>,
    findings: Vec<Finding>,
    journal: PathBuf,
    calls: usize,
    ok: usize,
}

impl Fuzzer {
    fn new(seed: u64, out: &Path) -> Self {
        let settings = Settings {
            max_operations: MAX_OPERATIONS * 50,
            timeout: None,
            out_dir: out.into(),
            ..Settings::default()
        };
        let relmo = Relmo::new(settings);
        let mut base = Scope::new();
        let _ = relmo.eval("<setup>", &mut base, SETUP).unwrap_or_else(|e| panic!("setup: {e}"));
        let relmo = {
            // The setup ran with a generous budget; the calls get the small one.
            let mut r = relmo;
            r.engine.set_max_operations(MAX_OPERATIONS);
            r
        };
        let journal = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fuzz-current-call.rhai");
        let mut f = Fuzzer {
            relmo,
            base,
            rng: fastrand::Rng::with_seed(seed),
            pool: HashMap::new(),
            objects: HashMap::new(),
            keys: HashMap::new(),
            asts: HashMap::new(),
            current: Arc::new(Mutex::new(Current::default())),
            findings: Vec::new(),
            journal,
            calls: 0,
            ok: 0,
        };
        let kinds: [(Kind, &[&str]); 9] = [
            (Kind::Float, FLOATS),
            (Kind::Int, INTS),
            (Kind::Str, STRINGS),
            (Kind::Array, ARRAYS),
            (Kind::Vec, VECS),
            (Kind::Mat, MATS),
            (Kind::Constants, CONSTANTS),
            (Kind::Map, MAPS),
            (Kind::Bool, BOOLS),
        ];
        for (kind, sources) in kinds {
            let values = sources.iter().filter_map(|s| f.value_of(s)).collect();
            f.pool.insert(kind, values);
        }
        for name in OBJECTS {
            let v = f.value_of(name).unwrap_or_else(|| panic!("setup object {name}"));
            let ty = f.type_name(&v.value);
            f.objects.entry(ty).or_default().push(v);
        }
        f
    }

    fn value_of(&self, source: &str) -> Option<Value> {
        let mut scope = self.base.clone();
        let value = self.relmo.eval("<pool>", &mut scope, source).ok()?;
        Some(Value { source: source.to_string(), value })
    }

    fn type_name(&self, d: &Dynamic) -> String {
        self.relmo.engine.map_type_name(d.type_name()).to_string()
    }

    fn pick<'a>(&mut self, values: &'a [Value]) -> Option<&'a Value> {
        (!values.is_empty()).then(|| &values[self.rng.usize(..values.len())])
    }

    fn value_of_kind(&mut self, kind: Kind) -> Value {
        let values = self.pool[&kind].clone();
        self.pick(&values).cloned().expect("a non-empty pool")
    }

    /// Any value at all: a wrong type on purpose.
    fn anything(&mut self) -> Value {
        if self.rng.u8(..4) == 0 {
            let all: Vec<Value> = self.objects.values().flatten().cloned().collect();
            return self.pick(&all).cloned().expect("objects");
        }
        let kinds = [Kind::Float, Kind::Int, Kind::Str, Kind::Array, Kind::Vec, Kind::Map];
        let kind = kinds[self.rng.usize(..kinds.len())];
        self.value_of_kind(kind)
    }

    /// An argument for a parameter declared `ty`; `fname` is the function (for its map keys).
    fn argument(&mut self, ty: &str, fname: &str) -> Value {
        if self.rng.u8(..10) == 0 {
            return self.anything();
        }
        let alternatives: Vec<&str> = ty.split('|').map(str::trim).collect();
        let ty = alternatives[self.rng.usize(..alternatives.len())];
        let kind = match ty {
            "float" | "f64" | "FLOAT" => {
                Some(if self.rng.u8(..5) == 0 { Kind::Int } else { Kind::Float })
            }
            "int" | "i64" | "INT" => {
                Some(if self.rng.u8(..5) == 0 { Kind::Float } else { Kind::Int })
            }
            "string" | "&str" | "str" | "ImmutableString" => Some(Kind::Str),
            "array" | "Array" => Some(Kind::Array),
            "Vec" => Some(if self.rng.bool() { Kind::Vec } else { Kind::Array }),
            "Mat" => Some(Kind::Mat),
            "ModalConstants" => Some(Kind::Constants),
            "bool" => Some(Kind::Bool),
            "map" | "Map" => return self.options(fname),
            _ => None,
        };
        if let Some(kind) = kind {
            return self.value_of_kind(kind);
        }
        match self.objects.get(ty).cloned() {
            Some(values) => self.pick(&values).cloned().expect("objects"),
            None => self.anything(),
        }
    }

    /// An option map for `fname`: a random subset of its known keys (learned from its own
    /// "unknown option ... (known: ...)" message) with random values, sometimes an unknown key.
    fn options(&mut self, fname: &str) -> Value {
        let keys = self.keys.get(fname).cloned().unwrap_or_default();
        if keys.is_empty() || self.rng.u8(..8) == 0 {
            return match self.rng.u8(..3) {
                0 => Value { source: "#{ __fuzz_probe: 1 }".into(), value: probe_map() },
                _ => self.value_of_kind(Kind::Map),
            };
        }
        let mut map = Map::new();
        let mut parts = Vec::new();
        for k in keys {
            if self.rng.u8(..3) == 0 {
                continue;
            }
            let v = match self.rng.u8(..8) {
                0 => self.value_of_kind(Kind::Int),
                1 => self.value_of_kind(Kind::Str),
                2 => self.value_of_kind(Kind::Array),
                3 => self.value_of_kind(Kind::Bool),
                4 => self.anything(),
                _ => self.value_of_kind(Kind::Float),
            };
            parts.push(format!("{k}: {}", v.source));
            map.insert(k.as_str().into(), v.value);
        }
        if self.rng.u8(..10) == 0 {
            parts.push("zzz: 0".into());
            map.insert("zzz".into(), Dynamic::from_int(0));
        }
        Value { source: format!("#{{ {} }}", parts.join(", ")), value: Dynamic::from_map(map) }
    }

    /// Learn the option keys of `fname` from an unknown-option message.
    fn learn(&mut self, fname: &str, message: &str) {
        if self.keys.contains_key(fname) {
            return;
        }
        let Some(rest) = message.split("unknown option `__fuzz_probe` (known: ").nth(1) else {
            return;
        };
        let list = rest.split(')').next().unwrap_or_default();
        let keys: Vec<String> = list.split(',').map(|k| k.trim().to_string()).collect();
        if !keys.is_empty() {
            self.keys.insert(fname.to_string(), keys);
        }
    }

    fn ast(&mut self, code: &str) -> AST {
        if let Some(a) = self.asts.get(code) {
            return a.clone();
        }
        let a = self.relmo.compile("<fuzz>", code).unwrap_or_else(|e| panic!("{code}: {e}"));
        self.asts.insert(code.to_string(), a.clone());
        a
    }

    /// Run `code` in `scope` under the watchdog; `repro` is what to print if it hangs.
    fn run(
        &mut self,
        scope: &mut Scope<'static>,
        ast: &AST,
        repro: &str,
    ) -> (Result<Dynamic, relmo::script::ScriptError>, Duration, bool) {
        let _ = std::fs::write(&self.journal, repro);
        {
            let mut c = self.current.lock().unwrap();
            *c = Current {
                started: Some(Instant::now()),
                repro: repro.to_string(),
                interrupted: false,
            };
        }
        let start = Instant::now();
        let out = self.relmo.eval_ast("<fuzz>", scope, ast);
        let took = start.elapsed();
        let interrupted = {
            let mut c = self.current.lock().unwrap();
            c.started = None;
            c.interrupted
        };
        (out, took, interrupted)
    }

    fn record(&mut self, class: &'static str, function: &str, repro: &str, detail: String) {
        self.findings.push(Finding {
            class,
            function: function.to_string(),
            repro: repro.to_string(),
            detail,
        });
    }

    /// Judge an outcome common to calls, lines and scripts: panics and time.
    fn judge(
        &mut self,
        function: &str,
        repro: &str,
        out: &Result<Dynamic, relmo::script::ScriptError>,
        took: Duration,
        interrupted: bool,
    ) {
        if took > SOFT + GRACE {
            let how = if interrupted { "ignored the interrupt" } else { "no interrupt" };
            self.record("past its time budget", function, repro, format!("{took:.1?} ({how})"));
        }
        if let Err(e) = out {
            let internal =
                matches!(e.failure.as_deref().map(|f| &f.cause), Some(Cause::Internal(_)));
            if internal || e.message.contains("internal error") {
                self.record("panic (internal error)", function, repro, e.message.clone());
            }
        }
    }

    /// One call of `f` with drawn arguments.
    fn call(&mut self, f: &Function) {
        let args: Vec<Value> = f.params.iter().map(|t| self.argument(t, &f.name)).collect();
        let code = f.code();
        let ast = self.ast(&code);
        let mut scope = self.base.clone();
        let mut lets = String::new();
        for (i, a) in args.iter().enumerate() {
            scope.push_dynamic(format!("a{i}"), a.value.clone());
            let _ = writeln!(lets, "let a{i} = {};", a.source);
        }
        let repro = format!("{lets}{code}");
        let (out, took, interrupted) = self.run(&mut scope, &ast, &repro);
        self.calls += 1;
        self.judge(&f.name, &repro, &out, took, interrupted);
        match out {
            Ok(_) if !f.ours(&args) => self.ok += 1,
            Ok(v) => {
                self.ok += 1;
                if let Some(x) = non_finite(&v) {
                    self.record("non-finite result", &f.name, &repro, format!("{x}"));
                }
                // A NaN time, size or state that comes back as an ordinary number; a Mat or an
                // indexed container with a NaN elsewhere is read, not computed with.
                let indexer = f.name.starts_with("index$") || f.name == "col" || f.name == "row";
                let bad_input = args.iter().enumerate().any(|(i, a)| {
                    !(a.value.is::<Matrix>() || (indexer && i == 0))
                        && non_finite(&a.value).is_some()
                });
                if bad_input && has_float(&v) && !PLOT_DATA.contains(&f.name.as_str()) {
                    let shown = self.relmo.show(&v).chars().take(120).collect::<String>();
                    self.record("non-finite argument accepted", &f.name, &repro, shown);
                }
                self.keep(&v, &repro);
            }
            Err(e) => self.learn(&f.name, &e.message),
        }
    }

    /// Keep a new object for later calls (a few per type), so chains of calls are reached.
    fn keep(&mut self, v: &Dynamic, repro: &str) {
        let ty = self.type_name(v);
        if repro.len() > 1500 || !self.objects.contains_key(&ty) {
            return;
        }
        let source = format!("{{ {} }}", repro.replace('\n', " "));
        let list = self.objects.get_mut(&ty).expect("known type");
        let entry = Value { source, value: v.clone() };
        if list.len() < 8 {
            list.push(entry);
        } else {
            let i = 1 + self.rng.usize(..list.len() - 1);
            list[i] = entry;
        }
    }

    fn report(&self) -> String {
        let mut by: Vec<(&str, &str)> =
            self.findings.iter().map(|f| (f.class, f.function.as_str())).collect();
        by.sort();
        by.dedup();
        let mut out = String::new();
        for (class, function) in by {
            let all: Vec<&Finding> = self
                .findings
                .iter()
                .filter(|f| f.class == class && f.function == function)
                .collect();
            let _ = writeln!(out, "== {class}: `{function}` ({} times)", all.len());
            for f in all.iter().take(2) {
                let _ = writeln!(
                    out,
                    "   {}\n   --- reproducer (after the SETUP of tests/fuzz.rs):",
                    f.detail
                );
                for line in f.repro.lines() {
                    let _ = writeln!(out, "   {line}");
                }
            }
        }
        out
    }
}

/// Functions whose numeric arguments may be NaN by design: plot data (a NaN breaks a line)
/// and the paper checks (a NaN value is a failed check, reported in the table).
const PLOT_DATA: &[&str] = &["plot", "check"];

fn probe_map() -> Dynamic {
    let mut m = Map::new();
    m.insert("__fuzz_probe".into(), Dynamic::from_int(1));
    Dynamic::from_map(m)
}

/// The watchdog thread: raises the interrupt at [`SOFT`], aborts with the reproducer at
/// [`HARD`].
fn watchdog(current: Arc<Mutex<Current>>, flag: Flag) {
    std::thread::spawn(move || loop {
        std::thread::sleep(Duration::from_millis(20));
        let mut c = current.lock().unwrap();
        let Some(start) = c.started else { continue };
        let t = start.elapsed();
        if t > SOFT && !c.interrupted {
            c.interrupted = true;
            flag.raise();
        }
        if t > HARD {
            eprintln!("fuzz: a call hangs ({t:.0?}, interrupt ignored); reproducer:\n{}", c.repro);
            std::process::abort();
        }
    });
}

/// Words and bytes REPL lines are made of.
const TOKENS: &[&str] = &[
    "let", "x", "=", ";", "1", "2.5", "1e308", "-", "+", "*", "/", "%", "==", "!", "&&", "||", ".",
    ",", ":", "::", "fn", "if", "else", "for", "in", "..", "while", "loop", "break", "import",
    "print", "ch", "m", "em", "halo", "p", "psi", "state", "modes", "x0", "c0", "NaN", "inf",
    "true", "#", "@", "$", "?", "\\", "\t", " ", ":help", ":vars", ":clear", ":load", "é", "€",
];

fn random_line(rng: &mut fastrand::Rng, functions: &[String], balanced: bool) -> Vec<u8> {
    let mut line = Vec::new();
    for _ in 0..rng.usize(0..24) {
        match rng.u8(..10) {
            0..=4 => line.extend_from_slice(TOKENS[rng.usize(..TOKENS.len())].as_bytes()),
            5 | 6 => line.extend_from_slice(functions[rng.usize(..functions.len())].as_bytes()),
            7 => line.push(rng.u8(..)),
            8 => line.extend_from_slice(&[0xc3, 0x28, 0xff, 0x80, 0xe2, 0x82][rng.usize(..6)..]),
            _ => line.extend_from_slice(b" "),
        }
        line.push(b' ');
    }
    if !balanced && rng.u8(..6) == 0 {
        line.extend_from_slice([&b"("[..], b"[", b"{", b"\"", b")", b"}", b"/*"][rng.usize(..7)]);
    }
    // A line of the piped test must not leave the REPL waiting for more (an open bracket,
    // string or comment swallows the following lines), so those bytes are left out there.
    if balanced {
        line.retain(|b| !b"{}()[]\"'`/\n\r".contains(b));
    } else {
        line.retain(|b| *b != b'\n');
    }
    line
}

/// A random script from a small grammar over the setup objects and the registered names.
fn random_script(f: &mut Fuzzer, functions: &[Function], depth: usize) -> String {
    let mut out = String::new();
    for _ in 0..f.rng.usize(1..6) {
        let stmt = match f.rng.u8(..7) {
            0 if depth < 2 => format!(
                "for i in 0..{} {{ {} }}",
                f.rng.usize(0..5),
                random_script(f, functions, depth + 1)
            ),
            1 if depth < 2 => format!(
                "try {{ {} }} catch (e) {{ let msg = e; }}",
                random_script(f, functions, depth + 1)
            ),
            2 => format!("let v{} = {};", f.rng.u8(..4), expression(f, functions)),
            3 => format!(
                "if {} == () {{ {} }}",
                expression(f, functions),
                expression(f, functions) + ";"
            ),
            _ => format!("{};", expression(f, functions)),
        };
        out.push_str(&stmt);
        out.push('\n');
    }
    out
}

fn expression(f: &mut Fuzzer, functions: &[Function]) -> String {
    let func = functions[f.rng.usize(..functions.len())].clone();
    let args: Vec<String> = func
        .params
        .iter()
        .map(|t| {
            if f.rng.u8(..6) == 0 {
                format!("v{}", f.rng.u8(..4))
            } else {
                f.argument(t, &func.name).source
            }
        })
        .collect();
    func.code_with(&args).replace('\n', " ")
}

fn scratch() -> tempfile::TempDir {
    tempfile::Builder::new().prefix("relmo-fuzz").tempdir().expect("a scratch folder")
}

/// Files in `root` other than the output folder `out`: written outside `--out`.
fn escaped(root: &Path) -> Vec<String> {
    std::fs::read_dir(root)
        .map(|d| {
            d.flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n != "out")
                .collect()
        })
        .unwrap_or_default()
}

#[test]
fn every_registered_function_survives_edge_values() {
    let plan = Plan::from_env();
    let root = scratch();
    let out = root.path().join("out");
    let mut f = Fuzzer::new(plan.seed, &out);
    watchdog(f.current.clone(), f.relmo.interrupt.clone());
    let all = functions(&f.relmo);
    assert!(all.len() > 250, "the metadata lists {} functions", all.len());
    let all: Vec<Function> = all.into_iter().filter(|g| !plan.skip.contains(&g.name)).collect();
    let start = Instant::now();

    // Every function once with drawn arguments, then random ones.
    for i in 0..plan.calls.max(all.len()) {
        let func =
            if i < all.len() { all[i].clone() } else { all[f.rng.usize(..all.len())].clone() };
        f.call(&func);
    }
    let calls = f.calls;
    let per_second = calls as f64 / start.elapsed().as_secs_f64();

    // REPL lines, in one persistent session as the REPL keeps them.
    let names: Vec<String> = all.iter().map(|g| g.name.clone()).collect();
    let mut session = f.base.clone();
    for _ in 0..plan.lines {
        let bytes = random_line(&mut f.rng, &names, false);
        let line = String::from_utf8_lossy(&bytes).into_owned();
        if line.trim_start().starts_with(':') {
            continue;
        }
        let Ok(ast) = f.relmo.compile("<repl>", &line) else { continue };
        let (out, took, interrupted) = f.run(&mut session, &ast, &line);
        f.judge("<repl line>", &line, &out, took, interrupted);
    }

    // Scripts from the grammar.
    let callable: Vec<Function> = all
        .iter()
        .filter(|g| !g.name.contains('$') || g.name.starts_with("get$"))
        .cloned()
        .collect();
    for _ in 0..plan.scripts {
        let text = random_script(&mut f, &callable, 0);
        let Ok(ast) = f.relmo.compile("<script>", &text) else { continue };
        let mut scope = f.base.clone();
        let (out, took, interrupted) = f.run(&mut scope, &ast, &text);
        f.judge("<script>", &text, &out, took, interrupted);
    }

    let outside = escaped(root.path());
    println!(
        "fuzz: seed {}, {calls} calls ({} returned a value) at {per_second:.0} calls/s, {} REPL \
         lines, {} scripts, {:.1} s in all; {} findings; option keys learned for {} functions",
        plan.seed,
        f.ok,
        plan.lines,
        plan.scripts,
        start.elapsed().as_secs_f64(),
        f.findings.len(),
        f.keys.len()
    );
    let report = f.report();
    assert!(
        f.findings.is_empty() && outside.is_empty(),
        "{report}\nwritten outside the output folder: {outside:?}"
    );
}

#[test]
fn the_piped_repl_survives_random_lines_and_keeps_going() {
    let plan = Plan::from_env();
    let mut rng = fastrand::Rng::with_seed(plan.seed ^ 0x5eed);
    let relmo = Relmo::new(Settings::default());
    let names: Vec<String> = relmo.functions().into_iter().map(|f| f.name).collect();
    let root = scratch();
    let mut input = Vec::new();
    let mut sentinels = 0;
    for k in 0..plan.piped_lines {
        input.extend(random_line(&mut rng, &names, true));
        input.push(b'\n');
        if k % 50 == 49 {
            input.extend(format!("print(\"fuzz-sentinel-{sentinels}\");\n").bytes());
            sentinels += 1;
        }
    }
    input.extend(format!("print(\"fuzz-sentinel-{sentinels}\");\n").bytes());
    sentinels += 1;
    let mut child = Command::new(env!("CARGO_BIN_EXE_relmo"))
        .args(["repl", "--out"])
        .arg(root.path().join("out"))
        .current_dir(root.path())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("relmo starts");
    let mut stdin = child.stdin.take().expect("stdin");
    let writer = std::thread::spawn(move || {
        let _ = stdin.write_all(&input);
    });
    let deadline = Instant::now() + HARD;
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait") {
            break Some(s);
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            break None;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let _ = writer.join();
    let output = child.wait_with_output().expect("output");
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    let status = status.unwrap_or_else(|| panic!("the piped REPL hangs past {HARD:?}"));
    assert!(status.code().is_some(), "the REPL died of a signal: {status:?}\n{stderr}");
    assert!(!stderr.contains("internal error") && !stderr.contains("panicked"), "{stderr}");
    let seen = (0..sentinels).filter(|k| stdout.contains(&format!("fuzz-sentinel-{k}\n"))).count();
    assert_eq!(seen, sentinels, "the REPL lost input (stderr ends: {})", tail(&stderr));
    assert!(escaped(root.path()).is_empty(), "written outside --out: {:?}", escaped(root.path()));
}

fn tail(s: &str) -> String {
    let lines: Vec<&str> = s.lines().collect();
    lines[lines.len().saturating_sub(5)..].join("\n")
}
