//! Adaptive Dormand–Prince 8(5,3) with Hairer's step-size control and 7th-order dense output
//! (Hairer, Nørsett & Wanner, *Solving ODEs I*, 2nd ed., §II.5 and §II.10, code DOP853): the
//! default integrator (`dynamics.integrator.method = "dop853"`; [`super::dp5::Dp5`] is the
//! other) for the integration model §9 asks for. Poincaré points come from the dense output
//! at τ_k = τ0 + 2πk/Ω exactly as with DP5, and the kinks p̄ = ±1 are located as events by the
//! same rule (a step ends [`super::events::EVENT_DEPTH`] past the crossing, never straddling it).
//! With events on, all stages of a step, and its dense output's, are evaluated on the piece of
//! the step's start ([`System::rhs_on`]): the stage states of an 8th-order step that ends just
//! past a kink reach beyond it, and on the other side's formula they gave errors 100–1000
//! times the tolerance (measured, docs/dynamics.md); on one piece the step is smooth.
//!
//! A step is 12 stages, 11 new evaluations plus the end-point derivative of an accepted step
//! (FSAL); the error estimate is DOP853's blend of its 5th- and 3rd-order embedded solutions.
//! The dense output needs three more evaluations; they are made only for a step in which it
//! is asked for (a section, a sample or an event), as DOP853 does with IOUT = 3.
//!
//! The coefficients are those of Hairer's `dop853.f` (Dormand & Prince 1980, Prince & Dormand
//! 1981, dense output of HNW I §II.6), as published with the code; the driver's published
//! counts on the Van der Pol equation pin this implementation ([`super::reference::vdpol`]).
//! The state is a fixed-size array `[f64; N]`; a step allocates nothing. The error norm runs
//! over the first `n_err` components only, as with DP5.

// Index loops mirror the published algorithm term by term; the digits are the published ones.
#![allow(clippy::needless_range_loop, clippy::excessive_precision)]

use super::dp5::{IntegrationError, StepCounts, Tolerances};
use super::events::{
    crosses, enter_piece, look_ahead, past_crossing, traversed, MAX_EVENT_REFINEMENTS,
};
use super::system::{Forcing, Piece, System, ANY_PIECE};

