/* tests/rng.h - the seeded generator that the tests and the table
 * generators share: a 64-bit linear congruential generator (Knuth's
 * MMIX constants), uniform on (0, 1), and Box-Muller for a standard
 * normal.  Each program sets rng to its seed; RNG_SEED, defined before
 * the include, gives its starting value. */
#ifndef BIODYN_TESTS_RNG_H
#define BIODYN_TESTS_RNG_H

#include <math.h>
#include <stdint.h>

#ifndef RNG_SEED
#define RNG_SEED 0
#endif

static uint64_t rng = RNG_SEED;

static inline double
uniform(void)
{
	rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
	return ((double)(rng >> 11) + 0.5) / 9007199254740992.0;
}

static inline double
gauss(void)
{
	return sqrt(-2.0 * log(uniform())) * cos(2.0 * M_PI * uniform());
}

#endif
