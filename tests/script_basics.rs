//! `Vec`, `Mat`, units and prelude through the engine, with exact expected values.

use relmo::script::{Relmo, Settings};
use rhai::Scope;

fn eval(code: &str) -> String {
    let relmo = Relmo::new(Settings::default());
    match relmo.eval("<test>", &mut Scope::new(), code) {
        Ok(v) => relmo.show(&v),
        Err(e) => format!("error: {e}"),
    }
}

#[test]
fn vec_arithmetic_and_products() {
    assert_eq!(eval("vec([1, 2, 3]) + vec([1, 1, 1])"), "[2, 3, 4]");
    assert_eq!(eval("2 * vec([1, 2]) - 1"), "[1, 3]");
    assert_eq!(eval("vec([2, 4]) / 2.0"), "[1, 2]");
    assert_eq!(eval("vec([1, 2, 3]) * vec([2, 2, 2])"), "[2, 4, 6]");
    assert_eq!(eval("vec([1, 0, 0]).cross([0, 1, 0])"), "[0, 0, 1]");
    assert_eq!(eval("vec([3, 4]).norm()"), "5.0");
    assert_eq!(eval("vec([1, 2, 3]).dot(vec([4, 5, 6]))"), "32.0");
    assert_eq!(eval("let v = vec([1, 2, 3]); v[2] = 10; v[2] + v.len()"), "13.0");
    assert_eq!(eval("let s = 0.0; for x in vec([1, 2, 3]) { s += x; } s"), "6.0");
    assert_eq!(eval("vec([1.5, 2]).to_array()"), "[1.5, 2.0]");
    assert_eq!(eval("-vec([1, -2])"), "[-1, 2]");
}

#[test]
fn vec_errors_are_clear() {
    assert!(eval("vec([1, 2]) + vec([1, 2, 3])").contains("lengths differ (2 and 3)"));
    assert!(eval("vec([1, 2])[5]").contains("index 5 out of range for a Vec of length 2"));
    assert!(eval("vec([1, \"a\"])").contains("vec[1] must be a number, got string"));
    assert!(eval("vec([1, 2]).cross([1, 2, 3])").contains("cross needs two 3-vectors"));
}

#[test]
fn mat_arithmetic_inverse_and_indexing() {
    assert_eq!(eval("let m = mat([[1, 2], [3, 4]]); m[1][0]"), "3.0");
    assert_eq!(eval("let m = mat([[1, 2], [3, 4]]); m[0][1] = 7; m[0][1]"), "7.0");
    assert_eq!(eval("mat([[1, 2], [3, 4]]) * vec([1, 1])"), "[3, 7]");
    assert_eq!(
        eval("(mat([[2, 0], [0, 4]]).inverse() * mat([[2, 0], [0, 4]])).to_array()"),
        "[[1.0, 0.0], [0.0, 1.0]]"
    );
    assert_eq!(eval("mat([[1, 2], [3, 4]]).transpose().to_array()"), "[[1.0, 3.0], [2.0, 4.0]]");
    assert_eq!(eval("identity(3).det()"), "1.0");
    assert_eq!(eval("(mat([[1, 2], [3, 4]]).det() + 2).abs() < 1e-14"), "true");
    assert_eq!(eval("(2 * identity(2) + identity(2)).to_array()"), "[[3.0, 0.0], [0.0, 3.0]]");
    assert!(eval("mat([[1, 2], [2, 4]]).inverse()").contains("singular matrix"));
    assert!(eval("mat([[1, 2], [3, 4]]) * vec([1, 2, 3])").contains("does not conform"));
    assert_eq!(eval("mat([[1, 2], [3, 4]])"), "Mat 2x2\n[ 1  2 ]\n[ 3  4 ]");
}

#[test]
fn units_and_prelude() {
    assert_eq!(eval("rad2deg(deg(25))"), "25.0");
    assert_eq!(eval("to_mps(mps(2.7))"), "2.7");
    assert_eq!(eval("days(2) / hours(1)"), "48.0");
    assert_eq!(eval("linspace(0, 1, 5)"), "[0.0, 0.25, 0.5, 0.75, 1.0]");
    assert_eq!(eval("clamp(5, 0, 3)"), "3.0");
    assert!(eval("deg(\"x\")").contains("deg: degrees must be a number, got string"));
}