const C2: f64 = 0.526001519587677318785587544488e-1;
const C3: f64 = 0.789002279381515978178381316732e-1;
const C4: f64 = 0.118350341907227396726757197510;
const C5: f64 = 0.281649658092772603273242802490;
const C6: f64 = 0.333333333333333333333333333333;
const C7: f64 = 0.25;
const C8: f64 = 0.307692307692307692307692307692;
const C9: f64 = 0.651282051282051282051282051282;
const C10: f64 = 0.6;
const C11: f64 = 0.857142857142857142857142857142;
const C14: f64 = 0.1;
const C15: f64 = 0.2;
const C16: f64 = 0.777777777777777777777777777778;
const B1: f64 = 5.42937341165687622380535766363e-2;
const B6: f64 = 4.45031289275240888144113950566;
const B7: f64 = 1.89151789931450038304281599044;
const B8: f64 = -5.8012039600105847814672114227;
const B9: f64 = 3.1116436695781989440891606237e-1;
const B10: f64 = -1.52160949662516078556178806805e-1;
const B11: f64 = 2.01365400804030348374776537501e-1;
const B12: f64 = 4.47106157277725905176885569043e-2;
const BHH1: f64 = 0.244094488188976377952755905512;
const BHH2: f64 = 0.733846688281611857341361741547;
const BHH3: f64 = 0.220588235294117647058823529412e-1;
const ER1: f64 = 0.1312004499419488073250102996e-1;
const ER6: f64 = -0.1225156446376204440720569753e1;
const ER7: f64 = -0.4957589496572501915214079952;
const ER8: f64 = 0.1664377182454986536961530415e1;
const ER9: f64 = -0.3503288487499736816886487290;
const ER10: f64 = 0.3341791187130174790297318841;
const ER11: f64 = 0.8192320648511571246570742613e-1;
const ER12: f64 = -0.2235530786388629525884427845e-1;
const A21: f64 = 5.26001519587677318785587544488e-2;
const A31: f64 = 1.97250569845378994544595329183e-2;
const A32: f64 = 5.91751709536136983633785987549e-2;
const A41: f64 = 2.95875854768068491816892993775e-2;
const A43: f64 = 8.87627564304205475450678981324e-2;
const A51: f64 = 2.41365134159266685502369798665e-1;
const A53: f64 = -8.84549479328286085344864962717e-1;
const A54: f64 = 9.24834003261792003115737966543e-1;
const A61: f64 = 3.7037037037037037037037037037e-2;
const A64: f64 = 1.70828608729473871279604482173e-1;
const A65: f64 = 1.25467687566822425016691814123e-1;
const A71: f64 = 3.7109375e-2;
const A74: f64 = 1.70252211019544039314978060272e-1;
const A75: f64 = 6.02165389804559606850219397283e-2;
const A76: f64 = -1.7578125e-2;
const A81: f64 = 3.70920001185047927108779319836e-2;
const A84: f64 = 1.70383925712239993810214054705e-1;
const A85: f64 = 1.07262030446373284651809199168e-1;
const A86: f64 = -1.53194377486244017527936158236e-2;
const A87: f64 = 8.27378916381402288758473766002e-3;
const A91: f64 = 6.24110958716075717114429577812e-1;
const A94: f64 = -3.36089262944694129406857109825;
const A95: f64 = -8.68219346841726006818189891453e-1;
const A96: f64 = 2.75920996994467083049415600797e1;
const A97: f64 = 2.01540675504778934086186788979e1;
const A98: f64 = -4.34898841810699588477366255144e1;
const A101: f64 = 4.77662536438264365890433908527e-1;
const A104: f64 = -2.48811461997166764192642586468;
const A105: f64 = -5.90290826836842996371446475743e-1;
const A106: f64 = 2.12300514481811942347288949897e1;
const A107: f64 = 1.52792336328824235832596922938e1;
const A108: f64 = -3.32882109689848629194453265587e1;
const A109: f64 = -2.03312017085086261358222928593e-2;
const A111: f64 = -9.3714243008598732571704021658e-1;
const A114: f64 = 5.18637242884406370830023853209;
const A115: f64 = 1.09143734899672957818500254654;
const A116: f64 = -8.14978701074692612513997267357;
const A117: f64 = -1.85200656599969598641566180701e1;
const A118: f64 = 2.27394870993505042818970056734e1;
const A119: f64 = 2.49360555267965238987089396762;
const A1110: f64 = -3.0467644718982195003823669022;
const A121: f64 = 2.27331014751653820792359768449;
const A124: f64 = -1.05344954667372501984066689879e1;
const A125: f64 = -2.00087205822486249909675718444;
const A126: f64 = -1.79589318631187989172765950534e1;
const A127: f64 = 2.79488845294199600508499808837e1;
const A128: f64 = -2.85899827713502369474065508674;
const A129: f64 = -8.87285693353062954433549289258;
const A1210: f64 = 1.23605671757943030647266201528e1;
const A1211: f64 = 6.43392746015763530355970484046e-1;
const A141: f64 = 5.61675022830479523392909219681e-2;
const A147: f64 = 2.53500210216624811088794765333e-1;
const A148: f64 = -2.46239037470802489917441475441e-1;
const A149: f64 = -1.24191423263816360469010140626e-1;
const A1410: f64 = 1.5329179827876569731206322685e-1;
const A1411: f64 = 8.20105229563468988491666602057e-3;
const A1412: f64 = 7.56789766054569976138603589584e-3;
const A1413: f64 = -8.298e-3;
const A151: f64 = 3.18346481635021405060768473261e-2;
const A156: f64 = 2.83009096723667755288322961402e-2;
const A157: f64 = 5.35419883074385676223797384372e-2;
const A158: f64 = -5.49237485713909884646569340306e-2;
const A1511: f64 = -1.08347328697249322858509316994e-4;
const A1512: f64 = 3.82571090835658412954920192323e-4;
const A1513: f64 = -3.40465008687404560802977114492e-4;
const A1514: f64 = 1.41312443674632500278074618366e-1;
const A161: f64 = -4.28896301583791923408573538692e-1;
const A166: f64 = -4.69762141536116384314449447206;
const A167: f64 = 7.68342119606259904184240953878;
const A168: f64 = 4.06898981839711007970213554331;
const A169: f64 = 3.56727187455281109270669543021e-1;
const A1613: f64 = -1.39902416515901462129418009734e-3;
const A1614: f64 = 2.9475147891527723389556272149;
const A1615: f64 = -9.15095847217987001081870187138;
const D41: f64 = -0.84289382761090128651353491142e1;
const D46: f64 = 0.56671495351937776962531783590;
const D47: f64 = -0.30689499459498916912797304727e1;
const D48: f64 = 0.23846676565120698287728149680e1;
const D49: f64 = 0.21170345824450282767155149946e1;
const D410: f64 = -0.87139158377797299206789907490;
const D411: f64 = 0.22404374302607882758541771650e1;
const D412: f64 = 0.63157877876946881815570249290;
const D413: f64 = -0.88990336451333310820698117400e-1;
const D414: f64 = 0.18148505520854727256656404962e2;
const D415: f64 = -0.91946323924783554000451984436e1;
const D416: f64 = -0.44360363875948939664310572000e1;
const D51: f64 = 0.10427508642579134603413151009e2;
const D56: f64 = 0.24228349177525818288430175319e3;
const D57: f64 = 0.16520045171727028198505394887e3;
const D58: f64 = -0.37454675472269020279518312152e3;
const D59: f64 = -0.22113666853125306036270938578e2;
const D510: f64 = 0.77334326684722638389603898808e1;
const D511: f64 = -0.30674084731089398182061213626e2;
const D512: f64 = -0.93321305264302278729567221706e1;
const D513: f64 = 0.15697238121770843886131091075e2;
const D514: f64 = -0.31139403219565177677282850411e2;
const D515: f64 = -0.93529243588444783865713862664e1;
const D516: f64 = 0.35816841486394083752465898540e2;
const D61: f64 = 0.19985053242002433820987653617e2;
const D66: f64 = -0.38703730874935176555105901742e3;
const D67: f64 = -0.18917813819516756882830838328e3;
const D68: f64 = 0.52780815920542364900561016686e3;
const D69: f64 = -0.11573902539959630126141871134e2;
const D610: f64 = 0.68812326946963000169666922661e1;
const D611: f64 = -0.10006050966910838403183860980e1;
const D612: f64 = 0.77771377980534432092869265740;
const D613: f64 = -0.27782057523535084065932004339e1;
const D614: f64 = -0.60196695231264120758267380846e2;
const D615: f64 = 0.84320405506677161018159903784e2;
const D616: f64 = 0.11992291136182789328035130030e2;
const D71: f64 = -0.25693933462703749003312586129e2;
const D76: f64 = -0.15418974869023643374053993627e3;
const D77: f64 = -0.23152937917604549567536039109e3;
const D78: f64 = 0.35763911791061412378285349910e3;
const D79: f64 = 0.93405324183624310003907691704e2;
const D710: f64 = -0.37458323136451633156875139351e2;
const D711: f64 = 0.10409964950896230045147246184e3;
const D712: f64 = 0.29840293426660503123344363579e2;
const D713: f64 = -0.43533456590011143754432175058e2;
const D714: f64 = 0.96324553959188282948394950600e2;
const D715: f64 = -0.39177261675615439165231486172e2;
const D716: f64 = -0.14972683625798562581422125276e3;

