/* fuzz.h - shared helpers of the fuzz harnesses (tests/fuzz/README).
 *
 * Each harness defines LLVMFuzzerTestOneInput.  libFuzzer drives it under
 * `make fuzz`; tests/fuzz/replay.c drives it in `make check`. */
#ifndef BIODYN_FUZZ_H
#define BIODYN_FUZZ_H

#include <stddef.h>
#include <stdint.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Writes data to one temporary file of this process (created on the
 * first call, removed at exit) and returns its path, or NULL. */
const char *fuzz_tempfile(const uint8_t *data, size_t size);

/* Returns a copy of data ended by a NUL byte (the caller frees it). */
char *fuzz_string(const uint8_t *data, size_t size);

/* The share/ folder: $BIODYN_SHARE, else the source tree's. */
const char *fuzz_share(void);

#endif
