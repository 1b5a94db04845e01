/* fuzz_modelfile.c - fuzzes the model-file reader, modelfile_read(). */
#include <stdlib.h>
#include <string.h>

#include "fuzz.h"
#include "modelfile.h"

static model m, before;

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	const char *path = fuzz_tempfile(data, size);
	bd_error err;

	if (path == NULL)
		return 0;
	model_paper15(&m);
	before = m;
	if (modelfile_read(&m, path, &err) != BD_OK &&
	    memcmp(&m, &before, sizeof m) != 0)
		abort();	/* replaced only on success */
	return 0;
}