// Hairer's step-size control of DOP853: no PI memory (β = 0), safety 0.9, the new step within
// [h/3.003, 6h], and no growth right after a rejection. Measured on the seed gear model at
// Ω = 1.2 (50 periods, Poincaré error against rtol 1e-13), a PI term (β = 0.04, 0.08) cuts
// the rejections from about a quarter of the steps to a tenth but needs as many steps in all
// for the same accuracy (1e-8: 18.2 with β = 0, 18.0 and 17.2 with 0.04 and 0.08), so
// Hairer's controller is kept, with its published counts.
const EXPO1: f64 = 1.0 / 8.0;
const SAFE: f64 = 0.9;
const FAC1: f64 = 0.333;
const FAC2: f64 = 6.0;

/// y = x + h Σ a_j k_j over `terms` (stage index, coefficient).
#[inline(always)]
fn combine<const N: usize, const T: usize>(
    x: &[f64; N],
    h: f64,
    k: &[[f64; N]; 16],
    terms: [(usize, f64); T],
    y: &mut [f64; N],
) {
    for i in 0..N {
        let mut s = 0.0;
        for &(j, a) in &terms {
            s += a * k[j][i];
        }
        y[i] = x[i] + h * s;
    }
}

// Stage slots in `k`: 0..12 are stages 1..12 of the step, 12 the derivative at the end point
// (FSAL, the next step's stage 1), 13..16 the three extra stages of the dense output.
const FNEW: usize = 12;

