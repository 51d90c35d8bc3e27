//! The model interface the solver runs (`model_core::system`, shared with
//! the compiler, which emits its implementations).

pub use model_core::system::*;
