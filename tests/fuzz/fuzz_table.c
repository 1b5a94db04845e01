/* fuzz_table.c - fuzzes the data-table reader, table_read(). */
#include <math.h>
#include <stdlib.h>

#include "fuzz.h"
#include "table.h"

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	const char *path = fuzz_tempfile(data, size);
	table *t = NULL;
	bd_error err;
	int ch, i;

	if (path == NULL)
		return 0;
	if (table_read(path, &t, &err) != BD_OK) {
		if (t != NULL)
			abort();	/* *out must stay untouched */
		return 0;
	}
	/* The contract: at least one row, positive strictly increasing
	 * frequencies. */
	if (t->n < 1)
		abort();
	for (i = 0; i < t->n; i++)
		if (!(t->freq[i] > 0) || !isfinite(t->freq[i]) ||
		    (i > 0 && !(t->freq[i] > t->freq[i - 1])))
			abort();
	for (ch = 0; ch < CH_COUNT; ch++)
		(void)table_count(t, ch);
	table_free(t);
	return 0;
}
