//! Dormand–Prince 8(5,3) as data for the one Runge–Kutta driver ([`super::integrator`]):
//! Hairer's DOP853 (Hairer, Nørsett & Wanner, *Solving ODEs I*, 2nd ed., §II.5 and §II.10) —
//! its tableau, the blend of its 5th- and 3rd-order embedded error estimates and its
//! 7th-order continuous extension (its step-size control is in [`super::control`]) — the
//! default integrator (`dynamics.integrator.method = "dop853"`; [`super::dp5`] is the
//! other) of model §9.
//! Poincaré points, the kink events and the stages on their step's piece are the driver's,
//! the same for both pairs. (On one piece an 8th-order step is smooth: the stage states of a
//! step that ends just past a kink reach beyond it, and on the other side's formula they gave
//! errors 100–1000 times the tolerance, measured, docs/dynamics.md.)
//!
//! A step is 12 stages, 11 new evaluations plus the end-point derivative of an accepted step
//! (FSAL; the error estimate does not read it, so a rejected trial does not evaluate it). The
//! continuous extension needs three more evaluations; the driver makes them only for a step in
//! which it is asked for (a section, a sample or an event), as DOP853 does with IOUT = 3.
//!
//! The coefficients are those of Hairer's `dop853.f` (Dormand & Prince 1980, Prince & Dormand
//! 1981, dense output of HNW I §II.6), as published with the code; the driver's published
//! counts on the Van der Pol equation pin this implementation ([`super::reference::vdpol`]).

// Index loops mirror the published algorithm term by term; the digits are the published ones.
#![allow(clippy::needless_range_loop, clippy::excessive_precision)]

use super::tableau::{Norm, Pair, Row, Sum, Tableau, SLOTS};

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

/// Slot of the end-point derivative: stages 1–12 are slots 0..12, the end derivative (the
/// next step's stage 1) slot 12, the three stages of the continuous extension 13..16.
const END: usize = 12;

/// The rows of d: the coefficients of stages 1, 6..=12, the end derivative and stages 14..=16.
const D4: [(usize, f64); 12] = [
    (0, D41),
    (5, D46),
    (6, D47),
    (7, D48),
    (8, D49),
    (9, D410),
    (10, D411),
    (11, D412),
    (END, D413),
    (13, D414),
    (14, D415),
    (15, D416),
];
const D5: [(usize, f64); 12] = [
    (0, D51),
    (5, D56),
    (6, D57),
    (7, D58),
    (8, D59),
    (9, D510),
    (10, D511),
    (11, D512),
    (END, D513),
    (13, D514),
    (14, D515),
    (15, D516),
];
const D6: [(usize, f64); 12] = [
    (0, D61),
    (5, D66),
    (6, D67),
    (7, D68),
    (8, D69),
    (9, D610),
    (10, D611),
    (11, D612),
    (END, D613),
    (13, D614),
    (14, D615),
    (15, D616),
];
const D7: [(usize, f64); 12] = [
    (0, D71),
    (5, D76),
    (6, D77),
    (7, D78),
    (8, D79),
    (9, D710),
    (10, D711),
    (11, D712),
    (END, D713),
    (13, D714),
    (14, D715),
    (15, D716),
];

