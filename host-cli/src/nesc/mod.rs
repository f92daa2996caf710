//! NASA's NESC six-degree-of-freedom check cases (NASA/TM-2015-218675) flown on the
//! rotating-Earth equations of the core, compared with the participants' trajectories.
//!
//! A case is a set-up file ([`case`], `scripts/nesc/caseNN.toml`); its vehicle comes from the
//! cases' DAVE-ML files ([`vehicle`]); [`run`] flies it; [`spread`] measures how far each
//! output lies outside the participants' spread; [`report`] writes the CSV (NESC names and
//! units), the overlay plots and the summary; [`autopilot`] flies the closed-loop F-16 cases
//! (13.x, 15, 16) with the cases' DAVE-ML control laws.

pub mod aircraft_loads;
pub mod autopilot;
pub mod autopilot_file;
pub mod case;
pub mod report;
pub mod run;
pub mod spread;
pub mod trim;
pub mod vehicle;
