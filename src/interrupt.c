/* interrupt.c - the SIGINT flag (see interrupt.h). */
#include "interrupt.h"

volatile sig_atomic_t session_interrupted;
