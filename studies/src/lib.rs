//! The `wagon` program's library: the studies run on the DSL vehicles of
//! the `models` crate (hunting), the command-line front end, plots and
//! unit parsing. Kept apart from `models` so that work on the program does
//! not recompile the vehicles' generated code.

pub mod assessment;
pub mod bogie_test;
pub mod cli;
pub mod critical;
pub mod curving;
pub mod flange;
pub mod hunting;
pub mod interrupt;
pub mod linear;
pub mod model_file;
pub mod motions;
pub mod parameter_file;
pub mod plot;
pub mod report;
pub mod sweep;
pub mod units;
pub mod vehicle;
