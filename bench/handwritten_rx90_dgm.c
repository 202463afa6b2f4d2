/* Hand-written closed-form DGM of the Staubli RX-90, transcribed from the course's
 * example 2 with the obvious factorizations; the reference that the generated rx90_dgm is
 * timed against. D3 = RL4 = 0.45 m as in robots/rx90.yaml. */
#include <math.h>

void hand_rx90_dgm(const double q[6], double T[16])
{
    const double D3 = 0.45, RL4 = 0.45;
    const double C1 = cos(q[0]), S1 = sin(q[0]);
    const double C2 = cos(q[1]), S2 = sin(q[1]);
    const double C23 = cos(q[1] + q[2]), S23 = sin(q[1] + q[2]);
    const double C4 = cos(q[3]), S4 = sin(q[3]);
    const double C5 = cos(q[4]), S5 = sin(q[4]);
    const double C6 = cos(q[5]), S6 = sin(q[5]);
    const double C5C6 = C5 * C6, C5S6 = C5 * S6;
    const double a = C4 * C5C6 - S4 * S6;     /* C4C5C6 - S4S6 */
    const double b = S4 * C5C6 + C4 * S6;     /* S4C5C6 + C4S6 */
    const double c = C4 * C5S6 + S4 * C6;     /* C4C5S6 + S4C6 */
    const double e = S4 * C5S6 - C4 * C6;     /* S4C5S6 - C4C6 */
    const double u = C23 * a - S23 * S5 * C6;
    const double v = -C23 * c + S23 * S5 * S6;
    const double w = C23 * C4 * S5 + S23 * C5;
    const double S4S5 = S4 * S5;
    const double p = S23 * RL4 - C2 * D3;
    T[0] = C1 * u - S1 * b;  T[1] = C1 * v + S1 * e;  T[2] = -C1 * w + S1 * S4S5;  T[3] = -C1 * p;
    T[4] = S1 * u + C1 * b;  T[5] = S1 * v - C1 * e;  T[6] = -S1 * w - C1 * S4S5;  T[7] = -S1 * p;
    T[8] = S23 * a + C23 * S5 * C6;
    T[9] = -S23 * c - C23 * S5 * S6;
    T[10] = -S23 * C4 * S5 + C23 * C5;
    T[11] = C23 * RL4 + S2 * D3;
    T[12] = 0; T[13] = 0; T[14] = 0; T[15] = 1;
}
