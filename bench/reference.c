/* A straightforward serial C implementation of the first-order three-point
 * KFVS scheme with Kaniel's or the Maxwellian splitting, the yardstick of
 * `kfvs bench`.
 *
 * Same problem and work as `kfvs bench --flux kaniel|maxwell --n N --steps S`: the seed
 * case (gamma = 3, (rho,u,p) = (2,0,4)|(1,0,1)) on N cells of [0,1],
 * transmissive ends, CFL 0.8 against |u| + xi_max sqrt(T) (sqrt3 or 3), S steps. Written the
 * way a textbook code is: primitive variables and split fluxes per cell into
 * arrays, then the update, then the time step, one pass each.
 *
 *   gcc -O3 -o /tmp/kfvs_reference bench/reference.c -lm
 *   /tmp/kfvs_reference 1000000 100 [kaniel|maxwell]   # prints cells_per_s=...
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#define SQRT3 1.7320508075688772

static void kaniel_split(double rho, double m, double e, double gamma, double fp[3], double fm[3]) {
    double u = m / rho;
    double p = (gamma - 1.0) * (e - 0.5 * m * u);
    double t = p / rho, a = sqrt(t), s = u / a;
    double internal = t / (gamma - 1.0) - 0.5 * t;
    double l = fmin(fmax(-s, -SQRT3), SQRT3);
    for (int half = 0; half < 2; half++) {
        /* plus half: xi in [l, sqrt3]; minus half: xi in [-sqrt3, l] */
        double lo = half == 0 ? l : -SQRT3, hi = half == 0 ? SQRT3 : l;
        double k = 1.0 / (2.0 * SQRT3);
        double m0 = k * (hi - lo);
        double m1 = k * (hi * hi - lo * lo) / 2.0;
        double m2 = k * (hi * hi * hi - lo * lo * lo) / 3.0;
        double m3 = k * (hi * hi * hi * hi - lo * lo * lo * lo) / 4.0;
        double mass = rho * (u * m0 + a * m1);
        double mom = rho * (u * u * m0 + 2.0 * u * a * m1 + t * m2);
        double en = 0.5 * rho * (u * u * u * m0 + 3.0 * u * u * a * m1 + 3.0 * u * t * m2 + a * t * m3) + internal * mass;
        double *f = half == 0 ? fp : fm;
        f[0] = mass; f[1] = mom; f[2] = en;
    }
}

/* Maxwell (EFM) split fluxes in the closed form of Pullin / Mandal & Deshpande. */
static void maxwell_split(double rho, double m, double e, double gamma, double fp[3], double fm[3]) {
    double u = m / rho;
    double p = (gamma - 1.0) * (e - 0.5 * m * u);
    double beta = rho / (2.0 * p), s = u * sqrt(beta);
    double ap = 0.5 * erfc(-s), am = 0.5 * erfc(s);
    double b = exp(-s * s) / (2.0 * sqrt(M_PI * beta));
    fp[0] = rho * u * ap + rho * b;
    fm[0] = rho * u * am - rho * b;
    fp[1] = (p + rho * u * u) * ap + rho * u * b;
    fm[1] = (p + rho * u * u) * am - rho * u * b;
    fp[2] = (e + p) * u * ap + (e + 0.5 * p) * b;
    fm[2] = (e + p) * u * am - (e + 0.5 * p) * b;
}

int main(int argc, char **argv) {
    long n = argc > 1 ? atol(argv[1]) : 1000000;
    int steps = argc > 2 ? atoi(argv[2]) : 100;
    int maxwell = argc > 3 && argv[3][0] == 'm';
    double xi_max = maxwell ? 3.0 : SQRT3;
    double gamma = 3.0, cfl = 0.8, dx = 1.0 / n;
    long len = n + 2;
    double *u[3], *fp[3], *fm[3];
    for (int k = 0; k < 3; k++) {
        u[k] = malloc(len * sizeof(double));
        fp[k] = malloc(len * sizeof(double));
        fm[k] = malloc(len * sizeof(double));
    }
    for (long i = 1; i <= n; i++) {
        double x = (i - 0.5) * dx;
        double rho = x < 0.5 ? 2.0 : 1.0, p = x < 0.5 ? 4.0 : 1.0;
        u[0][i] = rho; u[1][i] = 0.0; u[2][i] = p / (gamma - 1.0);
    }
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    double checksum = 0.0;
    for (int step = 0; step < steps; step++) {
        for (int k = 0; k < 3; k++) { u[k][0] = u[k][1]; u[k][n + 1] = u[k][n]; }
        double smax = 0.0;
        for (long i = 1; i <= n; i++) {
            double v = u[1][i] / u[0][i];
            double p = (gamma - 1.0) * (u[2][i] - 0.5 * u[1][i] * v);
            double s = fabs(v) + xi_max * sqrt(p / u[0][i]);
            if (s > smax) smax = s;
        }
        double dt_dx = cfl / smax;
        for (long i = 0; i < len; i++) {
            double a[3], b[3];
            if (maxwell)
                maxwell_split(u[0][i], u[1][i], u[2][i], gamma, a, b);
            else
                kaniel_split(u[0][i], u[1][i], u[2][i], gamma, a, b);
            for (int k = 0; k < 3; k++) { fp[k][i] = a[k]; fm[k][i] = b[k]; }
        }
        for (long i = 1; i <= n; i++)
            for (int k = 0; k < 3; k++)
                u[k][i] -= dt_dx * (fp[k][i] + fm[k][i + 1] - fp[k][i - 1] - fm[k][i]);
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    for (long i = 1; i <= n; i++) checksum += u[0][i];
    double secs = (t1.tv_sec - t0.tv_sec) + 1e-9 * (t1.tv_nsec - t0.tv_nsec);
    printf("reference-c %s n=%ld steps=%d cells_per_s=%.4e mass=%.15f\n", maxwell ? "maxwell" : "kaniel", n, steps, n * (double)steps / secs, checksum * dx);
    return 0;
}
