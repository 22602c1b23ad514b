/* VFP/NEON arithmetic with known results (single and double precision, libm, a vectorisable loop). Prints the
 * values with fixed precision and "vfp_arith: N/N ok"; exits 0 when all are within tolerance. */
#include <arm_neon.h>
#include <math.h>
#include <stdio.h>

#include "bsp/bsp.h"

static int checks, passed;

static void check(const char* what, double got, double want, double tol)
{
    ++checks;
    const int ok = fabs(got - want) <= tol;
    passed += ok;
    printf("%-12s %.9f %s\n", what, got, ok ? "ok" : "WRONG");
}

static volatile float xf = 1.5f, yf = -0.25f;
static volatile double xd = 2.0, yd = 3.0;

int main(void)
{
    check("fadd", xf + yf, 1.25, 0);
    check("fmul", xf * yf, -0.375, 0);
    check("fdiv", xf / yf, -6.0, 0);
    check("fma", fmaf(xf, yf, 1.0f), 0.625, 0);
    check("sqrt2", sqrt(xd), 1.414213562, 1e-9);
    check("pow", pow(xd, yd), 8.0, 1e-12);
    check("sin", sin(xd), 0.909297427, 1e-9);
    check("exp", exp(yd), 20.085536923, 1e-9);
    check("atan2", atan2(yd, xd), 0.982793723, 1e-9);
    check("i2f", (float)(int)(yd * 1000.5), 3001.0, 0);
    check("f2i", (double)(int)(-7.9 * xd), -15.0, 0);

    /* NEON: four lanes at a time with intrinsics. */
    static const float a4[4] = {1.0f, 2.0f, 3.0f, 4.0f}, b4[4] = {0.5f, 0.25f, 2.0f, -1.0f};
    float r4[4];
    vst1q_f32(r4, vmlaq_f32(vld1q_f32(a4), vld1q_f32(a4), vld1q_f32(b4))); /* a + a*b */
    check("neon mla", r4[0] + 10 * r4[1] + 100 * r4[2] + 1000 * r4[3], 1.5 + 25 + 900 + 0, 0);

    /* A plain loop: dot product of 256 floats. */
    static float v[256], w[256];
    for (int i = 0; i < 256; ++i) {
        v[i] = (float)i * 0.5f;
        w[i] = 2.0f;
    }
    float dot = 0;
    for (int i = 0; i < 256; ++i) dot += v[i] * w[i];
    check("dot256", dot, 32640.0, 0);
    printf("vfp_arith: %d/%d ok\n", passed, checks);
    return passed == checks ? 0 : 1;
}
