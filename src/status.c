/* status.c - status codes and error messages. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "status.h"

const char *
bd_strerror(int status)
{
	switch (status) {
	case BD_OK: return "success";
	case BD_ERR_NOMEM: return "out of memory";
	case BD_ERR_IO: return "input/output error";
	case BD_ERR_PARSE: return "malformed input";
	case BD_ERR_INVAL: return "invalid argument";
	case BD_ERR_RANGE: return "value out of range";
	case BD_ERR_SINGULAR: return "singular system";
	case BD_ERR_NOMATCH: return "nothing matched";
	case BD_ERR_INTERRUPTED: return "interrupted";
	case BD_ERR_SOLVER: return "solver failed";
	case BD_ERR_NODATA: return "no data";
	case BD_ERR_UNSUPPORTED: return "not supported";
	}
	return "unknown error";
}

int
bd_fail(bd_error *e, int status, const char *fmt, ...)
{
	va_list ap;

	if (e != NULL) {
		va_start(ap, fmt);
		vsnprintf(e->msg, sizeof e->msg, fmt, ap);
		va_end(ap);
	}
	return status;
}

int
bd_prefix(bd_error *e, int status, const char *fmt, ...)
{
	char old[BD_ERROR_MAX];
	va_list ap;
	int n;

	if (e == NULL)
		return status;
	/* vsnprintf must not read the buffer it writes */
	memcpy(old, e->msg, sizeof old);
	old[sizeof old - 1] = '\0';
	va_start(ap, fmt);
	n = vsnprintf(e->msg, sizeof e->msg, fmt, ap);
	va_end(ap);
	if (n >= 0 && (size_t)n < sizeof e->msg)
		snprintf(e->msg + n, sizeof e->msg - (size_t)n, "%s", old);
	return status;
}