/// The integrator: current point, the stages of the last accepted step, the dense-output
/// coefficients when made, and step counts. The same interface as [`super::dp5::Dp5`],
/// except that dense output may evaluate the right-hand side (so it takes the system).
#[derive(Debug, Clone)]
pub struct Dop853<const N: usize> {
    tol: Tolerances,
    n_err: usize,
    n_norm: f64,
    t: f64,
    x: [f64; N],
    /// f(t, x) at the current point.
    f: [f64; N],
    h: f64,
    reject: bool,
    t_old: f64,
    h_last: f64,
    x_old: [f64; N],
    k: [[f64; N]; 16],
    /// Dense-output coefficients of the last accepted step (valid when `dense_ready`).
    cont: [[f64; N]; 8],
    dense_ready: bool,
    accepted: u64,
    rejected: u64,
    events: bool,
    /// The forcing at the end of the last trial step (its last stage, the end derivative and
    /// the switching function share it).
    forcing_end: Forcing,
    /// The switching function at the current point, when known (events only).
    g_now: Option<f64>,
    /// The piece of the current point, whose formula the next step evaluates (events only;
    /// None: not known yet, and `f` possibly of another piece).
    piece: Option<Piece>,
    /// The piece the last accepted step was evaluated on (its dense output's extra stages).
    last_piece: Piece,
}

impl<const N: usize> Dop853<N> {
    /// Start at (t0, x0). `n_err` components (from the first) enter the error norm.
    pub fn new<S: System<N>>(
        sys: &S,
        t0: f64,
        x0: &[f64; N],
        tol: Tolerances,
        n_err: usize,
    ) -> Self {
        let mut f = [0.0; N];
        sys.rhs(t0, x0, &mut f);
        let mut me = Dop853 {
            tol,
            n_err: n_err.clamp(1, N),
            n_norm: n_err.clamp(1, N) as f64,
            t: t0,
            x: *x0,
            f,
            h: 0.0,
            reject: false,
            t_old: t0,
            h_last: 0.0,
            x_old: *x0,
            k: [[0.0; N]; 16],
            cont: [[0.0; N]; 8],
            dense_ready: false,
            accepted: 0,
            rejected: 0,
            events: false,
            forcing_end: [0.0; 4],
            g_now: None,
            piece: None,
            last_piece: ANY_PIECE,
        };
        me.h = me.initial_step(sys);
        me
    }

    /// Locate sign changes of [`System::switching`] as events (see
    /// [`super::dp5::Dp5::set_events`]). Off by default.
    pub fn set_events(&mut self, on: bool) {
        self.events = on;
        self.piece = None;
    }

    /// Divide the squared error sum by `count` instead of `n_err` (see
    /// [`super::dp5::Dp5::set_norm_count`]).
    pub fn set_norm_count(&mut self, count: usize) {
        self.n_norm = count.clamp(1, self.n_err) as f64;
    }

    /// Set the size of the next trial step.
    pub fn set_step(&mut self, h: f64) {
        self.h = h;
    }

    /// Current time.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Current state.
    pub fn x(&self) -> &[f64; N] {
        &self.x
    }

    /// Accepted steps so far.
    pub fn accepted(&self) -> u64 {
        self.accepted
    }

    /// Rejected steps so far.
    pub fn rejected(&self) -> u64 {
        self.rejected
    }

    /// Accepted and rejected steps so far.
    pub fn counts(&self) -> StepCounts {
        StepCounts {
            accepted: self.accepted,
            rejected: self.rejected,
        }
    }

    /// Size of the next trial step, as the controller chose it.
    pub fn next_step(&self) -> f64 {
        self.h
    }

    /// Start and end time of the last accepted step (equal before the first step).
    pub fn last_step(&self) -> (f64, f64) {
        (self.t_old, self.t)
    }

    /// Multiply components `range` of the current state by `factor` (see
    /// [`super::dp5::Dp5::scale`]). Dense output over the last step is invalid afterwards.
    pub fn scale(&mut self, range: std::ops::Range<usize>, factor: f64) {
        for i in range {
            self.x[i] *= factor;
            self.f[i] *= factor;
        }
        self.dense_ready = false;
        self.h_last = 0.0;
        self.g_now = None;
    }

    /// Replace the current state by `x` (same time, same next step size), re-evaluating the
    /// derivative. Dense output over the last step is invalid afterwards.
    pub fn reset_state<S: System<N>>(&mut self, sys: &S, x: &[f64; N]) {
        self.x = *x;
        sys.rhs(self.t, &self.x, &mut self.f);
        self.dense_ready = false;
        self.h_last = 0.0;
        self.g_now = None;
        self.piece = None;
    }

