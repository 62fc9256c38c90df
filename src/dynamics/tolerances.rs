//! What every integration of model §9 takes and returns, whichever Runge–Kutta pair
//! ([`super::integrator::Integrator`]) runs it: the tolerances and limits, the step counts,
//! and why an integration stopped.

/// Integrator tolerances and limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Smallest step before giving up.
    pub h_min: f64,
    /// Largest step.
    pub h_max: f64,
    /// Step budget (accepted + rejected) of this integrator.
    pub max_steps: u64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances {
            rtol: 1e-9,
            atol: 1e-10,
            h_min: 1e-10,
            h_max: f64::INFINITY,
            max_steps: u64::MAX,
        }
    }
}

/// Steps an integrator took.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StepCounts {
    /// Accepted steps.
    pub accepted: u64,
    /// Rejected steps (error test failed, or a trial shortened to a located kink).
    pub rejected: u64,
}

impl StepCounts {
    /// Accepted plus rejected.
    pub fn total(&self) -> u64 {
        self.accepted + self.rejected
    }
}

impl std::ops::AddAssign for StepCounts {
    fn add_assign(&mut self, other: StepCounts) {
        self.accepted += other.accepted;
        self.rejected += other.rejected;
    }
}

/// Why an integration stopped.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum IntegrationError {
    /// The controller asked for a step below `h_min`.
    #[error("step size underflow at t = {t}")]
    StepSizeUnderflow {
        /// Time reached.
        t: f64,
    },
    /// The state became NaN or infinite.
    #[error("non-finite state at t = {t}")]
    NonFinite {
        /// Time reached.
        t: f64,
    },
    /// The step budget is used up.
    #[error("step budget of {steps} steps exceeded")]
    StepBudget {
        /// Steps taken (accepted + rejected).
        steps: u64,
    },
}
