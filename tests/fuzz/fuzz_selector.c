/* fuzz_selector.c - fuzzes selector_match() on the paper's model: the
 * input, split into words, is one selector list. */
#include <stdlib.h>

#include "fuzz.h"
#include "selector.h"
#include "util.h"

#define MAXW 64

static model m;
static unsigned char mask[MODEL_MAX_PARAM];

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char *s = fuzz_string(data, size), *w[MAXW];
	bd_error err;
	int nw, n, i, count = 0;

	if (s == NULL)
		return 0;
	if (m.np == 0)
		model_paper15(&m);
	nw = util_split(s, w, MAXW, 0);
	if (nw >= 0) {
		n = selector_match(&m, nw, w, mask, &err);
		if (n >= 0) {
			for (i = 0; i < m.np; i++)
				count += mask[i] != 0;
			if (count != n)
				abort();
		}
	}
	free(s);
	return 0;
}
