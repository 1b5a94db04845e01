/* status.c - status codes and error messages. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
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

/* Copies the n bytes of src into dst (of BD_ERROR_MAX bytes).  A text
 * too long keeps its start and its end, where the reason is, with
 * BD_ERROR_CUT in place of the middle; neither cut splits a UTF-8
 * character. */
static void
put_cut(char *dst, const char *src, size_t n)
{
	const size_t mlen = sizeof BD_ERROR_CUT - 1;
	size_t head, tail;

	if (n < BD_ERROR_MAX) {
		memmove(dst, src, n);
		dst[n] = '\0';
		return;
	}
	head = (BD_ERROR_MAX - 1 - mlen) * 2 / 5;
	tail = n - (BD_ERROR_MAX - 1 - mlen - head);
	while (head > 0 && ((unsigned char)src[head] & 0xc0) == 0x80)
		head--;
	while (tail < n && ((unsigned char)src[tail] & 0xc0) == 0x80)
		tail++;
	memmove(dst, src, head);
	memcpy(dst + head, BD_ERROR_CUT, mlen);
	memmove(dst + head + mlen, src + tail, n - tail);
	dst[head + mlen + (n - tail)] = '\0';
}

/* Marks the end of a message cut where no memory was left to keep its
 * end. */
static void
mark_end(char *msg)
{
	const size_t mlen = sizeof BD_ERROR_CUT - 1;
	size_t at = BD_ERROR_MAX - 1 - mlen;

	while (at > 0 && ((unsigned char)msg[at] & 0xc0) == 0x80)
		at--;
	memcpy(msg + at, BD_ERROR_CUT, mlen + 1);
}

/* Formats fmt with ap into e->msg, cut as put_cut does, after the
 * prefix of plen bytes (which must not be e->msg itself). */
static void
format(bd_error *e, const char *pre, size_t plen, const char *fmt,
    va_list ap)
{
	va_list aq;
	char *big;
	int n;

	va_copy(aq, ap);
	n = vsnprintf(NULL, 0, fmt, aq);
	va_end(aq);
	if (n < 0)
		n = 0;
	if (plen + (size_t)n < BD_ERROR_MAX) {
		vsnprintf(e->msg + plen, BD_ERROR_MAX - plen, fmt, ap);
		memcpy(e->msg, pre, plen);
		return;
	}
	if ((big = malloc(plen + (size_t)n + 1)) == NULL) {
		if (plen >= BD_ERROR_MAX)
			plen = 0;
		vsnprintf(e->msg + plen, BD_ERROR_MAX - plen, fmt, ap);
		memcpy(e->msg, pre, plen);
		mark_end(e->msg);
		return;
	}
	memcpy(big, pre, plen);
	vsnprintf(big + plen, (size_t)n + 1, fmt, ap);
	put_cut(e->msg, big, plen + (size_t)n);
	free(big);
}

int
bd_fail(bd_error *e, int status, const char *fmt, ...)
{
	va_list ap;

	if (e != NULL) {
		va_start(ap, fmt);
		format(e, "", 0, fmt, ap);
		va_end(ap);
	}
	return status;
}

/* format, with the arguments given here. */
static void
format_l(bd_error *e, const char *pre, size_t plen, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	format(e, pre, plen, fmt, ap);
	va_end(ap);
}

int
bd_prefix(bd_error *e, int status, const char *fmt, ...)
{
	char pre[BD_ERROR_MAX], old[BD_ERROR_MAX];
	va_list ap;
	int n;

	if (e == NULL)
		return status;
	/* A copy: vsnprintf must not read the buffer it writes. */
	memcpy(old, e->msg, sizeof old);
	old[sizeof old - 1] = '\0';
	va_start(ap, fmt);
	n = vsnprintf(pre, sizeof pre, fmt, ap);
	va_end(ap);
	if (n < 0)
		n = 0;
	if ((size_t)n >= sizeof pre)
		n = (int)sizeof pre - 1;
	format_l(e, pre, (size_t)n, "%s", old);
	return status;
}
