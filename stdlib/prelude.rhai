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
    if n < 2 { return [a * 1.0]; }
    let out = [];
    let step = (b - a) / (n - 1).to_float();
    for k in 0..n { out.push(a + step * k.to_float()); }
    out
}
