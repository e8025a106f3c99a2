// relmo prelude: every function here is available in every script and REPL session
// without `import`. Keep it small; put larger helpers in their own stdlib module.

/// Clamp the number x into [lo, hi] (finite numbers, lo <= hi).
fn clamp(x, lo, hi) {
    // to_float refuses what is not a number; a NaN would compare false and pass through.
    let x = x.to_float();
    let lo = lo.to_float();
    let hi = hi.to_float();
    if !is_finite(x) || !is_finite(lo) || !is_finite(hi) || lo > hi {
        throw `clamp: needs finite numbers with lo <= hi, got x = ${x}, lo = ${lo}, hi = ${hi}`;
    }
    if x < lo { lo } else if x > hi { hi } else { x }
}

/// n evenly spaced numbers from a to b inclusive (like numpy.linspace).
fn linspace(a, b, n) {
    let a = a.to_float();
    let b = b.to_float();
    if !is_finite(a) || !is_finite(b) {
        throw `linspace: needs finite ends, got ${a} and ${b}`;
    }
    if n < 2 { return [a]; }
    let out = [];
    let step = (b - a) / (n - 1).to_float();
    if is_finite(step) {
        for k in 0..n { out.push(a + step * k.to_float()); }
    } else {
        // b - a overflows (ends near +-1.8e308 of opposite signs): weigh the ends instead.
        for k in 0..n {
            let t = k.to_float() / (n - 1).to_float();
            out.push(a * (1.0 - t) + b * t);
        }
    }
    out
}
