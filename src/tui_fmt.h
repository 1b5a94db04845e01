/* tui_fmt.h - number formats for the terminal screens. */
#ifndef BIODYN_TUI_FMT_H
#define BIODYN_TUI_FMT_H

#include <stddef.h>

/* Writes v in engineering notation with three significant digits and an
 * SI suffix: 12.3k, -4.56M, 789m, 0, 1.00.  Values beyond the suffixes
 * fall back to %.2e; NAN and infinities print as nan, inf, -inf.
 * Returns buf. */
char *tui_eng(double v, char *buf, size_t size);

#endif
