/* Brute-force reference for `gearsweep boundaries` (docs/boundaries.md): the 5-DOF gear model of
 * docs/model.md §9, written again from the equations there, integrated by the classical
 * fixed-step fourth-order Runge-Kutta method (no events, no step control: nothing shared with the
 * engine's adaptive DOP853 and its kink events), continued up and down in Omega at fixed steps.
 *
 * For each key value (f_m or f_a) it sweeps Omega from A up to B and from B down to A in steps
 * dOmega, each Omega started from the previous one's state at the section (mesh phase 0), runs
 * whole forcing periods until the section points repeat with a period n <= 8 to TOL, and prints
 * one line per Omega:
 *   value dir omega n periods_run p0 dp0 pmin pabsmin split
 * dir +1 up, -1 down; p0, dp0 the section point; pmin, pabsmin the minimum of p and |p| over the
 * orbit (at every Runge-Kutta node); split = max |p_k - p_0| over the n section points
 * (n = 0 when the points never repeated).
 *
 * usage: boundaries-reference KEY "V1 V2 ..." A B DOMEGA STEPS_PER_PERIOD PARAMS_FILE
 * PARAMS_FILE: lines "name value" (# starts a comment line): f_a f_m zeta_m support_stiffness support_damping mu_p mu_g
 * tan_beta_b kbar_a0, and kbar_a N / kbar_b N lines (harmonic N from 1).  */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NH 32
#define MAXN 8
#define TOL 1e-9
#define MINP 40
#define MAXP 6000

typedef struct {
    double fa, fm, zeta, ks, cs, mup, mug, tb, omega;
    double a0, a[NH + 1], b[NH + 1];
    int nh;
} Par;

static double kbar(const Par *P, double th) {
    double k = P->a0;
    for (int n = 1; n <= P->nh; n++) k += P->a[n] * cos(n * th) + P->b[n] * sin(n * th);
    return k;
}

/* x: q yp yg zp zg, then their rates */
static double deflection(const Par *P, double t, const double *x, double *dp) {
    double th = P->omega * t;
    double p = x[0] + x[1] - x[2] + (x[3] - x[4]) * P->tb - P->fm * cos(th);
    *dp = x[5] + x[6] - x[7] + (x[8] - x[9]) * P->tb + P->fm * P->omega * sin(th);
    return p;
}

static void rhs(const Par *P, double t, const double *x, double *d) {
    double dp, p = deflection(P, t, x, &dp);
    double f = p > 1.0 ? p - 1.0 : (p < -1.0 ? p + 1.0 : 0.0);
    double F = kbar(P, P->omega * t) * f + 2.0 * P->zeta * dp;
    for (int i = 0; i < 5; i++) d[i] = x[5 + i];
    d[5] = P->fa - F;
    d[6] = -P->cs * x[6] - P->ks * x[1] - P->mup * F;
    d[7] = -P->cs * x[7] - P->ks * x[2] + P->mug * F;
    d[8] = -P->cs * x[8] - P->ks * x[3] - P->mup * F * P->tb;
    d[9] = -P->cs * x[9] - P->ks * x[4] + P->mug * F * P->tb;
}

