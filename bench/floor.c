/* The arithmetic floor of one musclelab training step (issue 10).
 *
 * A plain C program doing only the arithmetic of one control step of
 * fig5/fig7, with no bookkeeping: 86 Gaussian receptive fields, the actor
 * 86-18-6 (sigmoid outputs) and the critic 86-12-1 (linear output) forward
 * and backward with the TD(lambda) trace update of both layers, the forward
 * model 6-12-4 forward and backward (a plain gradient step), and one control
 * step of the plant: six muscles (tension, torque) and the two-link arm
 * (mass matrix, Coriolis terms, 2x2 solve), classic RK4 with 4 sub-steps.
 *
 * Written the way one writes it first: row-major weights, one loop per
 * formula, one exp per receptive field, libm for exp and sin/cos. The
 * state of each step feeds the next, and a checksum is printed, so that
 * nothing is optimised away.
 *
 * Build and run (see bench/README.md):
 *     cc -O3 -march=native -o floor bench/floor.c -lm && ./floor
 * It prints steps/s for three repetitions and the best as `steps_per_sec=N`.
 * `-DREAL=float` gives the same program in single precision.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#ifndef REAL
#define REAL double
#endif
typedef REAL real;

#define N_IN 10     /* learner state: 4 joint values, 6 activations */
#define N_FEAT 86   /* 15 + 15 + 10 + 10 + 6 x 6 receptive fields */
#define A_HID 18
#define A_OUT 6
#define C_HID 12
#define M_IN 6
#define M_HID 12
#define M_OUT 4

/* Receptive-field rows: count, lo, hi (width: one spacing). */
static const int row_count[N_IN] = {15, 15, 10, 10, 6, 6, 6, 6, 6, 6};
static const double row_lo[N_IN] = {-0.8, 1.2, -6, -6, 0, 0, 0, 0, 0, 0};
static const double row_hi[N_IN] = {1.2, 2.8, 6, 6, 1, 1, 1, 1, 1, 1};

/* Weights: row-major, the last column multiplies the bias unit. */
static real a_w1[A_HID][N_FEAT + 1], a_e1[A_HID][N_FEAT + 1];
static real a_w2[A_OUT][A_HID + 1], a_e2[A_OUT][A_HID + 1];
static real c_w1[C_HID][N_FEAT + 1], c_e1[C_HID][N_FEAT + 1];
static real c_w2[1][C_HID + 1], c_e2[1][C_HID + 1];
static real m_w1[M_HID][M_IN + 1];
static real m_w2[M_OUT][M_HID + 1];

#define EXP(x) (sizeof(real) == 8 ? exp(x) : expf(x))

static real sigmoid(real x) { return 1 / (1 + EXP(-x)); }

/* Gaussian receptive fields of the learner state s. */
static void features(const real *s, real *phi) {
    int k = 0;
    for (int d = 0; d < N_IN; d++) {
        real spacing = (row_hi[d] - row_lo[d]) / (row_count[d] - 1);
        for (int j = 0; j < row_count[d]; j++) {
            real z = (s[d] - (row_lo[d] + spacing * j)) / spacing;
            phi[k++] = EXP(-0.5 * z * z);
        }
    }
    phi[N_FEAT] = 1;
}

/* One hidden layer network: forward pass on x (x[n_in] = 1). */
static void forward(int n_in, int n_hid, int n_out, const real *w1, const real *w2,
                    const real *x, real *h, real *o, int sigmoid_out) {
    for (int i = 0; i < n_hid; i++) {
        real a = 0;
        for (int j = 0; j <= n_in; j++) a += w1[i * (n_in + 1) + j] * x[j];
        h[i] = sigmoid(a);
    }
    h[n_hid] = 1;
    for (int i = 0; i < n_out; i++) {
        real a = 0;
        for (int j = 0; j <= n_hid; j++) a += w2[i * (n_hid + 1) + j] * h[j];
        o[i] = sigmoid_out ? sigmoid(a) : a;
    }
}

/* Back-propagation of sum_i g_i out_i, then e = decay e + grad, w += step e
 * (e == NULL: a plain gradient step w += step grad). */
