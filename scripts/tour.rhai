// A first tour of relmo. Run it with:  cargo run --release -- run scripts/tour.rhai
// Everything inside relmo is km, s, km/s and rad; helpers convert at the edges.

print("Units: deg(25) = " + deg(25) + " rad, days(1) = " + days(1) + " s, mps(2.7) = " + mps(2.7) + " km/s");

// Vectors and matrices index from 0 and print readably.
let r = vec([7000, 0, 0]);
let v = vec([0, 7.5, 1.0]);
let h = r.cross(v);
print("r x v = " + h + ", |h| = " + h.norm() + " km^2/s");

let m = mat([[2, 1], [1, 3]]);
print(m.inverse() * vec([1, 2]));

// Stdlib modules are imported by name; the prelude (linspace, clamp) needs no import.
import "units" as u;
print("150 m = " + u::m(150) + " km; five times: " + linspace(0, hours(1), 5));

// Checks compare relmo with a paper's printed number; `relmo run` prints the table at the
// end and exits 1 if any fails.
check("pi from deg(180)", deg(180), 3.14159, 1e-5);
