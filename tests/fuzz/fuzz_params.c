/* fuzz_params.c - fuzzes the parameter-file reader and the Table 2
 * importer: params_read() and params_import_table2() on the same input.
 * Both are all or nothing, so a failure must leave the model as it was. */
#include <stdlib.h>
#include <string.h>

#include "fuzz.h"
#include "params.h"

static model m, before;

static void
check_unchanged(int rc)
{
	if (rc != BD_OK && memcmp(&m, &before, sizeof m) != 0)
		abort();
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	const char *path = fuzz_tempfile(data, size);
	bd_error err;

	if (path == NULL)
		return 0;
	model_paper15(&m);
	before = m;
	check_unchanged(params_read(&m, path, &err));
	model_paper15(&m);
	before = m;
	check_unchanged(params_import_table2(&m, path, &err));
	return 0;
}
