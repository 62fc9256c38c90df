//! Where the fallbacks of a line solve stand (model §5; the fallbacks in `fallbacks.rs`):
//! [`Attempt`] — which film holds the last solution, the temperature updates the attempt
//! under way may take, and how far the last thermal iteration got. Changed only through its
//! methods: by the fallbacks, and by the temperature iteration (`coupling.rs`), which counts
//! its updates.

/// The state of the fallbacks between and during the attempts of a solve.
#[derive(Debug, Clone, Copy)]
pub(super) struct Attempt {
    /// Whether the last converged solve was the finer film's.
    on_fine: bool,
    /// Temperature updates the current attempt may take.
    update_budget: usize,
    /// Temperature updates the last thermal iteration took (0: it failed before any).
    last_updates: usize,
}

impl Attempt {
    /// No solve yet: on this film, `budget` temperature updates.
    pub fn new(budget: usize) -> Self {
        Attempt {
            on_fine: false,
            update_budget: budget,
            last_updates: 0,
        }
    }

    /// An attempt on this film with `budget` temperature updates.
    pub fn begin(&mut self, budget: usize) {
        self.on_fine = false;
        self.update_budget = budget;
    }

    /// The attempt under way may take `budget` temperature updates.
    pub fn set_budget(&mut self, budget: usize) {
        self.update_budget = budget;
    }

    /// The finer film solved the contact: it holds the solution.
    pub fn move_to_fine(&mut self) {
        self.on_fine = true;
    }

    /// Whether the finer film holds the last solution.
    pub fn on_fine(&self) -> bool {
        self.on_fine
    }

    /// Temperature updates the attempt under way may take.
    pub fn update_budget(&self) -> usize {
        self.update_budget
    }

    /// A thermal iteration starts an update after `done` updates.
    pub fn record_updates(&mut self, done: usize) {
        self.last_updates = done;
    }

    /// Whether the last thermal iteration got as far as an update: its failure is the
    /// temperature iteration's, not the isothermal start's.
    pub fn reached_updates(&self) -> bool {
        self.last_updates > 0
    }
}
