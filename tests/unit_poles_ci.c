/* unit_poles_ci.c - the pairing of a fit's modes with a refit's
 * (poles_ci_match): close modes each keep their own partner, whatever
 * the refit's order, where taking the nearest would give two of them
 * the same one; a mode with no partner near is left unmatched. */
#include "poles_ci.h"
#include "tap.h"

int
main(void)
{
	int match[4];

	{	/* two close modes and a far one; the refit lists them out
		 * of order, with an extra real pole */
		const double fre[] = { -1.0, -1.2, -5.0 };
		const double fim[] = { 20.0, 20.2, 60.0 };
		const double rre[] = { -1.21, -5.1, -1.01, -100.0 };
		const double rim[] = { 20.19, 59.0, 20.01, 0.0 };

		tap_ok(poles_ci_match(fre, fim, 3, rre, rim, 4, match) == 0,
		    "the assignment runs");
		tap_ok(match[0] == 2 && match[1] == 0 && match[2] == 1,
		    "each mode gets its own partner whatever the order "
		    "(got %d %d %d)", match[0], match[1], match[2]);
	}
	{	/* both fit modes are nearest to refit mode a; the pairing
		 * gives the upper one b */
		const double fre[] = { -1.0, -1.0 };
		const double fim[] = { 20.0, 20.4 };
		const double rre[] = { -1.0, -1.0 };
		const double rim[] = { 20.25, 20.6 };

		poles_ci_match(fre, fim, 2, rre, rim, 2, match);
		tap_ok(match[0] == 0 && match[1] == 1, "two modes nearest to "
		    "the same refit mode are not both given it (got %d %d)",
		    match[0], match[1]);
	}
	{	/* a mode whose refit lost it, and one moved past the bar */
		const double fre[] = { -2.0, -1.0, -3.0 };
		const double fim[] = { 200.0, 20.0, 40.0 };
		const double rre[] = { -1.02, -3.0 };
		const double rim[] = { 20.1, 80.0 };

		poles_ci_match(fre, fim, 3, rre, rim, 2, match);
		tap_ok(match[0] == -1 && match[1] == 0 && match[2] == -1,
		    "modes with no partner within the bar are unmatched (got "
		    "%d %d %d)", match[0], match[1], match[2]);
	}
	{	/* nothing to pair */
		const double fre[] = { -1.0 }, fim[] = { 20.0 };

		poles_ci_match(fre, fim, 1, NULL, NULL, 0, match);
		tap_ok(match[0] == -1, "a refit without modes leaves every "
		    "mode unmatched");
	}
	return tap_done();
}