    /// The piece of the current point (events only), found, with `f` re-evaluated on it, when
    /// not known.
    fn current_piece<S: System<N>>(&mut self, sys: &S) -> Piece {
        *self
            .piece
            .get_or_insert_with(|| enter_piece(sys, self.t, &self.x, &mut self.f))
    }

    /// Hairer's starting step for order 8 (HNW I, §II.4).
    fn initial_step<S: System<N>>(&self, sys: &S) -> f64 {
        let (mut dnf, mut dny) = (0.0, 0.0);
        for i in 0..self.n_err {
            let sk = self.tol.atol + self.tol.rtol * self.x[i].abs();
            dnf += (self.f[i] / sk).powi(2);
            dny += (self.x[i] / sk).powi(2);
        }
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            (dny / dnf).sqrt() * 0.01
        };
        h = h.min(self.tol.h_max);
        let mut x1 = [0.0; N];
        for i in 0..N {
            x1[i] = self.x[i] + h * self.f[i];
        }
        let mut f1 = [0.0; N];
        sys.rhs(self.t + h, &x1, &mut f1);
        let mut der2 = 0.0;
        for i in 0..self.n_err {
            let sk = self.tol.atol + self.tol.rtol * self.x[i].abs();
            der2 += ((f1[i] - self.f[i]) / sk).powi(2);
        }
        let der2 = der2.sqrt() / h;
        let der12 = der2.max(dnf.sqrt());
        let h1 = if der12 <= 1e-15 {
            (h * 1e-3).max(1e-6)
        } else {
            (0.01 / der12).powf(1.0 / 8.0)
        };
        (100.0 * h).min(h1).min(self.tol.h_max).max(self.tol.h_min)
    }

    /// Take one accepted step (retrying rejected ones internally).
    pub fn step<S: System<N>>(&mut self, sys: &S) -> Result<(), IntegrationError> {
        let mut resume: Option<f64> = None;
        let mut refinements = 0;
        let (g_start, piece) = if self.events {
            let g = self.g_now.unwrap_or_else(|| sys.switching(self.t, &self.x));
            (g, self.current_piece(sys))
        } else {
            (0.0, ANY_PIECE)
        };
        loop {
            if self.accepted + self.rejected >= self.tol.max_steps {
                return Err(IntegrationError::StepBudget {
                    steps: self.accepted + self.rejected,
                });
            }
            if self.h < self.tol.h_min {
                return Err(IntegrationError::StepSizeUnderflow { t: self.t });
            }
            let h = self.h;
            let mut x_new = [0.0; N];
            let err = self.attempt(sys, h, piece, &mut x_new);
            let (mut g_end, mut end_piece) = (0.0, piece);
            if self.events {
                g_end = sys.switching_forced(self.t + h, &self.forcing_end, &x_new);
                end_piece = sys.piece(self.t + h, &self.forcing_end, &x_new);
                if traversed(piece, end_piece, g_start, g_end) {
                    self.rejected += 1;
                    self.h = 0.5 * h;
                    continue;
                }
                let h_star = self.event_step(sys, h, piece, &x_new, g_start, g_end);
                if let Some(h_star) = h_star.filter(|_| refinements < MAX_EVENT_REFINEMENTS) {
                    // The trial is wasted: count it, and step to just past the crossing.
                    self.rejected += 1;
                    resume.get_or_insert(h);
                    refinements += 1;
                    self.h = h_star;
                    continue;
                }
            }
            let fac11 = if err.is_finite() {
                err.powf(EXPO1)
            } else {
                f64::INFINITY
            };
            if err.is_finite() && err <= 1.0 {
                let fac = (fac11 / SAFE).clamp(1.0 / FAC2, 1.0 / FAC1);
                let mut h_new = (h / fac).min(self.tol.h_max);
                if self.reject {
                    h_new = h_new.min(h);
                }
                self.reject = false;
                self.accept(sys, h, piece, end_piece, x_new)?;
                self.h = h_new;
                if let Some(h_old) = resume {
                    self.h = self.h.max(h_old).min(self.tol.h_max);
                }
                if self.events {
                    self.piece = Some(end_piece);
                    self.g_now = Some(g_end);
                    self.look_ahead(h, g_start, g_end);
                }
                return Ok(());
            }
            self.rejected += 1;
            self.reject = true;
            self.h = if err.is_finite() {
                h / (1.0 / FAC1).min(fac11 / SAFE)
            } else {
                h * 0.1
            };
        }
    }

    /// Cap the next step when the switching function heads for zero (as DP5's look-ahead).
    fn look_ahead(&mut self, h: f64, g_start: f64, g_end: f64) {
        self.h = look_ahead(self.h, h, g_start, g_end, 4.0 * self.tol.h_min);
    }

    /// If the trial step of size h (stages in `self.k`, end `x_new`) crosses a sign change of
    /// the switching function, the step size that ends [`super::events::EVENT_DEPTH`] past it, by Illinois
    /// regula falsi on the trial's 7th-order interpolant (four more evaluations, on a crossing
    /// step only). The rule is DP5's ([`super::dp5::Dp5`]'s `event_step`).
    fn event_step<S: System<N>>(
        &mut self,
        sys: &S,
        h: f64,
        piece: Piece,
        x_new: &[f64; N],
        g0: f64,
        g1: f64,
    ) -> Option<f64> {
        if !crosses(g0, g1) {
            return None;
        }
        // The trial's own end derivative and dense coefficients (into scratch copies, so
        // that the last accepted step's dense output stays as it was).
        let mut k = self.k;
        sys.rhs_on(self.t + h, &self.forcing_end, piece, x_new, &mut k[FNEW]);
        let mut cont = [[0.0; N]; 8];
        let step = (self.t, &self.x, x_new, h);
        dense_coefficients(sys, step, piece, &mut k, &mut cont);
        let mut y = [0.0; N];
        let g = |s: f64| {
            interpolate(&cont, s, &mut y, N);
            sys.switching(self.t + s * h, &y)
        };
        past_crossing(g, g0, g1).map(|s| (s * h).max(4.0 * self.tol.h_min).min(h))
    }

    /// Take the trial of size h evaluated on `piece`, ending on `end_piece` (the piece of the
    /// next step's end derivative; both [`ANY_PIECE`] without events).
    fn accept<S: System<N>>(
        &mut self,
        sys: &S,
        h: f64,
        piece: Piece,
        end_piece: Piece,
        x_new: [f64; N],
    ) -> Result<(), IntegrationError> {
        if x_new.iter().any(|v| !v.is_finite()) {
            return Err(IntegrationError::NonFinite { t: self.t });
        }
        self.accepted += 1;
        self.t_old = self.t;
        self.h_last = h;
        self.x_old = self.x;
        self.x = x_new;
        self.t += h;
        self.last_piece = piece;
        // the step's own end derivative (its dense output), and the next step's first stage
        // on the piece that step is on
        sys.rhs_on(self.t, &self.forcing_end, piece, &self.x, &mut self.k[FNEW]);
        self.f = self.k[FNEW];
        if end_piece != piece {
            sys.rhs_on(self.t, &self.forcing_end, end_piece, &self.x, &mut self.f);
        }
        self.dense_ready = false;
        Ok(())
    }

    /// One trial step of size h from the current point: stages 1–12 into `self.k`, the
    /// 8th-order solution into `x_new`; returns DOP853's scaled error norm (≤ 1 accepts).
    /// The forcing of the eleven stage times is made first.
    fn attempt<S: System<N>>(
        &mut self,
        sys: &S,
        h: f64,
        piece: Piece,
        x_new: &mut [f64; N],
    ) -> f64 {
        let (t, x) = (self.t, self.x);
        let fc = [
            sys.forcing(t + C2 * h),
            sys.forcing(t + C3 * h),
            sys.forcing(t + C4 * h),
            sys.forcing(t + C5 * h),
            sys.forcing(t + C6 * h),
            sys.forcing(t + C7 * h),
            sys.forcing(t + C8 * h),
            sys.forcing(t + C9 * h),
            sys.forcing(t + C10 * h),
            sys.forcing(t + C11 * h),
            sys.forcing(t + h),
        ];
        self.forcing_end = fc[10];
        let mut y = [0.0; N];
        let k = &mut self.k;
        k[0] = self.f;
        combine(&x, h, k, [(0, A21)], &mut y);
        sys.rhs_on(t + C2 * h, &fc[0], piece, &y, &mut k[1]);
        combine(&x, h, k, [(0, A31), (1, A32)], &mut y);
        sys.rhs_on(t + C3 * h, &fc[1], piece, &y, &mut k[2]);
        combine(&x, h, k, [(0, A41), (2, A43)], &mut y);
        sys.rhs_on(t + C4 * h, &fc[2], piece, &y, &mut k[3]);
        combine(&x, h, k, [(0, A51), (2, A53), (3, A54)], &mut y);
        sys.rhs_on(t + C5 * h, &fc[3], piece, &y, &mut k[4]);
        combine(&x, h, k, [(0, A61), (3, A64), (4, A65)], &mut y);
        sys.rhs_on(t + C6 * h, &fc[4], piece, &y, &mut k[5]);
        combine(&x, h, k, [(0, A71), (3, A74), (4, A75), (5, A76)], &mut y);
        sys.rhs_on(t + C7 * h, &fc[5], piece, &y, &mut k[6]);
        combine(
            &x,
            h,
            k,
            [(0, A81), (3, A84), (4, A85), (5, A86), (6, A87)],
            &mut y,
        );
        sys.rhs_on(t + C8 * h, &fc[6], piece, &y, &mut k[7]);
        combine(
            &x,
            h,
            k,
            [(0, A91), (3, A94), (4, A95), (5, A96), (6, A97), (7, A98)],
            &mut y,
        );
        sys.rhs_on(t + C9 * h, &fc[7], piece, &y, &mut k[8]);
        combine(
            &x,
            h,
            k,
            [
                (0, A101),
                (3, A104),
                (4, A105),
                (5, A106),
                (6, A107),
                (7, A108),
                (8, A109),
            ],
            &mut y,
        );
        sys.rhs_on(t + C10 * h, &fc[8], piece, &y, &mut k[9]);
        combine(
            &x,
            h,
            k,
            [
                (0, A111),
                (3, A114),
                (4, A115),
                (5, A116),
                (6, A117),
                (7, A118),
                (8, A119),
                (9, A1110),
            ],
            &mut y,
        );
        sys.rhs_on(t + C11 * h, &fc[9], piece, &y, &mut k[10]);
        combine(
            &x,
            h,
            k,
            [
                (0, A121),
                (3, A124),
                (4, A125),
                (5, A126),
                (6, A127),
                (7, A128),
                (8, A129),
                (9, A1210),
                (10, A1211),
            ],
            &mut y,
        );
        sys.rhs_on(t + h, &fc[10], piece, &y, &mut k[11]);
        // The 8th-order slope Σ b_i k_i, kept for the 3rd-order error estimate.
        let mut slope = [0.0; N];
        for i in 0..N {
            slope[i] = B1 * k[0][i]
                + B6 * k[5][i]
                + B7 * k[6][i]
                + B8 * k[7][i]
                + B9 * k[8][i]
                + B10 * k[9][i]
                + B11 * k[10][i]
                + B12 * k[11][i];
            x_new[i] = x[i] + h * slope[i];
        }
        let (mut err5, mut err3) = (0.0, 0.0);
        for i in 0..self.n_err {
            let sk = self.tol.atol + self.tol.rtol * x[i].abs().max(x_new[i].abs());
            let e3 = slope[i] - BHH1 * k[0][i] - BHH2 * k[8][i] - BHH3 * k[11][i];
            err3 += (e3 / sk) * (e3 / sk);
            let e5 = ER1 * k[0][i]
                + ER6 * k[5][i]
                + ER7 * k[6][i]
                + ER8 * k[7][i]
                + ER9 * k[8][i]
                + ER10 * k[9][i]
                + ER11 * k[10][i]
                + ER12 * k[11][i];
            err5 += (e5 / sk) * (e5 / sk);
        }
        let mut deno = err5 + 0.01 * err3;
        if deno <= 0.0 {
            deno = 1.0;
        }
        h.abs() * err5 * (1.0 / (self.n_norm * deno)).sqrt()
    }

    /// Make the dense output of the last accepted step (three more evaluations) unless made.
    fn prepare_dense<S: System<N>>(&mut self, sys: &S) {
        if self.dense_ready || self.h_last == 0.0 {
            return;
        }
        let (x0, x1) = (self.x_old, self.x);
        let step = (self.t_old, &x0, &x1, self.h_last);
        dense_coefficients(sys, step, self.last_piece, &mut self.k, &mut self.cont);
        self.dense_ready = true;
    }

    /// Dense output: the state at `t` inside the last accepted step (7th-order continuous
    /// extension), for components `0..m`. Makes the extension on first use in a step (three
    /// evaluations of `sys`).
    pub fn dense<S: System<N>>(&mut self, sys: &S, t: f64, out: &mut [f64; N], m: usize) {
        if self.h_last == 0.0 {
            out[..m].copy_from_slice(&self.x[..m]);
            return;
        }
        self.prepare_dense(sys);
        let s = (t - self.t_old) / self.h_last;
        interpolate(&self.cont, s, out, m);
    }

    /// Step until the current time is at or past `t`, then return the state at `t` by dense
    /// output (components `0..m`).
    pub fn advance_to<S: System<N>>(
        &mut self,
        sys: &S,
        t: f64,
        out: &mut [f64; N],
        m: usize,
    ) -> Result<(), IntegrationError> {
        while self.t < t {
            self.step(sys)?;
        }
        if self.t == t {
            out[..m].copy_from_slice(&self.x[..m]);
        } else {
            self.dense(sys, t, out, m);
        }
        Ok(())
    }
}

