//! The options vocabulary: named options of a `#{ ... }` map, with unknown keys refused (a
//! typo should not be silently ignored), and one meaning for each recurring kind of option:
//!
//! - a number: finite, integers accepted; a list of numbers: finite components;
//! - a count (`points`, `samples`, `max_iter`, ...): a whole number, `400` or `400.0`, inside
//!   a stated range ([`Options::count`], [`count`]); [`POINTS`] is the range of every sample
//!   count;
//! - pixels: a whole number of pixels ([`Options::pixels`]); a figure `size` is `[w, h]` in
//!   [`FIGURE_PIXELS`] ([`Options::size`]).
//!
//! Defaults come from the core's own option types where the core has them
//! (`ShootingProblem::new`, `JacobianMethod::default`, `integrate::Options::default`), so
//! they are stated once.

use super::checks::fmt_num;
use super::convert::{finite, vector};
use super::errors::{runtime_error, RhaiResult};
use super::finite::finite_components;
use rhai::{Dynamic, Map};
use std::ops::RangeInclusive;

pub use super::limits::POINTS;

/// Width and height of a figure, pixels (as the plot module accepts).
pub const FIGURE_PIXELS: RangeInclusive<u32> = 100..=20_000;

/// A count from a script value: a whole number (integer or float without a fraction) inside
/// `range`; `what` names it in the message.
pub fn count(value: &Dynamic, what: &str, range: RangeInclusive<usize>) -> RhaiResult<usize> {
    let x = finite(value, what)?;
    let (lo, hi) = (*range.start(), *range.end());
    if x.fract() != 0.0 || x < lo as f64 || x > hi as f64 {
        let x = fmt_num(x);
        return Err(runtime_error(format!("{what} = {x} must be a whole number in {lo}..={hi}")));
    }
    Ok(x as usize)
}

/// Named options of a map, with unknown keys refused.
pub struct Options<'a> {
    map: &'a Map,
    /// What the map is, for messages ("" for the function's own options: the function name
    /// is added by the guard).
    context: String,
}

impl<'a> Options<'a> {
    /// Read the function's own options `map`, allowing only `known` keys.
    pub fn new(map: &'a Map, known: &[&str]) -> RhaiResult<Self> {
        Self::within(map, "", known)
    }

    /// Read a nested map (`context` names it: `"series[2]"`), allowing only `known` keys.
    pub fn within(map: &'a Map, context: &str, known: &[&str]) -> RhaiResult<Self> {
        let o = Options { map, context: context.to_string() };
        for key in map.keys() {
            if !known.contains(&key.as_str()) {
                return Err(runtime_error(format!(
                    "{}unknown option `{key}` (known: {})",
                    o.prefix(),
                    known.join(", ")
                )));
            }
        }
        Ok(o)
    }

    fn prefix(&self) -> String {
        if self.context.is_empty() {
            String::new()
        } else {
            format!("{}: ", self.context)
        }
    }

    fn what(&self, key: &str) -> String {
        format!("{}option `{key}`", self.prefix())
    }

    /// Whether `key` is present.
    pub fn has(&self, key: &str) -> bool {
        self.map.contains_key(key)
    }

    /// The raw value of `key`.
    pub fn get(&self, key: &str) -> Option<&Dynamic> {
        self.map.get(key)
    }

    /// A required value, or a message naming the option and `hint` (e.g. "(control weight)").
    pub fn require(&self, key: &str, hint: &str) -> RhaiResult<&Dynamic> {
        self.map.get(key).ok_or_else(|| {
            let hint = if hint.is_empty() { String::new() } else { format!(" {hint}") };
            runtime_error(format!("{}missing option `{key}`{hint}", self.prefix()))
        })
    }

    /// A required number.
    pub fn number(&self, key: &str) -> RhaiResult<f64> {
        finite(self.require(key, "")?, &self.what(key))
    }

    /// An optional number with a default.
    pub fn number_or(&self, key: &str, default: f64) -> RhaiResult<f64> {
        Ok(self.number_opt(key)?.unwrap_or(default))
    }

    /// An optional number.
    pub fn number_opt(&self, key: &str) -> RhaiResult<Option<f64>> {
        self.map.get(key).map(|v| finite(v, &self.what(key))).transpose()
    }

    /// An optional count with a default (see [`count`]).
    pub fn count(
        &self,
        key: &str,
        default: usize,
        range: RangeInclusive<usize>,
    ) -> RhaiResult<usize> {
        Ok(self.count_opt(key, range)?.unwrap_or(default))
    }

    /// An optional count (see [`count`]).
    pub fn count_opt(&self, key: &str, range: RangeInclusive<usize>) -> RhaiResult<Option<usize>> {
        self.map.get(key).map(|v| count(v, &self.what(key), range)).transpose()
    }

    /// An optional whole number of pixels in `range`.
    pub fn pixels(&self, key: &str, range: RangeInclusive<u32>) -> RhaiResult<Option<u32>> {
        let range = *range.start() as usize..=*range.end() as usize;
        Ok(self.count_opt(key, range)?.map(|x| x as u32))
    }

    /// The figure size `size: [w, h]`, whole pixels in [`FIGURE_PIXELS`].
    pub fn size(&self) -> RhaiResult<Option<(u32, u32)>> {
        let Some(v) = self.map.get("size") else { return Ok(None) };
        let what = self.what("size");
        let (lo, hi) = (*FIGURE_PIXELS.start(), *FIGURE_PIXELS.end());
        let wh = vector(v, &what)?;
        let ok = |x: f64| x.fract() == 0.0 && x >= lo as f64 && x <= hi as f64;
        match wh.as_slice() {
            [w, h] if ok(*w) && ok(*h) => Ok(Some((*w as u32, *h as u32))),
            _ => Err(runtime_error(format!(
                "{what} must be [width, height], whole pixels in {lo}..={hi}"
            ))),
        }
    }

    /// An optional string with a default.
    pub fn string_or(&self, key: &str, default: &str) -> RhaiResult<String> {
        Ok(self.string_opt(key)?.unwrap_or_else(|| default.to_string()))
    }

    /// An optional string.
    pub fn string_opt(&self, key: &str) -> RhaiResult<Option<String>> {
        self.map
            .get(key)
            .map(|v| {
                v.clone().into_string().map_err(|t| {
                    runtime_error(format!("{} must be a string, got {t}", self.what(key)))
                })
            })
            .transpose()
    }

    /// An optional boolean with a default.
    pub fn bool_or(&self, key: &str, default: bool) -> RhaiResult<bool> {
        match self.map.get(key) {
            Some(v) => v.as_bool().map_err(|t| {
                runtime_error(format!("{} must be true or false, got {t}", self.what(key)))
            }),
            None => Ok(default),
        }
    }

    /// An optional list of finite numbers (a `Vec` or an array).
    pub fn numbers_opt(&self, key: &str) -> RhaiResult<Option<Vec<f64>>> {
        self.map
            .get(key)
            .map(|v| {
                let what = self.what(key);
                let xs: Vec<f64> = vector(v, &what)?.iter().copied().collect();
                finite_components(&xs, &what)?;
                Ok(xs)
            })
            .transpose()
    }
}
