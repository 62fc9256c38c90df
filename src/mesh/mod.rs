//! The mesh layer (model §7–9): from the gear model and, through the TEHL chain, the oil
//! film to the [`Coefficients`] that are all the dynamics knows about gears and oil:
//! friction coefficients (`friction`), tabulated TEHL solutions over the path of contact
//! (`table`), the chain over one mesh period (`chain`), its critical points where the number
//! of pairs changes (`critical`) and its on-disk cache (`cache`).

pub mod cache;
pub mod chain;
mod coefficients;
pub mod critical;
pub mod flash;
pub mod friction;
pub mod speed;
pub mod table;
pub mod torque;

pub use cache::CacheOutcome;
pub use chain::{ChainError, ChainResult};
pub use coefficients::{resolve_static_load, Coefficients, CoefficientsError};
pub use speed::SpeedCoefficients;
pub use torque::{FamilyCoefficients, OperatingTable};