/// The dense-output coefficients of a step of size h from (t0, x0) to x1 whose stages 1–12 and
/// end derivative are in `k` (slots 0..13): the three extra stages go into slots 13..16.
fn dense_coefficients<S: System<N>, const N: usize>(
    sys: &S,
    (t0, x0, x1, h): (f64, &[f64; N], &[f64; N], f64),
    piece: Piece,
    k: &mut [[f64; N]; 16],
    cont: &mut [[f64; N]; 8],
) {
    let mut y = [0.0; N];
    combine(
        x0,
        h,
        k,
        [
            (0, A141),
            (6, A147),
            (7, A148),
            (8, A149),
            (9, A1410),
            (10, A1411),
            (11, A1412),
            (FNEW, A1413),
        ],
        &mut y,
    );
    let t = t0 + C14 * h;
    sys.rhs_on(t, &sys.forcing(t), piece, &y, &mut k[13]);
    combine(
        x0,
        h,
        k,
        [
            (0, A151),
            (5, A156),
            (6, A157),
            (7, A158),
            (10, A1511),
            (11, A1512),
            (FNEW, A1513),
            (13, A1514),
        ],
        &mut y,
    );
    let t = t0 + C15 * h;
    sys.rhs_on(t, &sys.forcing(t), piece, &y, &mut k[14]);
    combine(
        x0,
        h,
        k,
        [
            (0, A161),
            (5, A166),
            (6, A167),
            (7, A168),
            (8, A169),
            (FNEW, A1613),
            (13, A1614),
            (14, A1615),
        ],
        &mut y,
    );
    let t = t0 + C16 * h;
    sys.rhs_on(t, &sys.forcing(t), piece, &y, &mut k[15]);
    // Rows of d: the coefficients of stages 1, 6..=12, the end derivative and stages 14..=16.
    const D: [[f64; 12]; 4] = [
        [
            D41, D46, D47, D48, D49, D410, D411, D412, D413, D414, D415, D416,
        ],
        [
            D51, D56, D57, D58, D59, D510, D511, D512, D513, D514, D515, D516,
        ],
        [
            D61, D66, D67, D68, D69, D610, D611, D612, D613, D614, D615, D616,
        ],
        [
            D71, D76, D77, D78, D79, D710, D711, D712, D713, D714, D715, D716,
        ],
    ];
    const SLOTS: [usize; 12] = [0, 5, 6, 7, 8, 9, 10, 11, FNEW, 13, 14, 15];
    for i in 0..N {
        let ydiff = x1[i] - x0[i];
        let bspl = h * k[0][i] - ydiff;
        cont[0][i] = x0[i];
        cont[1][i] = ydiff;
        cont[2][i] = bspl;
        cont[3][i] = ydiff - h * k[FNEW][i] - bspl;
        for (r, row) in D.iter().enumerate() {
            let mut s = 0.0;
            for (c, &slot) in SLOTS.iter().enumerate() {
                s += row[c] * k[slot][i];
            }
            cont[4 + r][i] = h * s;
        }
    }
}

/// The 7th-order continuous extension at fraction s of the step, components 0..m (Hairer's
/// contd8).
#[inline]
fn interpolate<const N: usize>(cont: &[[f64; N]; 8], s: f64, out: &mut [f64; N], m: usize) {
    let s1 = 1.0 - s;
    for i in 0..m.min(N) {
        let conpar = cont[4][i] + s * (cont[5][i] + s1 * (cont[6][i] + s * cont[7][i]));
        out[i] = cont[0][i] + s * (cont[1][i] + s1 * (cont[2][i] + s * (cont[3][i] + s1 * conpar)));
    }
}