static void backward(int n_in, int n_hid, int n_out, real *w1, real *w2, real *e1, real *e2,
                     const real *x, const real *h, const real *o, const real *g,
                     int sigmoid_out, real decay, real step) {
    real dout[A_OUT > M_OUT ? A_OUT : M_OUT], dhid[A_HID];
    for (int i = 0; i < n_out; i++) dout[i] = sigmoid_out ? g[i] * o[i] * (1 - o[i]) : g[i];
    for (int j = 0; j < n_hid; j++) {
        real a = 0;
        for (int i = 0; i < n_out; i++) a += w2[i * (n_hid + 1) + j] * dout[i];
        dhid[j] = a * h[j] * (1 - h[j]);
    }
    for (int i = 0; i < n_out; i++)
        for (int j = 0; j <= n_hid; j++) {
            int k = i * (n_hid + 1) + j;
            if (e2) {
                e2[k] = decay * e2[k] + dout[i] * h[j];
                w2[k] += step * e2[k];
            } else {
                w2[k] += step * dout[i] * h[j];
            }
        }
    for (int i = 0; i < n_hid; i++)
        for (int j = 0; j <= n_in; j++) {
            int k = i * (n_in + 1) + j;
            if (e1) {
                e1[k] = decay * e1[k] + dhid[i] * x[j];
                w1[k] += step * e1[k];
            } else {
                w1[k] += step * dhid[i] * x[j];
            }
        }
}

/* The plant of MODEL.md section 1 (presets' default parameters). */
static const double moment[8] = {0.04, 0.04, 0.025, 0.025, 0.035, 0.035, 0.035, 0.035};
static const double k0 = 2021, kg = 100, b0 = 200, bg = 100, rest = 0.2;
static const double m1 = 1.59, l1 = 0.35, s1 = 0.18, i1 = 0.0163;
static const double m2 = 1.44, s2 = 0.21, i2 = 0.0164;
static const double ref[2] = {0.3, 1.9};
static double G[6][2];

static void derivative(const double *q, const double *u, double *dq) {
    double tau[2] = {0, 0};
    for (int i = 0; i < 6; i++) {
        double x = G[i][0] * (q[0] - ref[0]) + G[i][1] * (q[1] - ref[1]);
        double v = G[i][0] * q[2] + G[i][1] * q[3];
        double t = (k0 + kg * u[i]) * (x + rest * u[i]) + (b0 + bg * u[i]) * v;
        if (t < 0) t = 0;
        tau[0] -= G[i][0] * t;
        tau[1] -= G[i][1] * t;
    }
    double c = cos(q[1]), s = sin(q[1]);
    double M11 = m1 * s1 * s1 + i1 + m2 * (l1 * l1 + s2 * s2 + 2 * l1 * s2 * c) + i2;
    double M12 = m2 * (s2 * s2 + l1 * s2 * c) + i2;
    double M22 = m2 * s2 * s2 + i2;
    double h = -m2 * l1 * s2 * s;
    double r0 = tau[0] - (h * q[3] * q[3] + 2 * h * q[2] * q[3]);
    double r1 = tau[1] - (-h * q[2] * q[2]);
    double det = M11 * M22 - M12 * M12;
    dq[0] = q[2];
    dq[1] = q[3];
    dq[2] = (M22 * r0 - M12 * r1) / det;
    dq[3] = (M11 * r1 - M12 * r0) / det;
}

static void plant_step(double *q, const double *u, double dt, int substeps) {
    double h = dt / substeps;
    for (int n = 0; n < substeps; n++) {
        double k1[4], k2[4], k3[4], k4[4], t[4];
        derivative(q, u, k1);
        for (int i = 0; i < 4; i++) t[i] = q[i] + 0.5 * h * k1[i];
        derivative(t, u, k2);
        for (int i = 0; i < 4; i++) t[i] = q[i] + 0.5 * h * k2[i];
        derivative(t, u, k3);
        for (int i = 0; i < 4; i++) t[i] = q[i] + h * k3[i];
        derivative(t, u, k4);
        for (int i = 0; i < 4; i++) q[i] += h / 6 * (k1[i] + 2 * (k2[i] + k3[i]) + k4[i]);
    }
}

