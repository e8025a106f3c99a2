//! Figure recipes: the papers' standard figures built from domain results (astro types) and a
//! typed options struct, returned as [`crate::plot`] figures for the caller to render or
//! write. Nothing here parses options or writes files (the script layer does both).
//!
//! | file | figure |
//! |---|---|
//! | [`orbit`] | one period of an orbit with P2, L1, L2 (B&S Fig. 14, 17; E&B Fig. 5, 9, 11) |
//! | [`family`] | a family: period vs Jacobi constant, stability indices vs period |
//! | [`constants`] | modal constants c(t), one panel per constant (B&S Fig. 10) |
//! | [`modes`] | paths of selected modes or weighted modes (B&S Fig. 2-3, 5-6) |

pub mod constants;
pub mod family;
pub mod modes;
pub mod orbit;
