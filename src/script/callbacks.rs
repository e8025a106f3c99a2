//! rhai's array functions that drop the errors of their callback: `sort` and `sort_by` with a
//! comparator, `dedup` with one. rhai treats a failing comparator as "no order" and carries
//! on, so a `throw` or a failing relmo call inside it leaves the array silently unsorted.
//! These versions stop at the first error and raise it; the array is then left unchanged.

use super::errors::{runtime_error, RhaiResult};
use rhai::{Array, Dynamic, Engine, FnPtr, NativeCallContext};
use std::cmp::Ordering;

/// The order a comparator's result means: an integer by its sign, a bool as rhai reads it
/// (`true`: first before second).
fn order(value: Dynamic) -> RhaiResult<Ordering> {
    if let Ok(i) = value.as_int() {
        return Ok(i.cmp(&0));
    }
    if let Ok(b) = value.as_bool() {
        return Ok(if b { Ordering::Less } else { Ordering::Greater });
    }
    Err(runtime_error(format!(
        "the comparator must return an integer (negative, 0, positive) or a bool, got {}",
        value.type_name()
    )))
}

/// Stable merge sort with a comparator that may fail.
fn merge_sort(
    mut items: Vec<Dynamic>,
    cmp: &mut impl FnMut(&Dynamic, &Dynamic) -> RhaiResult<Ordering>,
) -> RhaiResult<Vec<Dynamic>> {
    if items.len() <= 1 {
        return Ok(items);
    }
    let right = items.split_off(items.len() / 2);
    let (left, right) = (merge_sort(items, cmp)?, merge_sort(right, cmp)?);
    let mut out = Vec::with_capacity(left.len() + right.len());
    let (mut left, mut right) = (left.into_iter().peekable(), right.into_iter().peekable());
    while let (Some(a), Some(b)) = (left.peek(), right.peek()) {
        let next = if cmp(a, b)? == Ordering::Greater { right.next() } else { left.next() };
        out.extend(next);
    }
    out.extend(left);
    out.extend(right);
    Ok(out)
}

fn sort(ctx: &NativeCallContext, array: &mut Array, comparer: &FnPtr) -> RhaiResult<()> {
    let mut cmp =
        |a: &Dynamic, b: &Dynamic| order(comparer.call_raw(ctx, None, [a.clone(), b.clone()])?);
    let sorted = merge_sort(array.clone(), &mut cmp)?;
    *array = sorted;
    Ok(())
}

/// Register the error-propagating `sort`, `sort_by` and `dedup`.
pub fn register(engine: &mut Engine) {
    const SORT_DOC: &str = "Sort the array with `comparer(a, b)`: an integer (< 0: a first, 0: \
        equal, > 0: b first) or a bool (true: a first). Stable; an error in the comparer stops \
        the sort, is raised, and leaves the array as it was.";
    reg!(
        engine,
        "sort",
        ["array: array", "comparer: Fn", "()"],
        SORT_DOC,
        |ctx: NativeCallContext, array: &mut Array, comparer: FnPtr| sort(&ctx, array, &comparer)
    );
    reg!(
        engine,
        "sort_by",
        ["array: array", "comparer: Fn", "()"],
        SORT_DOC,
        |ctx: NativeCallContext, array: &mut Array, comparer: FnPtr| sort(&ctx, array, &comparer)
    );
    reg!(
        engine,
        "dedup",
        ["array: array", "comparer: Fn", "()"],
        "Remove each element for which `comparer(previous_kept, element)` is true. An error in \
        the comparer is raised and leaves the array as it was.",
        |ctx: NativeCallContext, array: &mut Array, comparer: FnPtr| {
            let mut kept: Array = Vec::with_capacity(array.len());
            for item in array.iter() {
                if let Some(last) = kept.last() {
                    let same = comparer.call_raw(&ctx, None, [last.clone(), item.clone()])?;
                    let same = same.as_bool().map_err(|t| {
                        runtime_error(format!("the comparer must return a bool, got {t}"))
                    })?;
                    if same {
                        continue;
                    }
                }
                kept.push(item.clone());
            }
            *array = kept;
            Ok(())
        }
    );
}

#[cfg(test)]
mod tests {
    use crate::script::{Relmo, Settings};
    use rhai::Scope;

    fn eval(code: &str) -> Result<String, String> {
        let relmo = Relmo::new(Settings::default());
        relmo.eval("<t>", &mut Scope::new(), code).map(|v| v.to_string()).map_err(|e| e.message)
    }

    #[test]
    fn comparators_sort_stably_and_their_errors_are_raised() {
        assert_eq!(eval("let a = [3, 1, 2]; a.sort(|x, y| x - y); a").unwrap(), "[1, 2, 3]");
        assert_eq!(eval("let a = [3, 1, 2]; a.sort(|x, y| x >= y); a").unwrap(), "[3, 2, 1]");
        let stable =
            "let a = [[1, \"a\"], [0, \"b\"], [1, \"c\"]]; a.sort_by(|x, y| x[0] - y[0]); a";
        assert_eq!(eval(stable).unwrap(), r#"[[0, "b"], [1, "a"], [1, "c"]]"#);
        let err = eval("let a = [3, 1, 2]; a.sort(|x, y| { throw \"boom\"; }); a").unwrap_err();
        assert!(err.contains("boom"), "{err}");
        let err = eval("let a = [3, 1, 2]; a.sort(|x, y| \"no\"); a").unwrap_err();
        assert!(err.contains("must return an integer"), "{err}");
        assert_eq!(
            eval("let a = [1, 1, 2, 2, 1]; a.dedup(|p, x| p == x); a").unwrap(),
            "[1, 2, 1]"
        );
        let err = eval("let a = [1, 1]; a.dedup(|p, x| p.nope()); a").unwrap_err();
        assert!(err.contains("nope"), "{err}");
    }
}
