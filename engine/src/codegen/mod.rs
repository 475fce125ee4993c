//! Verified polynomials → straight-line code → Rust tokens.

pub mod bound;
pub mod build;
pub mod emit;
pub mod slp;
pub mod structural;
pub mod verify;
