//! The heavy symmetric top's equations of motion as generated Rust, built
//! from `models/heavy_top.eom` by `build.rs` with
//! `eom_sim::build::generate`. Nothing here is written by hand: change the
//! model and cargo regenerates the solver.
//!
//! ```
//! use eom_top::heavy_top::{accelerations, Params, INITIAL_STATE, N};
//!
//! let p = Params::default(); // the model's `values`
//! let (q, qd) = INITIAL_STATE.split_at(N);
//! let a = accelerations(&p, 0.0, q.try_into().unwrap(), qd.try_into().unwrap()).unwrap();
//! assert!(a.iter().all(|x| x.is_finite()));
//! ```
#![allow(missing_docs)]

/// The generated solver module.
pub mod heavy_top {
    include!(concat!(env!("OUT_DIR"), "/heavy_top.rs"));
}
