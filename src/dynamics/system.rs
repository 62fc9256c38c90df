//! The one abstraction the integrator, the Lyapunov code and the Floquet code know: a
//! right-hand side x′ = f(t, x) of fixed dimension N with an optional switching function for
//! event location (model §9: the kinks p̄ = ±1). Depends on nothing but `std`, so the
//! numerics below it can be tested on Lorenz as well as on the gear model.
//!
//! A right-hand side whose explicit time dependence is costly (the gear model's forcing
//! k̄(Ωτ), ḡ(Ωτ), cos Ωτ) can split it off as [`System::forcing`]: the integrators make the
//! forcing of every stage time of a step before the first stage (the times are known then,
//! so the evaluations are independent of each other and of the stages) and share one between
//! stages at the same time (DP5's last two, DOP853's last stage and end derivative) and the
//! switching function at the step's end.

/// What [`System::forcing`] returns: up to four numbers that depend on t alone.
pub type Forcing = [f64; 4];

/// One smooth piece of a piecewise-smooth right-hand side (the gear model's free flight, drive
/// contact and back contact, model §9): with events on, the integrators evaluate every
/// stage of a step on the piece its start is on ([`System::rhs_on`]), the piece's own formula
/// continued smoothly across the kink, so that a high-order method sees a smooth problem
/// inside every step; the kink itself is then crossed only at a step's end, located as an
/// event. [`ANY_PIECE`] is the evaluation that picks the piece from the state itself.
pub type Piece = u8;

/// The piece of every evaluation is the one its own state is on (what [`System::rhs`] does;
/// the only piece of a smooth system).
pub const ANY_PIECE: Piece = 0;

/// A right-hand side x′ = f(t, x) of fixed dimension N (the gear model and the reference
/// problems implement it).
pub trait System<const N: usize> {
    /// Write f(t, x) into `dx`. Must not allocate.
    fn rhs(&self, t: f64, x: &[f64; N], dx: &mut [f64; N]);

    /// A switching function whose sign changes where the right-hand side has a kink (for
    /// event location, [`super::integrator::Integrator::set_events`]); the default never changes sign.
    fn switching(&self, _t: f64, _x: &[f64]) -> f64 {
        1.0
    }

    /// The part of f that depends on t alone, made once per evaluation time (default:
    /// nothing; [`System::rhs_forced`] then is [`System::rhs`]).
    #[inline(always)]
    fn forcing(&self, _t: f64) -> Forcing {
        [0.0; 4]
    }

    /// The forcing of a step's stages, at t + cⱼ h for the nodes `c` into `out` (as many as
    /// `c`): by default [`System::forcing`] at each; a system may make them from the step's
    /// start and size (the gear model: one argument reduction per step, not per stage).
    #[inline(always)]
    fn forcing_stages(&self, t: f64, h: f64, c: &[f64], out: &mut [Forcing]) {
        for (o, &c) in out.iter_mut().zip(c) {
            *o = self.forcing(t + c * h);
        }
    }

    /// f(t, x) into `dx` with `forcing` = [`System::forcing`]`(t)` made beforehand.
    #[inline(always)]
    fn rhs_forced(&self, t: f64, _forcing: &Forcing, x: &[f64; N], dx: &mut [f64; N]) {
        self.rhs(t, x, dx)
    }

    /// [`System::switching`] with `forcing` = [`System::forcing`]`(t)` made beforehand.
    #[inline(always)]
    fn switching_forced(&self, t: f64, _forcing: &Forcing, x: &[f64]) -> f64 {
        self.switching(t, x)
    }

    /// The smooth piece the state x at t is on (at a kink itself, the one it is moving
    /// into); the default: [`ANY_PIECE`], one piece.
    #[inline(always)]
    fn piece(&self, _t: f64, _forcing: &Forcing, _x: &[f64]) -> Piece {
        ANY_PIECE
    }

    /// f(t, x) of piece `piece` (its formula even where x lies on another piece) into `dx`,
    /// with `forcing` = [`System::forcing`]`(t)`; [`ANY_PIECE`] is [`System::rhs_forced`].
    #[inline(always)]
    fn rhs_on(&self, t: f64, forcing: &Forcing, _piece: Piece, x: &[f64; N], dx: &mut [f64; N]) {
        self.rhs_forced(t, forcing, x, dx)
    }
}
