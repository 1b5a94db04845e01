/* interrupt.h - the SIGINT flag that long runs poll.
 *
 * The front end's handler (frontend.c) sets it; ga, refine, fit, jstar,
 * diagnose, the REPL and the full-screen views read and clear it.  It
 * sits below everything that reads it and needs nothing itself. */
#ifndef BIODYN_INTERRUPT_H
#define BIODYN_INTERRUPT_H

#include <signal.h>

/* Set by the SIGINT handler; long runs poll it and stop cleanly. */
extern volatile sig_atomic_t session_interrupted;

#endif
