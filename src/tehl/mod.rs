//! Thermal elastohydrodynamic lubrication (model §4–6, §7's oil-film stiffness): one
//! contact of a gear mesh solved for its film pressure, thickness and temperatures, and what
//! the chain needs from it — central and minimum film thickness, flash temperature, traction
//! coefficient and oil-film stiffness. Two contact models share one film physics:
//!
//! - `film/`: what both models share — the lubricant laws (§4), the flow across the film and
//!   its integrals, the energy equation's sweep and stations, the outer temperature
//!   iteration, the closed forms the solvers start from, the contacts they take (§5);
//! - `line/`: line contacts — load per unit length w′, equivalent radius R, surface speeds
//!   u1, u2 — solved for p(x), h(x) and T(x, z) by [`LineSolver`] (§5), with its fallbacks,
//!   its report and the (u_e, SR) map;
//! - `point/`: point (elliptical) contacts solved by multigrid, [`PointSolver`] (§6), its
//!   energy equation the line model's run row by row;
//! - `reference.rs`: the test oracles of both.
//!
//! | file | what | docs/model.md |
//! |---|---|---|
//! | `film/lubricant.rs` | Roelands–Houpert viscosity, Dowson–Higginson density, derivatives | §4 |
//! | `film/rheology.rs` | Newtonian / Ree–Eyring flow across the film: τ1, u(z), flux, Yang–Wen integrals | §5 |
//! | `film/thermal.rs` | energy equation across the film (conservative finite volumes), Jaeger moving-source surface temperatures, heat budget | §5 |
//! | `film/station.rs` | one station of the energy equation, solved implicitly with its dissipation | §5 |
//! | `film/coupling.rs` | the outer temperature iteration of both solvers: Anderson, damping restarts, the station and heat-budget guards, divergence vs runaway | §5, §6 |
//! | `film/anderson.rs` | Anderson acceleration of the outer temperature iteration | — |
//! | `film/dense.rs` | dense LU for the Newton steps | — |
//! | `film/closed_form.rs` | Hertz, the dimensionless groups, Moes' h_c: the closed forms the solvers start from | §5 |
//! | `film/contact.rs` | [`LineContact`], [`PointContact`]: the operating point a solve takes | §3, §5, §6 |
//! | `film/summary.rs` | [`ReportSummary`]: the keys a line and a point report share | §5, §6 |
//! | `line/grid.rs` | the contact's scales and uniform grid, the domain rule, interpolation on it | §5 |
//! | `line/deformation.rs` | exact log-kernel influence coefficients (piecewise-linear pressure) | §5 |
//! | `line/reynolds.rs` | the discrete generalised Reynolds system, load balance, cavitation; its Jacobian; the pressure unknowns and the Newton step | §5 |
//! | `line/solver.rs` | [`LineSolver`]: the Newton iteration on the pressures; [`FilmSolution`] | §5, §7 |
//! | `line/coupling.rs` | [`LineSolver`]'s side of the outer iteration: the energy sweep over the grid, Newton after each update | §5 |
//! | `line/fallbacks.rs` | fallbacks of a failed solve: a finer film, a coarser grid, continuation in speed | §5 |
//! | `line/ladder.rs` | [`film_ladder`]: the finer films a failed thermal film moves to (11 → 21 → 41), for the solver and the chain | §5 |
//! | `line/error.rs` | [`TehlError`]: why a line solve failed | §5 |
//! | `line/report.rs` | [`LineReport`]: a solve in engineering units next to the reference formulas | §5 |
//! | `line/map.rs` | [`map::run_map`]: the solver over the (u_e, SR) plane (`gearsweep tehl map`) | §5 |
//! | `point/dcfft.rs` | Boussinesq deformation by DC-FFT (zero-padded FFT convolution) | §6 |
//! | `point/multigrid.rs` | FAS/FMG multigrid for the 2-D Reynolds equation: line Gauss–Seidel and Jacobi distributive relaxation | §6 |
//! | `point/solver.rs` | [`PointSolver`]: the point-contact solve, isothermal and thermal; [`PointSolution`] | §6 |
//! | `point/coupling.rs` | [`PointSolver`]'s side of the outer iteration: the energy sweep row by row, V-cycles after each update | §6 |
//! | `point/error.rs` | [`PointError`]: why a point solve failed | §6 |
//! | `point/report.rs` | [`PointReport`]: `gearsweep tehl point --json` | §6 |
//! | `reference.rs` | the test oracles: Martin, Pan–Hamrock, Moes, Hamrock–Dowson, Nijenbanning, Blok, thermal reduction factors; validation cases | §5, §6 |
//!
//! The line method in one paragraph: non-dimensional as docs/model.md says (X = x/a, P = p/p_H,
//! H = hR/a²), a uniform grid over [X_in, X_out], pressures and the rigid gap H0 as unknowns
//! of a Newton–Raphson iteration on the discrete Reynolds equations plus the load balance
//! (a dense Jacobian: the deformation couples every node), cavitation p ≥ 0 as a
//! complementarity condition (Fischer–Burmeister) solved by the same semismooth Newton, and
//! the temperature field by an Anderson-accelerated outer iteration whose map is one
//! implicit sweep of the (conservative) energy equation at the converged pressures; a solve
//! the direct iteration cannot finish falls back to a finer film and to continuation in
//! speed. Why this and not multigrid: the chain solves thousands of neighbouring contacts,
//! where a warm-started Newton converges in a few quadratic steps, and 193 nodes resolve the
//! central film to 0.7–2.3 % (second order, docs/tehl-line.md: grid convergence). See
//! `line/solver.rs` for the details.
//!
//! For the chain (thousands of solves per operating point):
//!
//! ```
//! use gearsweep::config::{LubricantConfig, SolidsConfig, TehlConfig};
//! use gearsweep::tehl::{LineContact, LineSolver, Lubricant};
//! let lub = Lubricant::new(&LubricantConfig::default(), &SolidsConfig::default());
//! let mut solver = LineSolver::new(&TehlConfig::default()); // all buffers, once
//! let contact = LineContact { load_n_per_m: 531e3, radius_m: 0.0279, u_e: 2.6502, u_s: 1.1992 };
//! // warm: start from the previous contact's solution (falls back to Hertz the first time)
//! let (film, k_oil) = solver.solve_with_stiffness(&contact, &lub, true, true)?;
//! println!("{} {} {} {}", film.h_c_m, film.dt_flash_k, film.traction, k_oil);
//! assert!(film.p_max_pa > 0.8e9 && film.p_max_pa < 0.9e9); // about the Hertz 0.82 GPa
//! assert!(film.dt_flash_k > 0.0 && k_oil > 0.0);
//! # Ok::<(), gearsweep::tehl::TehlError>(())
//! ```
//!
//! A solve allocates nothing; failures are [`TehlError`] and [`PointError`] values with the
//! operating point and the last residuals, never panics.

pub mod film;
pub mod line;
pub mod point;
pub mod reference;

pub use film::{HeatBudget, LineContact, Lubricant, PointContact, ReportSummary, ThermalProgress};
pub use line::map;
pub use line::{film_ladder, finer_film, first_film_with, on_film, rule_layers, thermal_loading};
pub use line::{FilmProfiles, FilmSolution, LineReport, LineSolver, TehlError};
pub use point::{CycleRecord, FilmMinimum, GridUsed, PointError, PointProfiles, PointReport};
pub use point::{PointSolution, PointSolver};
