/* The controlled point mass of the FIP example, shared by the tool (fip-mass-tool, C++) and the in-process FMU
 * (mass_native, C), so that both compute bit for bit the same numbers. Both targets build with
 * -ffp-contract=off: a fused multiply-add in one of them would change the last bits.
 *
 *   m·v' = F − d·v,  x' = v
 *
 * integrated over each communication step h by one semi-implicit (symplectic) Euler step: the velocity first,
 * then the position with the new velocity. */
#ifndef ADAS_FIP_EXAMPLES_MASS_DYNAMICS_H
#define ADAS_FIP_EXAMPLES_MASS_DYNAMICS_H

/* Below this speed [m/s] the mass counts as not moving. */
#define MASS_MOVING_THRESHOLD 1e-6

typedef struct {
    double position; /* m */
    double velocity; /* m/s */
} mass_state;

/* One step of length h [s] under force [N], for mass [kg] > 0 and damping [N·s/m]. */
static inline void mass_step(mass_state* s, double force, double mass, double damping, double h)
{
    const double acceleration = (force - damping * s->velocity) / mass;
    s->velocity = s->velocity + h * acceleration;
    s->position = s->position + h * s->velocity;
}

/* 1 when |velocity| is at least MASS_MOVING_THRESHOLD. */
static inline int mass_moving(const mass_state* s)
{
    return s->velocity >= MASS_MOVING_THRESHOLD || s->velocity <= -MASS_MOVING_THRESHOLD;
}

/* "forward", "backward" or "rest": the direction of motion, for the String output. */
static inline const char* mass_state_name(const mass_state* s)
{
    if (!mass_moving(s)) return "rest";
    return s->velocity > 0 ? "forward" : "backward";
}

#endif
