//! hydrosim's integration tests in one binary (one link instead of one per file):
//! hydrostatics against closed forms, and the simulator's invariants and scenarios.

mod hydrostatics;
mod manoeuvres;
mod manoeuvring;
mod sim;
