/* A 1 kHz computed-torque loop on the Franka Panda, with the generated code only:
 * panda_ctc_step computes the torque (eqs. [159]-[161] of the course) and panda_ddm
 * integrates the robot in its place (semi-implicit Euler), as a controller test bench does.
 *
 *   cc -std=c99 -O2 -I generated/panda examples/controller.c generated/panda/panda.c -lm
 *
 * Prints the largest tracking error of a 1 s move; no allocation, no globals. */
#include <math.h>
#include <stdio.h>
#include "panda.h"

#define N 7

int main(void)
{
    const double dt = 1e-3, omega = 20.0;
    double q[N] = {0.0, -0.5, 0.0, -2.0, 0.0, 1.6, 0.8}, qd[N] = {0};
    double q0[N], kp[N], kd[N], worst = 0.0;
    for (int j = 0; j < N; ++j) {
        q0[j] = q[j];
        kp[j] = omega * omega; /* double pole at -omega */
        kd[j] = 2.0 * omega;
    }
    for (int k = 0; k <= 1000; ++k) {
        const double t = k * dt;
        double q_des[N], qd_des[N], qdd_des[N], tau[N], qdd[N];
        for (int j = 0; j < N; ++j) { /* a smooth 0.3 rad move of every joint */
            const double s = 0.5 - 0.5 * cos(3.14159265358979 * t);
            q_des[j] = q0[j] + 0.3 * s;
            qd_des[j] = 0.3 * 0.5 * 3.14159265358979 * sin(3.14159265358979 * t);
            qdd_des[j] = 0.3 * 0.5 * 3.14159265358979 * 3.14159265358979
                         * cos(3.14159265358979 * t);
        }
        panda_ctc_step(q, qd, q_des, qd_des, qdd_des, kp, kd, tau);
        if (panda_ddm(q, qd, tau, qdd) != 0) {
            fprintf(stderr, "singular inertia matrix\n");
            return 1;
        }
        for (int j = 0; j < N; ++j) {
            qd[j] += dt * qdd[j];
            q[j] += dt * qd[j];
            const double e = fabs(q[j] - q_des[j]);
            if (e > worst) worst = e;
        }
    }
    printf("largest tracking error: %.3e rad\n", worst);
    return worst < 1e-2 ? 0 : 1;
}
