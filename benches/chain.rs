//! Writes the chain models of issue 16, the standard stress test of
//! symbolic multibody engines, to standard output:
//!
//! ```sh
//! cargo run --example chain -- spatial 3 > chain3.eom   # 3-D, ball joints
//! cargo run --example chain -- planar 6 > rods6.eom     # planar rods
//! ```
//!
//! The spatial chain: link i hangs from the end of link i − 1 (the first
//! from the fixed point O) by a ball joint, turned relative to link i − 1
//! by body-fixed X-Y-Z angles; its mass center is at its middle, its
//! central inertia diag(Ixx, Iyy, Izz) on its own frame; gravity along
//! −z0. The planar chain: N uniform rods hinged about z0, each angle
//! relative to the rod before. Every link has the same symbolic mass,
//! length and inertia.

#[path = "chain_models.rs"]
mod chain_models;

use chain_models::{planar, spatial};

fn main() {
    let mut args = std::env::args().skip(1);
    let (kind, n) = match (
        args.next(),
        args.next().and_then(|n| n.parse::<usize>().ok()),
    ) {
        (Some(kind), Some(n)) if n >= 1 && (kind == "spatial" || kind == "planar") => (kind, n),
        _ => {
            eprintln!("usage: chain spatial|planar N   (N ≥ 1 links)");
            std::process::exit(2);
        }
    };
    let model = if kind == "spatial" {
        spatial(n)
    } else {
        planar(n)
    };
    print!("{model}");
}