static void rk4(const Par *P, double t, double h, double *x) {
    double k1[10], k2[10], k3[10], k4[10], y[10];
    rhs(P, t, x, k1);
    for (int i = 0; i < 10; i++) y[i] = x[i] + 0.5 * h * k1[i];
    rhs(P, t + 0.5 * h, y, k2);
    for (int i = 0; i < 10; i++) y[i] = x[i] + 0.5 * h * k2[i];
    rhs(P, t + 0.5 * h, y, k3);
    for (int i = 0; i < 10; i++) y[i] = x[i] + h * k3[i];
    rhs(P, t + h, y, k4);
    for (int i = 0; i < 10; i++) x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

/* One forcing period from the section; min p and min |p| over its nodes. */
static void period(const Par *P, int steps, double *x, double *pmin, double *pabs) {
    double T = 2.0 * M_PI / P->omega, h = T / steps, dp;
    for (int s = 0; s < steps; s++) {
        rk4(P, s * h, h, x);
        double p = deflection(P, (s + 1) * h, x, &dp);
        if (p < *pmin) *pmin = p;
        if (fabs(p) < *pabs) *pabs = fabs(p);
    }
}

/* The smallest n <= MAXN whose last 3n section points repeat to TOL, else 0. */
static int repeats(double (*sec)[2], int k) {
    double scale = 1.0;
    for (int j = k - 3 * MAXN; j < k; j++)
        if (j >= 0) scale = fmax(scale, fmax(fabs(sec[j][0]), fabs(sec[j][1])));
    for (int n = 1; n <= MAXN; n++) {
        if (k < 4 * n) return 0;
        double d = 0.0;
        for (int j = k - 3 * n; j < k; j++)
            d = fmax(d, fmax(fabs(sec[j][0] - sec[j - n][0]), fabs(sec[j][1] - sec[j - n][1])));
        if (d <= TOL * scale) return n;
    }
    return 0;
}

static void one_omega(const Par *P, int steps, double *x, double value, int dir) {
    static double sec[MAXP][2];
    double pmin = 1e300, pabs = 1e300, dp;
    int k, n = 0;
    for (k = 0; k < MAXP; k++) {
        period(P, steps, x, &pmin, &pabs);
        sec[k][0] = deflection(P, 0.0, x, &dp);
        sec[k][1] = dp;
        if (k + 1 >= MINP && (k + 1) % 8 == 0 && (n = repeats(sec, k + 1)) > 0) break;
    }
    int run = k < MAXP ? k + 1 : MAXP;
    int m = n > 0 ? n : 1;
    pmin = 1e300;
    pabs = 1e300;
    double split = 0.0, p0 = 0.0, dp0 = 0.0;
    for (int j = 0; j < m; j++) {
        period(P, steps, x, &pmin, &pabs);
        double pj = deflection(P, 0.0, x, &dp);
        if (j == 0) {
            p0 = pj;
            dp0 = dp;
        }
        split = fmax(split, fabs(pj - p0));
    }
    printf("%.6f %d %.6f %d %d %.10f %.10f %.10f %.10f %.3e\n", value, dir, P->omega, n, run, p0,
           dp0, pmin, pabs, split);
}

static void read_params(const char *path, Par *P) {
    FILE *f = fopen(path, "r");
    if (!f) {
        perror(path);
        exit(2);
    }
    char name[64];
    double v;
    int n;
    memset(P, 0, sizeof *P);
    while (fscanf(f, "%63s", name) == 1) {
        if (name[0] == '#') {
            int c;
            while ((c = fgetc(f)) != EOF && c != '\n') continue;
            continue;
        }
        if (!strcmp(name, "kbar_a") || !strcmp(name, "kbar_b")) {
            if (fscanf(f, "%d %lf", &n, &v) != 2 || n < 1 || n > NH) exit(2);
            (name[5] == 'a' ? P->a : P->b)[n] = v;
            if (n > P->nh) P->nh = n;
            continue;
        }
        if (fscanf(f, "%lf", &v) != 1) exit(2);
        if (!strcmp(name, "f_a")) P->fa = v;
        else if (!strcmp(name, "f_m")) P->fm = v;
        else if (!strcmp(name, "zeta_m")) P->zeta = v;
        else if (!strcmp(name, "support_stiffness")) P->ks = v;
        else if (!strcmp(name, "support_damping")) P->cs = v;
        else if (!strcmp(name, "mu_p")) P->mup = v;
        else if (!strcmp(name, "mu_g")) P->mug = v;
        else if (!strcmp(name, "tan_beta_b")) P->tb = v;
        else if (!strcmp(name, "kbar_a0")) P->a0 = v;
        else {
            fprintf(stderr, "unknown parameter %s\n", name);
            exit(2);
        }
    }
    fclose(f);
}

int main(int argc, char **argv) {
    if (argc != 8) {
        fprintf(stderr, "usage: %s f_m|f_a \"V1 V2 ...\" A B DOMEGA STEPS PARAMS\n", argv[0]);
        return 2;
    }
    Par P;
    read_params(argv[7], &P);
    double a = atof(argv[3]), b = atof(argv[4]), dw = atof(argv[5]);
    int steps = atoi(argv[6]), count = (int)floor((b - a) / dw + 0.5);
    char *list = strdup(argv[2]);
    for (char *tok = strtok(list, " "); tok; tok = strtok(NULL, " ")) {
        double value = atof(tok);
        if (!strcmp(argv[1], "f_m")) P.fm = value;
        else P.fa = value;
        for (int dir = 1; dir >= -1; dir -= 2) {
            double x[10] = {1.0 + P.fa, 0, 0, 0, 0, 0, 0, 0, 0, 0};
            for (int i = 0; i <= count; i++) {
                P.omega = dir > 0 ? a + i * dw : b - i * dw;
                one_omega(&P, steps, x, value, dir);
            }
        }
        fflush(stdout);
    }
    free(list);
    return 0;
}