/// DOP853: twelve stages (each sum from its first product, the further terms fused), the
/// 8th-order solution, and the continuous extension's three stages and four rows of d beyond
/// the shared four.
const TABLEAU: Tableau = Tableau {
    order: 8,
    c: &[C2, C3, C4, C5, C6, C7, C8, C9, C10, C11, 1.0],
    a: &[
        Row::new(Sum::Terms, &[(0, A21)]),
        Row::new(Sum::Terms, &[(0, A31), (1, A32)]),
        Row::new(Sum::Terms, &[(0, A41), (2, A43)]),
        Row::new(Sum::Terms, &[(0, A51), (2, A53), (3, A54)]),
        Row::new(Sum::Terms, &[(0, A61), (3, A64), (4, A65)]),
        Row::new(Sum::Terms, &[(0, A71), (3, A74), (4, A75), (5, A76)]),
        Row::new(
            Sum::Terms,
            &[(0, A81), (3, A84), (4, A85), (5, A86), (6, A87)],
        ),
        Row::new(
            Sum::Terms,
            &[(0, A91), (3, A94), (4, A95), (5, A96), (6, A97), (7, A98)],
        ),
        Row::new(
            Sum::Terms,
            &[
                (0, A101),
                (3, A104),
                (4, A105),
                (5, A106),
                (6, A107),
                (7, A108),
                (8, A109),
            ],
        ),
        Row::new(
            Sum::Terms,
            &[
                (0, A111),
                (3, A114),
                (4, A115),
                (5, A116),
                (6, A117),
                (7, A118),
                (8, A119),
                (9, A1110),
            ],
        ),
        Row::new(
            Sum::Terms,
            &[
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
        ),
    ],
    b: Row::new(
        Sum::Terms,
        &[
            (0, B1),
            (5, B6),
            (6, B7),
            (7, B8),
            (8, B9),
            (9, B10),
            (10, B11),
            (11, B12),
        ],
    ),
    end_in_error: false,
    dense_stages: &[
        (
            C14,
            Row::new(
                Sum::Terms,
                &[
                    (0, A141),
                    (6, A147),
                    (7, A148),
                    (8, A149),
                    (9, A1410),
                    (10, A1411),
                    (11, A1412),
                    (END, A1413),
                ],
            ),
        ),
        (
            C15,
            Row::new(
                Sum::Terms,
                &[
                    (0, A151),
                    (5, A156),
                    (6, A157),
                    (7, A158),
                    (10, A1511),
                    (11, A1512),
                    (END, A1513),
                    (13, A1514),
                ],
            ),
        ),
        (
            C16,
            Row::new(
                Sum::Terms,
                &[
                    (0, A161),
                    (5, A166),
                    (6, A167),
                    (7, A168),
                    (8, A169),
                    (END, A1613),
                    (13, A1614),
                    (14, A1615),
                ],
            ),
        ),
    ],
    dense_rows: &[
        Row::new(Sum::Terms, &D4),
        Row::new(Sum::Terms, &D5),
        Row::new(Sum::Terms, &D6),
        Row::new(Sum::Terms, &D7),
    ],
};

/// DOP853 for the driver ([`TABLEAU`] and its error estimate).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dop853;

impl Pair for Dop853 {
    const TABLEAU: Tableau = TABLEAU;

    /// DOP853's error norm: the 5th-order estimate, its norm divided by that of the blend
    /// with the 3rd-order one (from the 8th-order slope), err5 / √(err5 + 0.01 err3). Each
    /// component is scaled by atol + rtol·max(|x|, |x_new|). Both estimates in one pass, the
    /// scaled terms four components at a time (one AVX register, divisions included), each
    /// estimate's terms and the scale by fused multiply-adds (`f64::mul_add`, in Hairer's
    /// order), the squares then added one component after the other as Hairer's loop adds
    /// them.
    #[inline(always)]
    fn error_norm<const N: usize>(
        k: &[[f64; N]; SLOTS],
        x: &[f64; N],
        x_new: &[f64; N],
        slope: &[f64; N],
        h: f64,
        norm: &Norm,
    ) -> f64 {
        let (mut err5, mut err3) = (0.0, 0.0);
        let m = norm.n_err.min(N);
        let mut c = 0;
        while c + LANES <= N && c < m {
            let (t3, t5) = scaled_squares::<N, LANES>(k, x, x_new, slope, norm, c);
            for l in 0..LANES.min(m - c) {
                err3 += t3[l];
                err5 += t5[l];
            }
            c += LANES;
        }
        while c < m {
            let (t3, t5) = scaled_squares::<N, 1>(k, x, x_new, slope, norm, c);
            err3 += t3[0];
            err5 += t5[0];
            c += 1;
        }
        let mut deno = err5 + 0.01 * err3;
        if deno <= 0.0 {
            deno = 1.0;
        }
        h.abs() * err5 * (1.0 / (norm.n_norm * deno)).sqrt()
    }
}

/// Components of the error norm scaled together (one AVX register).
const LANES: usize = 4;

/// The squared scaled 3rd- and 5th-order error estimates of components `c..c + L`.
#[inline(always)]
fn scaled_squares<const N: usize, const L: usize>(
    k: &[[f64; N]; SLOTS],
    x: &[f64; N],
    x_new: &[f64; N],
    slope: &[f64; N],
    norm: &Norm,
    c: usize,
) -> ([f64; L], [f64; L]) {
    let (mut t3, mut t5) = ([0.0; L], [0.0; L]);
    for l in 0..L {
        let i = c + l;
        let sk = norm.rtol.mul_add(x[i].abs().max(x_new[i].abs()), norm.atol);
        let e3 = (-BHH3).mul_add(
            k[11][i],
            (-BHH2).mul_add(k[8][i], (-BHH1).mul_add(k[0][i], slope[i])),
        );
        let mut e5 = ER1 * k[0][i];
        for (j, er) in [
            (5, ER6),
            (6, ER7),
            (7, ER8),
            (8, ER9),
            (9, ER10),
            (10, ER11),
            (11, ER12),
        ] {
            e5 = er.mul_add(k[j][i], e5);
        }
        let (q3, q5) = (e3 / sk, e5 / sk);
        t3[l] = q3 * q3;
        t5[l] = q5 * q5;
    }
    (t3, t5)
}