static double uniform(unsigned *seed) {
    *seed = *seed * 1103515245u + 12345u;
    return ((*seed >> 8) & 0xffff) / 65536.0 - 0.5;
}

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int main(int argc, char **argv) {
    long steps = argc > 1 ? atol(argv[1]) : 2000000;
    const double d[8] = {moment[0], moment[1], moment[2], moment[3],
                         moment[4], moment[5], moment[6], moment[7]};
    double g[6][2] = {{-d[0], 0}, {d[1], 0}, {0, -d[2]}, {0, d[3]}, {-d[4], -d[6]}, {d[5], d[7]}};
    for (int i = 0; i < 6; i++) G[i][0] = g[i][0], G[i][1] = g[i][1];
    unsigned seed = 1;
    for (int i = 0; i < A_HID; i++)
        for (int j = 0; j <= N_FEAT; j++) a_w1[i][j] = 0.2 * uniform(&seed);
    for (int i = 0; i < A_OUT; i++) a_w2[i][A_HID] = 1;
    for (int i = 0; i < C_HID; i++)
        for (int j = 0; j <= N_FEAT; j++) c_w1[i][j] = 0.2 * uniform(&seed);
    for (int i = 0; i < M_HID; i++)
        for (int j = 0; j <= M_IN; j++) m_w1[i][j] = uniform(&seed);
    for (int i = 0; i < M_OUT; i++)
        for (int j = 0; j <= M_HID; j++) m_w2[i][j] = uniform(&seed);

    const real decay = 0.99 * 0.7;
    double best = 0, checksum = 0;
    for (int rep = 0; rep < 3; rep++) {
        double q[4] = {0.3, 1.9, 0, 0};
        real u[6] = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5};
        real s[N_IN], phi[N_FEAT + 1], ah[A_HID + 1], ao[A_OUT], ch[C_HID + 1], co[1];
        real mx[M_IN + 1], mh[M_HID + 1], mo[M_OUT];
        double t0 = now();
        for (long t = 0; t < steps; t++) {
            if (t % 150 == 0) q[0] = 0.3, q[1] = 1.9, q[2] = q[3] = 0; /* a new trial */
            for (int i = 0; i < 4; i++) s[i] = q[i];
            for (int i = 0; i < 6; i++) s[4 + i] = u[i];
            features(s, phi);
            forward(N_FEAT, A_HID, A_OUT, &a_w1[0][0], &a_w2[0][0], phi, ah, ao, 1);
            forward(N_FEAT, C_HID, 1, &c_w1[0][0], &c_w2[0][0], phi, ch, co, 0);
            real explore[A_OUT], one = 1;
            for (int i = 0; i < A_OUT; i++) explore[i] = 0.1 * uniform(&seed);
            real delta = 0.01 * co[0];
            backward(N_FEAT, C_HID, 1, &c_w1[0][0], &c_w2[0][0], &c_e1[0][0], &c_e2[0][0], phi,
                     ch, co, &one, 0, decay, 0.1 * delta);
            backward(N_FEAT, A_HID, A_OUT, &a_w1[0][0], &a_w2[0][0], &a_e1[0][0], &a_e2[0][0],
                     phi, ah, ao, explore, 1, decay, 0.15 * delta);
            double uu[6];
            for (int i = 0; i < 6; i++) {
                u[i] = ao[i] + explore[i];
                u[i] = u[i] < 0 ? 0 : u[i] > 1 ? 1 : u[i];
                uu[i] = u[i];
            }
            double q0[4] = {q[0], q[1], q[2], q[3]};
            plant_step(q, uu, 0.01, 4);
            /* forward model on the transition just made */
            for (int i = 0; i < 4; i++) mx[i] = q0[i];
            mx[4] = uu[0] - uu[1];
            mx[5] = uu[2] - uu[3];
            mx[M_IN] = 1;
            forward(M_IN, M_HID, M_OUT, &m_w1[0][0], &m_w2[0][0], mx, mh, mo, 0);
            real err[M_OUT];
            for (int i = 0; i < M_OUT; i++) err[i] = (q[i] - q0[i]) - mo[i];
            backward(M_IN, M_HID, M_OUT, &m_w1[0][0], &m_w2[0][0], NULL, NULL, mx, mh, mo, err, 0,
                     0, 0.1);
            checksum += q[0] + co[0];
        }
        double rate = steps / (now() - t0);
        printf("rep %d: %.0f steps/s\n", rep + 1, rate);
        if (rate > best) best = rate;
    }
    printf("checksum=%g\n", checksum);
    printf("precision=%s\n", sizeof(real) == 8 ? "f64" : "f32");
    printf("steps_per_sec=%.0f\n", best);
    return 0;
}
